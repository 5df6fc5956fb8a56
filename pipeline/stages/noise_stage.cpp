#include "pipeline/stages/noise_stage.hpp"

#include "pipeline/stages/stage_util.hpp"

namespace pastel {

namespace {
// Rows of pixels a work-item of the deposit takes (kernels/noise.cl: 8 measured fastest).
constexpr int kDepositStripRows = 8;

ProgramKey noise_program(int layers) {
  return {"noise.cl", "-DLAYERS=" + std::to_string(layers) + " -DSTRIP_ROWS=" + std::to_string(kDepositStripRows)};
}
}  // namespace

namespace scratch = buffers::scratch;

namespace {
std::size_t dart_count(const Blackboard& board) { return board.get(board::kDartCount); }

// Per dart a pixel looks at, candidates counted (--density 8 at 1.5 MP: 2.2e9, 0.41 s): an upper bound, as
// the strips skip the cells whose darts cannot reach them.
constexpr double kSecondsPerVisitedDart = 1.9e-10;
}  // namespace

double BoldNoiseStage::reference_seconds() const {
  const auto& layout = grid_.layout;
  const double reach = (2.0 * layout.neighbour_cells() + 1) * layout.cell;
  const double darts_per_pixel = layout.per_tile / (static_cast<double>(layout.tile) * layout.tile);
  return kSecondsPerVisitedDart * reach * reach * darts_per_pixel * static_cast<double>(size_.pixels());
}

std::vector<BufferSpec> DartShapesStage::specs(const Blackboard& board) const {
  return {buffers::kDartShape.spec(dart_count(board)), buffers::kDartSize.spec(dart_count(board))};
}

std::vector<ProgramKey> DartShapesStage::programs() const { return {dart_program(grid_)}; }

void DartShapesStage::run(StageContext& context) {
  const auto count = static_cast<cl_uint>(context.get(board::kDartCount));
  auto kernel = context.kernel(dart_program(grid_), "dart_shapes");
  kernel.set_args(context.buffer(buffers::kDartIds), count, context.buffer(scratch::kDartPositions),
                  static_cast<cl_uint>(grid_.layout.per_tile), grid_.tiles_x, size_.width,
                  context.buffer(buffers::kParamLabels), context.buffer(buffers::kStrokes),
                  context.buffer(buffers::kDirection), seed_, jitter_, context.buffer(buffers::kDartShape),
                  context.buffer(buffers::kDartSize));
  context.launch(kernel, (static_cast<std::size_t>(count) + 7) / 8);
}

std::vector<BufferSpec> ColorCoordinationStage::specs(const Blackboard& board) const {
  return {buffers::kDartColor.spec(dart_count(board))};
}

ParameterList ColorCoordinationStage::parameters() const {
  return {{"strength", std::to_string(options_.strength)},
          {"darker", options_.darker ? "true" : "false"},
          {"saturated_on_top", options_.saturated_on_top ? "true" : "false"},
          {"monochrome", options_.monochrome ? "true" : "false"},
          {"layers", std::to_string(layers_)}};
}

std::vector<ProgramKey> ColorCoordinationStage::programs() const { return {noise_program(layers_)}; }

void ColorCoordinationStage::run(StageContext& context) {
  const auto count = static_cast<cl_uint>(context.get(board::kDartCount));
  auto kernel = context.kernel(noise_program(layers_), "coordinate_colors");
  kernel.set_args(context.buffer(buffers::kDartIds), context.buffer(buffers::kDartShape), count,
                  context.buffer(buffers::kRgb), size_.width, seed_, options_.strength,
                  static_cast<int>(options_.monochrome), static_cast<int>(options_.darker),
                  static_cast<int>(!options_.saturated_on_top), context.buffer(buffers::kDartColor));
  context.launch(kernel, count);
}

std::vector<BufferSpec> BoldNoiseStage::specs(const Blackboard&) const {
  return {buffers::kNoise.spec(size_, layers_),
          scratch::kCellReaches.spec(static_cast<std::size_t>(grid_.cells_x) * grid_.cells_y)};
}

std::vector<ProgramKey> BoldNoiseStage::programs() const { return {noise_program(layers_)}; }

void BoldNoiseStage::run(StageContext& context) {
  const int cells = grid_.cells_x * grid_.cells_y;
  auto reaches = context.kernel(noise_program(layers_), "cell_reaches");
  reaches.set_args(context.buffer(buffers::kCellRanges), context.buffer(buffers::kDartSize), cells,
                   context.buffer(scratch::kCellReaches));
  context.launch(reaches, static_cast<std::size_t>(cells));
  auto kernel = context.kernel(noise_program(layers_), "deposit_bold_noise");
  kernel.set_args(context.buffer(buffers::kDartShape), context.buffer(buffers::kDartSize),
                  context.buffer(buffers::kDartColor), context.buffer(buffers::kCellRanges),
                  context.buffer(scratch::kCellReaches), grid_.layout.cell, grid_.layout.neighbour_cells(),
                  grid_.cells_x, grid_.cells_y, size_.width, size_.height, context.buffer(buffers::kNoise));
  context.launch(kernel, static_cast<std::size_t>(size_.width + 7) / 8,
                 static_cast<std::size_t>((size_.height + kDepositStripRows - 1) / kDepositStripRows));
}

}  // namespace pastel
