#include "pipeline/stages/lines_stage.hpp"

#include <cmath>

#include "host/error.hpp"
#include "pipeline/stages/stage_util.hpp"

namespace pastel {

namespace {
const ProgramKey kLinesProgram{"lines.cl", ""};
}  // namespace

std::vector<float> dog_weights(float sigma_c, float rho, int* reach) {
  const double sigma_s = 1.6 * sigma_c;
  *reach = static_cast<int>(std::ceil(3.0 * sigma_s));
  const auto gaussian = [&](double sigma) {
    std::vector<double> g(*reach + 1);
    double total = 0.0;
    for (int s = 0; s <= *reach; ++s) {
      g[s] = std::exp(-0.5 * s * s / (sigma * sigma));
      total += s == 0 ? g[s] : 2.0 * g[s];
    }
    for (auto& v : g) v /= total;
    return g;
  };
  const auto centre = gaussian(sigma_c), surround = gaussian(sigma_s);
  std::vector<float> f(*reach + 1);
  for (int s = 0; s <= *reach; ++s) f[s] = static_cast<float>(centre[s] - rho * surround[s]);
  return f;
}

int flow_steps(float sigma_m) { return std::max(1, static_cast<int>(std::lround(sigma_m * std::sqrt(3.0)))); }

std::vector<BufferSpec> LinesStage::specs(const Blackboard&) const { return {buffers::kLinesAcross.spec(size_)}; }

ParameterList LinesStage::parameters() const {
  return {{"sigma_c", std::to_string(options_.sigma_c)},
          {"sigma_m", std::to_string(options_.sigma_m)},
          {"rho", std::to_string(options_.rho)}};
}

std::vector<ProgramKey> LinesStage::programs() const { return {kLinesProgram}; }

void LinesStage::run(StageContext& context) {
  int reach = 0;
  const auto weights = dog_weights(options_.sigma_c, options_.rho, &reach);
  const auto across_weights = context.table(weights.data(), weights.size() * sizeof(float));
  const auto width = static_cast<std::size_t>(size_.width), height = static_cast<std::size_t>(size_.height);
  auto across = context.kernel(kLinesProgram, "dog_across");
  across.set_args(context.buffer(buffers::kLuma), context.buffer(buffers::kEtf), size_.width, size_.height,
                  across_weights, reach, context.buffer(buffers::kLinesAcross));
  context.launch(across, (width + 7) / 8, height, 16, 4);
}

std::vector<BufferSpec> LinesCompositeStage::specs(const Blackboard&) const { return {target_.spec(size_)}; }

std::vector<ProgramKey> LinesCompositeStage::programs() const { return {kLinesProgram}; }

void LinesCompositeStage::run(StageContext& context) {
  auto kernel = context.kernel(kLinesProgram, "lines_composite");
  const int count = static_cast<int>(size_.pixels());
  kernel.set_args(context.buffer(source_), context.buffer(buffers::kLinesAlong), context.buffer(buffers::kPaper), count,
                  options_.sharpness, options_.strength, options_.shade, grain_, static_cast<int>(options_.black),
                  context.buffer(target_));
  context.launch(kernel, static_cast<std::size_t>(count), 0, 64);
}

OutlineSource parse_outline_source(const std::string& name) {
  if (name == "lines") return OutlineSource::Lines;
  if (name == "regions") return OutlineSource::Regions;
  if (name == "both") return OutlineSource::Both;
  throw Error("--outline-source must be lines, regions or both, got '" + name + "'");
}

namespace {
std::vector<std::string> line_outline_inputs(bool with_regions) {
  std::vector<std::string> inputs{buffers::kLinesAlong, buffers::kPaper};
  if (with_regions) inputs.push_back(buffers::kRegionOutlines);
  return inputs;
}
}  // namespace

LineOutlinesStage::LineOutlinesStage(ImageSize size, LineOptions options, float strength, bool with_regions)
    : Stage("line-outlines", line_outline_inputs(with_regions), {buffers::kOutlines}),
      size_(size),
      options_(options),
      strength_(strength),
      with_regions_(with_regions) {}

std::vector<BufferSpec> LineOutlinesStage::specs(const Blackboard&) const { return {buffers::kOutlines.spec(size_)}; }

std::vector<ProgramKey> LineOutlinesStage::programs() const { return {kLinesProgram}; }

void LineOutlinesStage::run(StageContext& context) {
  auto kernel = context.kernel(kLinesProgram, "line_outlines");
  const int count = static_cast<int>(size_.pixels());
  auto& paper = context.buffer(buffers::kPaper);
  // Without regions the kernel never reads them: the paper stands in as a valid buffer.
  kernel.set_args(context.buffer(buffers::kLinesAlong), paper,
                  with_regions_ ? context.buffer(buffers::kRegionOutlines) : paper, static_cast<int>(with_regions_),
                  count, options_.sharpness, strength_, context.buffer(buffers::kOutlines));
  context.launch(kernel, static_cast<std::size_t>(count), 0, 64);
}

}  // namespace pastel
