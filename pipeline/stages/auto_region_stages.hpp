#pragma once
#include <memory>

#include "pipeline/buffer_keys.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"
#include "pipeline/stroke_table.hpp"

namespace pastel {

// A strong edge for the features: a Sobel magnitude (of the ETF stage's lightly blurred luma, which
// turns a sharp step of contrast h into about 3.2 h) over this, a luma step of about 6%.
constexpr float kFeatureEdgeThreshold = 0.2f;

// Per pixel (float8): L*, a*, b*, |Lab|^2, gradient energy, strong edge (0/1), skin-like (0/1), padding.
class PixelFeaturesStage : public Stage {
 public:
  explicit PixelFeaturesStage(ImageSize size)
      : Stage("pixel-features", {buffers::kRgb, buffers::kGradient}, {buffers::kPixelFeatures}), size_(size) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
};

// The coarse regions of the analysis, as the render reads them.
struct CoarseRegionMap {
  ImageSize small;
  int factor = 1;
  std::vector<std::uint32_t> labels;  // per analysis pixel, the coarse region
  std::vector<float> colors;          // per coarse region, mean RGBA (the upsampling compares to it)
  std::vector<unsigned char> rows;    // per coarse region, its row of the stroke table
};

// Uploads the stroke table ("strokes") and carries the coarse region map to full resolution as
// "param-labels" (kernels/auto_regions.cl: upsample_regions), in place of StrokeParametersStage.
class AutoParamLabelsStage : public Stage {
 public:
  AutoParamLabelsStage(ImageSize size, std::vector<StrokeRow> rows, std::shared_ptr<const CoarseRegionMap> map)
      : Stage("auto-param-labels", {buffers::kRgb},
              {buffers::kStrokes, buffers::kParamLabels, buffers::scratch::kCoarseLabels,
               buffers::scratch::kCoarseColors, buffers::scratch::kCoarseRows}),
        size_(size),
        rows_(std::move(rows)),
        map_(std::move(map)) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  std::vector<StrokeRow> rows_;
  std::shared_ptr<const CoarseRegionMap> map_;
};

}  // namespace pastel
