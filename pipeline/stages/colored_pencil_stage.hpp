#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "pipeline/buffer_keys.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"
#include "pipeline/palette.hpp"

namespace pastel {

// One region's pencils: the bottom layer's (the one with more total density) and the top layer's.
struct PencilPair {
  int bottom = 0;
  int top = 1;
  float transparency = 0.5f;
  bool swapped = false;  // the bottom pencil is the gamut's second colour
  float error = 0.0f;    // the search's score: mean error over the region's colours plus the hue prior
};

struct ColorSearchOptions {
  std::vector<float> transparencies{0.3f, 0.6f};
  int samples_per_region = 128;  // pixels read per region, evenly spaced in raster order
  int colors_per_region = 12;    // the weighted colours they are summarized in (summarize_colors)
  bool fit_gamut = false;        // move the sRGB cube's ranges into each gamut's before projecting
  float variance_weight = 0.05f;  // 0: the low-passed drawing's colour only; see pastel_lowpass_error
  // Added to a pair's mean error: this times the mean hue mismatch (pastel_hue_mismatch) of its two pencils
  // with the region's mean colour, so pencils near the hue one sees win over an odd mix that averages to
  // it. 0: colour error only.
  float hue_prior = 1.0f;
  // The search scores at most this many candidates per launch (16 MiB of errors on the device and the host),
  // in order, whatever the palette and the number of regions: a 64-pencil set over 100 000 tiny regions
  // would otherwise need 3 GiB at once.
  std::size_t candidates_per_launch = std::size_t{1} << 22;
  // With a user region map (per pixel, a row): per row, the pencils (palette indices) its segmentation
  // regions may use; empty: all. Two pencils fix the pair; the search still picks order and transparency.
  std::shared_ptr<const std::vector<unsigned char>> region_map;
  std::vector<std::vector<int>> allowed_by_row;
};

// The best pair of pencils for every region: the mean error over the region's summarized colours of every
// ordered pair and transparency that could win ("pencil-candidates", scored into "pencil-errors"; the others
// are ruled out by their hue prior alone), the winner per region with the hue prior on the host ("pencil-pairs":
// bottom, top, transparency, swapped; "pencil-gamuts": its gamut; "pencil_pairs" on the blackboard).
class ColorSearchStage : public Stage {
 public:
  ColorSearchStage(ImageSize size, Palette palette, ColorSearchOptions options)
      : Stage(
            "color-search", {buffers::kRgb, buffers::kLabels},
            {buffers::scratch::kPencilPairGamuts, buffers::scratch::kPencilSamples, buffers::scratch::kPencilCandidates,
             buffers::scratch::kPencilErrors, buffers::kPencilPairs, buffers::kPencilGamuts}),
        size_(size),
        palette_(std::move(palette)),
        options_(std::move(options)) {
    reads(board::kRegionCount);
    reads(board::kLabels);
    writes(board::kPencilPairs);
    writes(board::kSearchCandidates);
  }
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  ParameterList parameters() const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  // Settings whose search would take minutes (every pixel its own region, say) are refused before it starts.
  void refuse_work_beyond_bound(std::size_t regions, std::size_t candidates, std::size_t width) const;
  // The steps of finding each region's known score (scoring its near pairs on the host).
  double known_score_work(std::size_t regions, std::size_t width) const;
  ImageSize size_;
  Palette palette_;
  ColorSearchOptions options_;
};

// Each pixel's two densities on its region's gamut, as tones (1 - density) for the noise stages.
class PencilDensitiesStage : public Stage {
 public:
  explicit PencilDensitiesStage(ImageSize size)
      : Stage("pencil-densities", {buffers::kRgb, buffers::kLabels, buffers::kPencilGamuts, buffers::kPencilPairs},
              {buffers::kToneBottom, buffers::kToneTop}),
        size_(size) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
};

struct KmCompositeOptions {
  std::array<float, 3> paper_color{0.97f, 0.96f, 0.93f};
  float paper_texture = 0.1f;
  float grain = 0.3f;
  float thickness = 1.0f;  // the KM thickness of a full stroke
  // Stroke density as the share of the pixel covered (the search's model), or as layer thickness (the
  // paper's wording, darker and dominated by the top pencil).
  bool density_is_thickness = false;
};

// The Kubelka-Munk composite of the two LIC stroke layers over the paper ("picture"), from each region's
// pencils: KM primaries ("pencil-primaries") or pigments ("pencil-pigments") computed on the host.
class KmCompositeStage : public Stage {
 public:
  KmCompositeStage(ImageSize size, Palette palette, KmCompositeOptions options,
                   const ImageBufferKey& target = buffers::kPicture)
      : Stage("km-composite",
              {buffers::kLicBottom, buffers::kLicTop, buffers::kPaper, buffers::kLabels, buffers::kPencilPairs},
              {target, buffers::scratch::kPencilPrimaries, buffers::scratch::kPencilPigments}),
        size_(size),
        palette_(std::move(palette)),
        options_(options),
        target_(with_layout_of(target, buffers::kPicture)) {
    reads(board::kRegionCount);
    reads(board::kPencilPairs);
  }
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ProgramKey program() const;
  ImageSize size_;
  Palette palette_;
  KmCompositeOptions options_;
  ImageBufferKey target_;
};

}  // namespace pastel
