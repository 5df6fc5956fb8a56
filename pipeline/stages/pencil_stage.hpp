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
                   const ImageBufferKey& tone = buffers::kLuma, const ImageBufferKey& output = buffers::kPencilNoise)
      : Stage(output, {tone, buffers::kLabels, buffers::kRegionColor}, {output}),
        size_(size),
        options_(options),
        seed_(seed),
        tone_(with_layout_of(tone, buffers::kLuma)),
        output_(with_layout_of(output, buffers::kPencilNoise)) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  ParameterList parameters() const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  PencilNoiseOptions options_;
  std::uint32_t seed_;
  ImageBufferKey tone_;
  ImageBufferKey output_;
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
  // `noise` and `output`: of the pencil noise's layout; `field`: of the direction's (the ETF's is the same).
  // With `only_where` (a float a pixel), the pixels whose value there is 0 may get 0 instead of their
  // streamline's average (those of the kernel's groups of 8 that are 0 throughout), and every other pixel
  // gets its average: the detail pass reads its streaks only where its mask is above 0.
  LicStage(ImageSize size, LicOptions options, const ImageBufferKey& noise = buffers::kPencilNoise,
           const ImageBufferKey& field = buffers::kDirection, const ImageBufferKey& output = buffers::kLic,
           std::string only_where = {})
      : Stage(output, lic_inputs(noise, field, options.sharp_boundaries, only_where), {output, samples_of(output)}),
        size_(size),
        options_(options),
        noise_(with_layout_of(noise, buffers::kPencilNoise)),
        field_(with_layout_of(field, buffers::kDirection)),
        output_(with_layout_of(output, buffers::kPencilNoise)),
        only_where_(std::move(only_where)) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  ParameterList parameters() const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;
  double reference_seconds() const override;

 private:
  // The labels only with sharp boundaries: a LIC that does not read them need not wait for the segmentation
  // (the flow lines' LIC ran after it, its device idle while the host merged regions).
  static std::vector<std::string> lic_inputs(const ImageBufferKey& noise, const ImageBufferKey& field, bool sharp,
                                             const std::string& only_where) {
    std::vector<std::string> inputs{noise, field};
    if (sharp) inputs.push_back(buffers::kLabels);
    if (!only_where.empty()) inputs.push_back(only_where);
    return inputs;
  }
  // Scratch: each pixel's direction, noise and label together (lic_samples), one name per LIC of a graph.
  static std::string samples_of(const ImageBufferKey& output) { return std::string(output) + "-samples"; }
  ProgramKey program() const;
  ImageSize size_;
  LicOptions options_;
  ImageBufferKey noise_, field_, output_;
  std::string only_where_;
};

// "outlines" (or `output`): the segmentation boundaries as pencil lines of `strength` (0: none).
class OutlinesStage : public Stage {
 public:
  OutlinesStage(ImageSize size, float strength, const ImageBufferKey& output = buffers::kOutlines)
      : Stage(output, {buffers::kBoundaries}, {output}),
        size_(size),
        strength_(strength),
        output_(with_layout_of(output, buffers::kOutlines)) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  float strength_;
  ImageBufferKey output_;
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
      : Stage("pencil-tone", {buffers::kLic, buffers::kLuma},
              {buffers::kLicToned, buffers::scratch::kToneLicBlurred, buffers::scratch::kToneLumaBlurred,
               buffers::scratch::kToneScratch}),
        size_(size),
        options_(options),
        graphite_(graphite),
        paper_(paper) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  std::vector<ProgramKey> programs() const override;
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
  PencilLayerStage(ImageSize size, std::array<float, 3> graphite, const ImageBufferKey& tone = buffers::kLic)
      : Stage("pencil-layer", {tone, buffers::kOutlines}, {buffers::kPencilLayer}),
        size_(size),
        graphite_(graphite),
        tone_(with_layout_of(tone, buffers::kLic)) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  std::array<float, 3> graphite_;
  ImageBufferKey tone_;
};

}  // namespace pastel
