#include "pipeline/stages/thick_filter_stage.hpp"

#include <cmath>

#include "pipeline/stages/stage_util.hpp"

namespace pastel {

std::vector<BufferSpec> ThickFilterStage::specs(const Blackboard&) const {
  return {image_buffer(target_, size_, sizeof(float) * 4, View::Layers, layers_)};
}

ParameterList ThickFilterStage::parameters() const {
  return {{"angle_step_degrees", std::to_string(options_.angle_step_degrees)},
          {"angle_sigma_ratio", std::to_string(options_.angle_sigma_ratio)},
          {"intensity_sigma", std::to_string(options_.intensity_sigma)},
          {"sharp_boundaries", options_.sharp_boundaries ? "true" : "false"}};
}

void ThickFilterStage::run(StageContext& context) {
  std::string defines = "-DLAYERS=" + std::to_string(layers_);
  if (options_.sharp_boundaries) defines += " -DSHARP_BOUNDARIES";
  auto kernel = context.kernel("thick_filter.cl", "thick_filter", defines);
  kernel.set_args(context.buffer(source_), context.buffer("luma"), context.buffer("direction"),
                  context.buffer("param-labels"), context.buffer("strokes"), context.buffer("labels"), size_.width,
                  size_.height, options_.angle_step_degrees * static_cast<float>(M_PI) / 180.0f,
                  options_.angle_sigma_ratio, options_.intensity_sigma, context.buffer(target_));
  context.launch(kernel, static_cast<std::size_t>(size_.width), static_cast<std::size_t>(size_.height));
}

}  // namespace pastel
