#include "pipeline/stages/darts_stage.hpp"

#include "pipeline/dart_set.hpp"
#include "pipeline/stages/stage_util.hpp"

namespace pastel {

namespace scratch = buffers::scratch;

namespace {
// Per candidate dart: ranking, keeping and compacting it (--density 8 at 1.5 MP: 1.4M candidates, 55 ms).
constexpr double kSecondsPerCandidate = 4e-8;
}  // namespace

double DartsStage::reference_seconds() const {
  return kSecondsPerCandidate * static_cast<double>(grid_.candidates());
}

ParameterList DartsStage::parameters() const {
  return {{"per_tile", std::to_string(grid_.layout.per_tile)},
          {"tile", std::to_string(grid_.layout.tile)},
          {"cell", std::to_string(grid_.layout.cell)},
          {"seed", std::to_string(seed_)}};
}

std::vector<BufferSpec> DartsStage::specs(const Blackboard&) const {
  const auto per_tile = static_cast<std::size_t>(grid_.layout.per_tile);
  const auto cells_per_tile =
      static_cast<std::size_t>(grid_.layout.tile / grid_.layout.cell) * (grid_.layout.tile / grid_.layout.cell);
  return {scratch::kDartPositions.spec(per_tile),
          scratch::kDartRanks.spec(per_tile),
          scratch::kDartCellFirst.spec(cells_per_tile + 1),
          scratch::kDartKeep.spec(grid_.candidates() + 1),
          scratch::kDartSlots.spec(grid_.candidates() + 1),
          scratch::kDartScanTotals.spec(scan_block_count(grid_.candidates() + 1)),
          buffers::kDartIds.spec(grid_.candidates()),
          buffers::kCellRanges.spec(static_cast<std::size_t>(grid_.cells_x) * grid_.cells_y)};
}

std::vector<ProgramKey> DartsStage::programs() const { return {dart_program(grid_), scan_program()}; }

void DartsStage::run(StageContext& context) {
  const DartSet* set = nullptr;
  context.host_work([&] { set = &dart_set(grid_.layout.per_tile, grid_.layout.tile, grid_.layout.cell, seed_); });
  std::vector<float> positions;
  positions.reserve(2 * set->positions.size());
  for (const auto& p : set->positions) positions.insert(positions.end(), {p[0], p[1]});
  upload(context, scratch::kDartPositions, positions);
  upload(context, scratch::kDartRanks, set->ranks);
  upload(context, scratch::kDartCellFirst, set->cell_first);

  auto& keep = context.buffer(scratch::kDartKeep);
  auto& slots = context.buffer(scratch::kDartSlots);
  const auto total = grid_.candidates();
  auto keep_kernel = context.kernel(dart_program(grid_), "keep_darts");
  keep_kernel.set_args(context.buffer(scratch::kDartPositions), context.buffer(scratch::kDartRanks),
                       static_cast<cl_uint>(grid_.layout.per_tile), grid_.tiles_x, size_.width, size_.height,
                       context.buffer(buffers::kParamLabels), context.buffer(buffers::kStrokes),
                       static_cast<cl_uint>(total), keep);
  context.launch(keep_kernel, total);
  // The extra slot after the last candidate receives the total count from the scan.
  const cl_uint zero = 0;
  context.fill(keep, &zero, sizeof(zero), total * sizeof(cl_uint), sizeof(zero));
  exclusive_scan(context, keep, slots, context.buffer(scratch::kDartScanTotals), total + 1);
  cl_uint count = 0;
  context.read(slots, total * sizeof(cl_uint), sizeof(cl_uint), &count);
  context.put(board::kDartCount, static_cast<std::uint32_t>(count));

  auto compact = context.kernel(dart_program(grid_), "compact_darts");
  compact.set_args(keep, slots, static_cast<cl_uint>(total), context.buffer(buffers::kDartIds));
  context.launch(compact, total);
  auto ranges = context.kernel(dart_program(grid_), "cell_ranges");
  ranges.set_args(slots, context.buffer(scratch::kDartCellFirst), static_cast<cl_uint>(grid_.layout.per_tile),
                  grid_.tiles_x, grid_.cells_x, grid_.cells_y, grid_.layout.tile / grid_.layout.cell,
                  context.buffer(buffers::kCellRanges));
  context.launch(ranges, static_cast<std::size_t>(grid_.cells_x), static_cast<std::size_t>(grid_.cells_y));
}

}  // namespace pastel
