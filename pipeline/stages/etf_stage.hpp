#pragma once
#include "pipeline/buffer_keys.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"

namespace pastel {

struct EtfOptions {
  float blur_sigma = 1.0f;  // the light blur before Sobel
  int radius = 5;
  int iterations = 3;
  float eta = 1.0f;
};

// Sobel gradient of the lightly blurred luminance ("gradient", "magnitude" normalized to [0,1]) and the edge
// tangent flow ("etf": unit vectors, zero where no direction is defined).
class EtfStage : public Stage {
 public:
  EtfStage(ImageSize size, EtfOptions options)
      : Stage("etf", {buffers::kLuma},
              {buffers::kGradient, buffers::kMagnitude, buffers::kEtf, buffers::scratch::kEtfBlurred,
               buffers::scratch::kEtfScratch, buffers::scratch::kEtfRowMax, buffers::scratch::kEtfTangent,
               buffers::scratch::kEtfTangentNext, buffers::scratch::kEtfDecay}),
        size_(size),
        options_(options) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  ParameterList parameters() const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;
  double reference_seconds() const override;

 private:
  ImageSize size_;
  EtfOptions options_;
};

}  // namespace pastel
