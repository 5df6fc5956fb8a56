#pragma once
#include <array>
#include <memory>

#include "pipeline/buffer_keys.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"

namespace pastel {

// Uploads decoded samples and turns them into float RGBA ("rgb") and luminance ("luma").
class LoadStage : public Stage {
 public:
  LoadStage(std::shared_ptr<const RawImage> image, std::array<float, 3> paper_color)
      : Stage("load", {}, {buffers::scratch::kSource, buffers::kRgb, buffers::kLuma}),
        image_(std::move(image)),
        paper_color_(paper_color) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  std::shared_ptr<const RawImage> image_;
  std::array<float, 3> paper_color_;
};

}  // namespace pastel
