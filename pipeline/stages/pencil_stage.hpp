#pragma once
#include <array>
#include <cstdint>

#include "pipeline/buffer_keys.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"

namespace pastel {

enum class NoiseRule { Region, Classic };

// Sun & Huang's region-based white noise; values in 0..255 units, a negative min means the region's mean.
struct PencilNoiseOptions {
  NoiseRule rule = NoiseRule::Region;
  float lambda1 = 0.7f;
  float lambda2 = 0.3f;
  float max1 = 255.0f, max2 = 255.0f;
  float min1 = -1.0f, min2 = -1.0f;
};

// "pencil-noise": white noise whose chance of white follows the pixel's intensity (classic) or the region
// rule of Sun & Huang §4.2 (thresholds from the region mean "region-color".w).
// `tone` names the intensity it follows and `output` the noise, so layered styles run one per layer.
class PencilNoiseStage : public Stage {
 public:
  PencilNoiseStage(ImageSize size, PencilNoiseOptions options, std::uint32_t seed,
                   std::string tone = buffers::kLuma.name, std::string output = "pencil-noise")
      : Stage(output, {tone, buffers::kLabels.name, buffers::kRegionColor.name}, {output}),
        size_(size),
        options_(options),
        seed_(seed),
        tone_(std::move(tone)),
        output_(std::move(output)) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  ParameterList parameters() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  PencilNoiseOptions options_;
  std::uint32_t seed_;
  std::string tone_;
  std::string output_;
};

struct LicOptions {
  int steps = 15;     // per side: the kernel spans 2 steps + 1 samples
  float step = 1.0f;  // pixels
  bool sharp_boundaries = false;
};

// "lic": line integral convolution of "pencil-noise" along the curved streamlines of "direction" (other
// names for layered styles).
class LicStage : public Stage {
 public:
  LicStage(ImageSize size, LicOptions options, std::string noise = "pencil-noise",
           std::string field = buffers::kDirection.name, std::string output = "lic")
      : Stage(output, {noise, field, buffers::kLabels.name}, {output}),
        size_(size),
        options_(options),
        noise_(std::move(noise)),
        field_(std::move(field)),
        output_(std::move(output)) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  ParameterList parameters() const override;
  void run(StageContext& context) override;
  double reference_seconds() const override;

 private:
  ImageSize size_;
  LicOptions options_;
  std::string noise_, field_, output_;
};

// "outlines" (or `output`): the segmentation boundaries as pencil lines of `strength` (0: none).
class OutlinesStage : public Stage {
 public:
  OutlinesStage(ImageSize size, float strength, std::string output = "outlines")
      : Stage(output, {buffers::kBoundaries.name}, {output}),
        size_(size),
        strength_(strength),
        output_(std::move(output)) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  float strength_;
  std::string output_;
};

// "lic-toned": the LIC result brought to the photo's tone at the scale of `sigma` (kernels/pencil.cl:
// follow_tone), for a graphite layer of luminance `graphite` over paper of luminance `paper`.
struct PencilToneOptions {
  float strength = 0.0f;  // --tone: 0 keeps Sun & Huang's tone, 1 follows the photo's
  float sigma = 8.0f;     // pixels
};

class PencilToneStage : public Stage {
 public:
  PencilToneStage(ImageSize size, PencilToneOptions options, float graphite, float paper)
      : Stage("pencil-tone", {"lic", buffers::kLuma.name},
              {"lic-toned", "tone-lic-blurred", "tone-luma-blurred", "tone-scratch"}),
        size_(size),
        options_(options),
        graphite_(graphite),
        paper_(paper) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  PencilToneOptions options_;
  float graphite_, paper_;
};

// "pencil-layer": the graphite layer (colour, density) the composite stage lays over the paper, from the
// LIC result `tone` ("lic", or "lic-toned").
class PencilLayerStage : public Stage {
 public:
  PencilLayerStage(ImageSize size, std::array<float, 3> graphite, std::string tone = "lic")
      : Stage("pencil-layer", {tone, "outlines"}, {"pencil-layer"}),
        size_(size),
        graphite_(graphite),
        tone_(std::move(tone)) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  std::array<float, 3> graphite_;
  std::string tone_;
};

}  // namespace pastel
