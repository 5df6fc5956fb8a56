#include "pipeline/stages/auto_region_stages.hpp"

#include <boost/compute/types/fundamental.hpp>

#include "pipeline/stages/stage_util.hpp"

namespace pastel {

std::vector<BufferSpec> PixelFeaturesStage::specs(const Blackboard&) const {
  return {image_buffer("pixel-features", size_, sizeof(float) * 8)};
}

void PixelFeaturesStage::run(StageContext& context) {
  auto kernel = context.kernel("auto_regions.cl", "pixel_features");
  const int count = static_cast<int>(size_.pixels());
  kernel.set_args(context.buffer(buffers::kRgb.name), context.buffer(buffers::kGradient.name), count,
                  kFeatureEdgeThreshold, context.buffer("pixel-features"));
  context.launch(kernel, (static_cast<std::size_t>(count) + 7) / 8, 0, 16);
}

std::vector<BufferSpec> AutoParamLabelsStage::specs(const Blackboard&) const {
  const std::size_t regions = map_->rows.size();
  return {buffers::kStrokes.spec(rows_.size()),
          buffers::kParamLabels.spec(size_),
          {"coarse-labels", map_->labels.size() * sizeof(cl_uint)},
          {"coarse-colors", regions * sizeof(cl_float4)},
          {"coarse-rows", regions}};
}

void AutoParamLabelsStage::run(StageContext& context) {
  upload(context, buffers::kStrokes.name, rows_);
  upload(context, "coarse-labels", map_->labels);
  upload(context, "coarse-colors", map_->colors);
  upload(context, "coarse-rows", map_->rows);
  auto kernel = context.kernel("auto_regions.cl", "upsample_regions");
  kernel.set_args(context.buffer(buffers::kRgb.name), size_.width, size_.height, context.buffer("coarse-labels"),
                  map_->small.width, map_->small.height, 1.0f / static_cast<float>(map_->factor),
                  context.buffer("coarse-colors"), context.buffer("coarse-rows"),
                  context.buffer(buffers::kParamLabels.name));
  context.launch(kernel, static_cast<std::size_t>(size_.width), static_cast<std::size_t>(size_.height), 16, 4);
}

}  // namespace pastel
