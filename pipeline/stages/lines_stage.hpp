#pragma once
#include <string>
#include <vector>

#include "pipeline/buffer_keys.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"

namespace pastel {

// Kang, Lee & Chui's flow-based DoG lines (kernels/lines.cl), and how they are laid over a picture.
struct LineOptions {
  float strength = 0.0f;    // --lines: 0 (none) to 1
  float sigma_c = 1.0f;     // the DoG's centre σ across the flow (σs = 1.6 σc)
  float rho = 0.99f;        // the DoG's surround weight: below 1 a flat region gives a small positive response
  float sigma_m = 3.0f;     // the Gaussian along the flow curve
  float sharpness = 25.0f;  // of the soft threshold -tanh(sharpness H), in luminance units
  float shade = 0.3f;       // a line's colour: the picture's own times this (a darker stick of the same hue)
  bool black = false;       // near-black lines (charcoal)
};

// f(s) = G_σc(s) - ρ G_σs(s) at s = 0..reach, each Gaussian normalized over [-reach, reach].
std::vector<float> dog_weights(float sigma_c, float rho, int* reach);
// The LIC steps each way along the flow for Kang's G_σm: a box of half-length σm √3 has its variance.
int flow_steps(float sigma_m);

// "lines-across": step 1 of the flow-based DoG, from "luma" across "etf". A LicStage smooths it along the
// flow into "lines-along", and LinesCompositeStage thresholds and lays it.
class LinesStage : public Stage {
 public:
  LinesStage(ImageSize size, LineOptions options)
      : Stage("lines", {buffers::kLuma, buffers::kEtf}, {buffers::kLinesAcross}), size_(size), options_(options) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  ParameterList parameters() const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  LineOptions options_;
};

// `target`: `source` with the lines laid over it.
class LinesCompositeStage : public Stage {
 public:
  // `source` and `target`: pictures (RGBA).
  LinesCompositeStage(ImageSize size, LineOptions options, float grain, const ImageBufferKey& source,
                      const ImageBufferKey& target)
      : Stage("lines-composite", {source, buffers::kLinesAlong, buffers::kPaper}, {target}),
        size_(size),
        options_(options),
        grain_(grain),
        source_(with_layout_of(source, buffers::kPicture)),
        target_(with_layout_of(target, buffers::kPicture)) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  LineOptions options_;
  float grain_;
  ImageBufferKey source_, target_;
};

// Which outlines the pencil styles draw: Kang's lines (default), the paper's region boundaries, or both.
enum class OutlineSource { Lines, Regions, Both };
// Parses "lines", "regions" or "both"; throws pastel::Error naming them otherwise.
OutlineSource parse_outline_source(const std::string& name);

// "outlines" for the pencil layer from "lines-along" (and, with regions, the larger of it and
// "region-outlines"), `strength` dark at most.
class LineOutlinesStage : public Stage {
 public:
  LineOutlinesStage(ImageSize size, LineOptions options, float strength, bool with_regions);
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  LineOptions options_;
  float strength_;
  bool with_regions_;
};

}  // namespace pastel
