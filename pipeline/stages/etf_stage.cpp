#include "pipeline/stages/etf_stage.hpp"

#include <algorithm>

#include "pipeline/stages/stage_util.hpp"

namespace pastel {

namespace {
const ProgramKey kEtfProgram{"etf.cl", ""};
}  // namespace

namespace scratch = buffers::scratch;

namespace {
// The padded planes of etf.cl: `pad` on every side (a tap reaches radius - 1), rows rounded up to float8.
struct PaddedPlanes {
  int pad, row_width, rows;
  std::size_t plane() const { return static_cast<std::size_t>(row_width) * static_cast<std::size_t>(rows); }
};

// The iterations' padded tangent planes; without iterations, the image itself (the planes go unwritten).
PaddedPlanes padded_planes(ImageSize size, const EtfOptions& options) {
  if (options.iterations == 0) return {0, size.width, size.height};
  const int pad = std::max(options.radius, 1);
  return {pad, pad + (size.width + 7) / 8 * 8 + pad, size.height + 2 * pad};
}

// Per tap of the (2 radius + 1)^2 window, pixel and iteration (radius 20, 10 iterations: 2.4 s at 1.5 MP).
constexpr double kSecondsPerTap = 9.3e-11;
}  // namespace

double EtfStage::reference_seconds() const {
  const double window = 2.0 * options_.radius + 1;
  return kSecondsPerTap * window * window * options_.iterations * static_cast<double>(size_.pixels());
}

std::vector<BufferSpec> EtfStage::specs(const Blackboard&) const {
  const auto planes = padded_planes(size_, options_);
  const std::size_t plane = options_.iterations > 0 ? planes.plane() : 1;
  return {buffers::kGradient.spec(size_),   buffers::kMagnitude.spec(size_),
          buffers::kEtf.spec(size_),        scratch::kEtfBlurred.spec(size_),
          scratch::kEtfScratch.spec(size_), scratch::kEtfRowMax.spec(static_cast<std::size_t>(size_.height) + 1),
          scratch::kEtfTangent.spec(plane), scratch::kEtfTangentNext.spec(plane),
          scratch::kEtfDecay.spec(plane)};
}

ParameterList EtfStage::parameters() const {
  return {{"radius", std::to_string(options_.radius)},
          {"iterations", std::to_string(options_.iterations)},
          {"eta", std::to_string(options_.eta)}};
}

std::vector<ProgramKey> EtfStage::programs() const { return {blur_program(), kEtfProgram}; }

void EtfStage::run(StageContext& context) {
  const auto w = static_cast<std::size_t>(size_.width);
  const auto h = static_cast<std::size_t>(size_.height);
  auto& blurred = context.buffer(scratch::kEtfBlurred);
  auto& magnitude = context.buffer(buffers::kMagnitude);
  auto& row_max = context.buffer(scratch::kEtfRowMax);
  gaussian_blur(context, context.buffer(buffers::kLuma), context.buffer(scratch::kEtfScratch), blurred, size_,
                options_.blur_sigma, 1);

  auto sobel = context.kernel(kEtfProgram, "sobel");
  sobel.set_args(blurred, size_.width, size_.height, context.buffer(buffers::kGradient), magnitude);
  context.launch(sobel, w, h);
  auto rows = context.kernel(kEtfProgram, "row_maximum");
  rows.set_args(magnitude, size_.width, size_.height, row_max);
  context.launch(rows, h);
  auto overall = context.kernel(kEtfProgram, "maximum_of");
  overall.set_args(row_max, size_.height);
  context.launch(overall, 1, 0, 1);

  const auto planes = padded_planes(size_, options_);
  compute::buffer* current = &context.buffer(scratch::kEtfTangent);
  compute::buffer* next = &context.buffer(scratch::kEtfTangentNext);
  auto& decay = context.buffer(scratch::kEtfDecay);
  auto& etf = context.buffer(buffers::kEtf);
  auto initialize = context.kernel(kEtfProgram, "etf_initialize");
  initialize.set_args(context.buffer(buffers::kGradient), magnitude, row_max, size_.height, size_.width, size_.height,
                      planes.pad, planes.row_width, planes.rows, options_.eta, options_.iterations > 0 ? 1 : 0,
                      *current, *next, decay, etf);
  context.launch(initialize, static_cast<std::size_t>(planes.row_width), static_cast<std::size_t>(planes.rows));
  auto iterate = context.kernel(kEtfProgram, "etf_iterate");
  for (int i = 0; i < options_.iterations; ++i) {
    const int last = i + 1 == options_.iterations ? 1 : 0;
    iterate.set_args(*current, decay, size_.width, size_.height, planes.pad, planes.row_width, planes.rows,
                     options_.radius, last, *next, etf);
    context.launch(iterate, (w + 7) / 8, h);
    std::swap(current, next);
  }
}

}  // namespace pastel
