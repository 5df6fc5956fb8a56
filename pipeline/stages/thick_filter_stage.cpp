#include "pipeline/stages/thick_filter_stage.hpp"

#include <cmath>

#include "pipeline/stages/stage_util.hpp"

namespace pastel {

namespace {
constexpr int kIntensitySteps = 1024;
}

std::vector<BufferSpec> ThickFilterStage::specs(const Blackboard&) const {
  return {image_buffer(target_, size_, sizeof(float) * 4, View::Layers, layers_),
          {"thick-filter-weights", (kIntensitySteps + 1) * sizeof(float)}};
}

ParameterList ThickFilterStage::parameters() const {
  return {{"angle_step_degrees", std::to_string(options_.angle_step_degrees)},
          {"angle_sigma_ratio", std::to_string(options_.angle_sigma_ratio)},
          {"intensity_sigma", std::to_string(options_.intensity_sigma)},
          {"sharp_boundaries", options_.sharp_boundaries ? "true" : "false"}};
}

void ThickFilterStage::run(StageContext& context) {
  std::vector<float> weights(kIntensitySteps + 1);
  const double sigma = options_.intensity_sigma;
  for (int k = 0; k <= kIntensitySteps; ++k) {
    const double delta = static_cast<double>(k) / kIntensitySteps;
    weights[static_cast<std::size_t>(k)] = static_cast<float>(std::exp(-delta * delta / (2.0 * sigma * sigma)));
  }
  upload(context, "thick-filter-weights", weights);
  std::string defines = "-DLAYERS=" + std::to_string(layers_) + " -DINTENSITY_STEPS=" + std::to_string(kIntensitySteps);
  if (options_.sharp_boundaries) defines += " -DSHARP_BOUNDARIES";
  auto kernel = context.kernel("thick_filter.cl", "thick_filter", defines);
  kernel.set_args(context.buffer(source_), context.buffer("luma"), context.buffer("direction"),
                  context.buffer("param-labels"), context.buffer("strokes"), context.buffer("labels"), size_.width,
                  size_.height, options_.angle_step_degrees * static_cast<float>(M_PI) / 180.0f,
                  options_.angle_sigma_ratio, context.buffer("thick-filter-weights"), context.buffer(target_));
  context.launch(kernel, static_cast<std::size_t>(size_.width), static_cast<std::size_t>(size_.height));
}

}  // namespace pastel
