#include "pipeline/stages/detail_stage.hpp"

#include <cmath>

#include "pipeline/stages/stage_util.hpp"

namespace pastel {

float detail_spread(const DetailOptions& options) {
  const float p = options.seed_share;
  return std::sqrt(p * (1.0f - p) / static_cast<float>(2 * options.streak_steps + 1));
}

std::vector<BufferSpec> DetailMaskStage::specs(const Blackboard&) const {
  return {image_buffer("detail-mask", size_, sizeof(float), View::Gray),
          image_buffer("detail-seeds", size_, sizeof(float), View::Gray),
          image_buffer("detail-difference", size_, sizeof(float) * 4),
          image_buffer("detail-blurred", size_, sizeof(float) * 4),
          image_buffer("detail-scratch", size_, sizeof(float) * 4)};
}

ParameterList DetailMaskStage::parameters() const {
  return {{"strength", std::to_string(options_.strength)},
          {"threshold", std::to_string(options_.threshold)},
          {"sigma", std::to_string(options_.blur_sigma)}};
}

void DetailMaskStage::run(StageContext& context) {
  const int count = static_cast<int>(size_.pixels());
  auto difference = context.kernel("detail.cl", "detail_difference");
  difference.set_args(context.buffer(source_), context.buffer(buffers::kRgb.name),
                      context.buffer(buffers::kMagnitude.name), count, context.buffer("detail-difference"));
  context.launch(difference, static_cast<std::size_t>(count), 0, 64);
  gaussian_blur(context, context.buffer("detail-difference"), context.buffer("detail-scratch"),
                context.buffer("detail-blurred"), size_, options_.blur_sigma, "float4");
  auto mask = context.kernel("detail.cl", "detail_mask");
  mask.set_args(context.buffer("detail-blurred"), count, options_.threshold, options_.strength, seed_,
                options_.seed_share, context.buffer("detail-mask"), context.buffer("detail-seeds"));
  context.launch(mask, static_cast<std::size_t>(count), 0, 64);
}

std::vector<BufferSpec> DetailCompositeStage::specs(const Blackboard&) const {
  return {image_buffer(target_, size_, sizeof(float) * 4, View::Rgba)};
}

void DetailCompositeStage::run(StageContext& context) {
  auto kernel = context.kernel("detail.cl", "detail_composite", options_.monochrome ? "-DMONOCHROME" : "");
  const int count = static_cast<int>(size_.pixels());
  kernel.set_args(context.buffer(source_), context.buffer(buffers::kRgb.name), context.buffer("detail-mask"),
                  context.buffer("detail-streaks"), context.buffer(buffers::kPaper.name), count, options_.seed_share,
                  detail_spread(options_), grain_, context.buffer(target_));
  context.launch(kernel, static_cast<std::size_t>(count), 0, 64);
}

}  // namespace pastel
