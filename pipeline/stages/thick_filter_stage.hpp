#pragma once
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"

namespace pastel {

struct ThickFilterOptions {
  float angle_step_degrees = 15.0f;  // angles sampled in [-τ, τ]: 2 ceil(τ / step) + 1
  float angle_sigma_ratio = 0.5f;    // σ1 = ratio · τ
  float intensity_sigma = 0.2f;      // σ2, in luminance units
  bool sharp_boundaries = false;     // never integrate across a segmentation boundary
};

// The exact thick convolution filter (eq. 4) of every layer's premultiplied noise ("filtered": (C, D)).
class ThickFilterStage : public Stage {
 public:
  ThickFilterStage(ImageSize size, int layers, ThickFilterOptions options, std::string source = "noise",
                   std::string target = "filtered")
      : Stage("thick-filter", {source, "luma", "direction", "param-labels", "strokes", "labels"},
              {target, "thick-filter-weights"}),
        size_(size),
        layers_(layers),
        options_(options),
        source_(std::move(source)),
        target_(std::move(target)) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  ParameterList parameters() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  int layers_;
  ThickFilterOptions options_;
  std::string source_;
  std::string target_;
};

}  // namespace pastel
