#include "pipeline/stages/auto_region_stages.hpp"

#include <boost/compute/types/fundamental.hpp>

#include "pipeline/stages/stage_util.hpp"

namespace pastel {

namespace {
const ProgramKey kAutoRegionsProgram{"auto_regions.cl", ""};
}  // namespace

namespace scratch = buffers::scratch;

std::vector<BufferSpec> PixelFeaturesStage::specs(const Blackboard&) const {
  return {buffers::kPixelFeatures.spec(size_)};
}

std::vector<ProgramKey> PixelFeaturesStage::programs() const { return {kAutoRegionsProgram}; }

void PixelFeaturesStage::run(StageContext& context) {
  auto kernel = context.kernel(kAutoRegionsProgram, "pixel_features");
  const int count = static_cast<int>(size_.pixels());
  kernel.set_args(context.buffer(buffers::kRgb), context.buffer(buffers::kGradient), count, kFeatureEdgeThreshold,
                  context.buffer(buffers::kPixelFeatures));
  context.launch(kernel, (static_cast<std::size_t>(count) + 7) / 8, 0, 16);
}

std::vector<BufferSpec> AutoParamLabelsStage::specs(const Blackboard&) const {
  const std::size_t regions = map_->rows.size();
  return {buffers::kStrokes.spec(rows_.size()), buffers::kParamLabels.spec(size_),
          scratch::kCoarseLabels.spec(map_->labels.size()), scratch::kCoarseColors.spec(regions),
          scratch::kCoarseRows.spec(regions)};
}

std::vector<ProgramKey> AutoParamLabelsStage::programs() const { return {kAutoRegionsProgram}; }

void AutoParamLabelsStage::run(StageContext& context) {
  upload(context, buffers::kStrokes, rows_);
  upload(context, scratch::kCoarseLabels, map_->labels);
  upload(context, scratch::kCoarseColors, map_->colors);
  upload(context, scratch::kCoarseRows, map_->rows);
  auto kernel = context.kernel(kAutoRegionsProgram, "upsample_regions");
  kernel.set_args(context.buffer(buffers::kRgb), size_.width, size_.height, context.buffer(scratch::kCoarseLabels),
                  map_->small.width, map_->small.height, 1.0f / static_cast<float>(map_->factor),
                  context.buffer(scratch::kCoarseColors), context.buffer(scratch::kCoarseRows),
                  context.buffer(buffers::kParamLabels));
  context.launch(kernel, static_cast<std::size_t>(size_.width), static_cast<std::size_t>(size_.height), 16, 4);
}

}  // namespace pastel
