#include "pipeline/stages/darts_stage.hpp"

#include "pipeline/dart_set.hpp"
#include "pipeline/stages/stage_util.hpp"

namespace pastel {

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
  return {{"dart-positions", per_tile * sizeof(float) * 2},
          {"dart-ranks", per_tile * sizeof(cl_uint)},
          {"dart-cell-first", (cells_per_tile + 1) * sizeof(cl_uint)},
          {"dart-keep", (grid_.candidates() + 1) * sizeof(cl_uint)},
          {"dart-slots", (grid_.candidates() + 1) * sizeof(cl_uint)},
          {"dart-scan-totals", scan_block_count(grid_.candidates() + 1) * sizeof(cl_uint)},
          {"dart-ids", grid_.candidates() * sizeof(cl_uint)},
          {"cell-ranges", static_cast<std::size_t>(grid_.cells_x) * grid_.cells_y * sizeof(cl_uint) * 2}};
}

void DartsStage::run(StageContext& context) {
  const DartSet* set = nullptr;
  context.host_work([&] { set = &dart_set(grid_.layout.per_tile, grid_.layout.tile, grid_.layout.cell, seed_); });
  std::vector<float> positions;
  positions.reserve(2 * set->positions.size());
  for (const auto& p : set->positions) positions.insert(positions.end(), {p[0], p[1]});
  upload(context, "dart-positions", positions);
  upload(context, "dart-ranks", set->ranks);
  upload(context, "dart-cell-first", set->cell_first);

  auto& keep = context.buffer("dart-keep");
  auto& slots = context.buffer("dart-slots");
  const auto total = grid_.candidates();
  auto keep_kernel = context.kernel("darts.cl", "keep_darts", grid_.defines());
  keep_kernel.set_args(context.buffer("dart-positions"), context.buffer("dart-ranks"),
                       static_cast<cl_uint>(grid_.layout.per_tile), grid_.tiles_x, size_.width, size_.height,
                       context.buffer(buffers::kParamLabels.name), context.buffer(buffers::kStrokes.name), keep);
  context.launch(keep_kernel, total);
  // The extra slot after the last candidate receives the total count from the scan.
  const cl_uint zero = 0;
  context.fill(keep, &zero, sizeof(zero), total * sizeof(cl_uint), sizeof(zero));
  exclusive_scan(context, keep, slots, context.buffer("dart-scan-totals"), total + 1);
  cl_uint count = 0;
  context.read(slots, total * sizeof(cl_uint), sizeof(cl_uint), &count);
  context.put(board::kDartCount, static_cast<std::uint32_t>(count));

  auto compact = context.kernel("darts.cl", "compact_darts", grid_.defines());
  compact.set_args(keep, slots, context.buffer("dart-ids"));
  context.launch(compact, total);
  auto ranges = context.kernel("darts.cl", "cell_ranges", grid_.defines());
  ranges.set_args(slots, context.buffer("dart-cell-first"), static_cast<cl_uint>(grid_.layout.per_tile), grid_.tiles_x,
                  grid_.cells_x, grid_.cells_y, context.buffer("cell-ranges"));
  context.launch(ranges, static_cast<std::size_t>(grid_.cells_x), static_cast<std::size_t>(grid_.cells_y));
}

}  // namespace pastel
