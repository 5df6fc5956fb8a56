#pragma once
#include <vector>

#include "pipeline/buffer_keys.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"
#include "pipeline/stroke_table.hpp"

namespace pastel {

enum class FilterMethod {
  Exact,  // eq. 4 sample by sample: the oracle, cost (2S+1)(2T+1)·angles per pixel
  Fast,   // running sums along discretized directions, piecewise-linear bilateral: cost independent of S, T
};

// Parses "exact" or "fast"; throws pastel::Error naming them otherwise.
FilterMethod parse_filter_method(const std::string& name);

constexpr int kMaxFilterOrientations = 64;

// The fast filter's directions for a box of half length S and half width T: a thin box resolves finer
// angles (the exact filter's few angular samples stay distinct lines), so K grows with (2S+1)/(2T+1), from
// 12 (smearing rows: a wide box hides a 15-degree step; 16 measured no better) to 24 (thin ones: more only
// moves them past the exact filter's own rounding).
int default_orientations(int along, int across);

struct ThickFilterOptions {
  FilterMethod method = FilterMethod::Fast;
  float angle_step_degrees = 15.0f;  // angles sampled in [-τ, τ]: 2 ceil(τ / step) + 1
  float angle_sigma_ratio = 0.5f;    // σ1 = ratio · τ
  float intensity_sigma = 0.2f;      // σ2, in luminance units
  bool sharp_boundaries = false;     // never integrate across a segmentation boundary (exact method only)
  int orientations = 0;              // fast method: directions over 180 degrees (0: per (S, T), see below)
  float sample_offset = 0.0f;        // exact method: sub-pixel phase of the sampling lattice (see accuracy)
  // Fast method: the working set of one band of rows. Large enough that the halo rows and the cross boxes
  // redone per band cost little (1024x678 is one band), small enough for any device.
  std::size_t band_bytes = std::size_t{512} << 20;
  int intensity_bins = 0;  // fast method: levels of the bilateral weight (0: from σ2)
  bool monochrome = false;  // the noise's colours are grey (charcoal): the fast method filters one channel
};

// The thick convolution filter (eq. 4) of `layers` layers of premultiplied noise, from `first_layer` of
// `source` on ("filtered": (C, D)). `rows` is the stroke table the "strokes" buffer holds: the fast method runs
// once per distinct (S, T) in it. Each layer's result depends on that layer alone, so a stage per layer
// (into kFilteredLayers, gathered by GatherLayersStage) draws the same picture, on as many devices.
class ThickFilterStage : public Stage {
 public:
  ThickFilterStage(ImageSize size, int layers, ThickFilterOptions options, std::vector<StrokeRow> rows,
                   const ImageBufferKey& source = buffers::kNoise, const ImageBufferKey& target = buffers::kFiltered,
                   int first_layer = 0);
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  ParameterList parameters() const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;
  double reference_seconds() const override;

 private:
  ProgramKey program() const;
  int levels() const;
  // d c (or its grey) and d a layer, then the weight.
  std::size_t plane() const { return (options_.monochrome ? 2 : 4) * static_cast<std::size_t>(layers_) + 1; }
  std::size_t level_vectors() const { return (plane() * static_cast<std::size_t>(levels()) + 7) / 8; }
  int largest_orientations() const;  // the most directions any (S, T) group of the stroke table takes
  std::size_t line_steps() const;    // the step table's length: one line's steps a pass, for the largest band
  // The fast method runs on horizontal bands of the image (with halo rows the boxes reach), so its working
  // buffers stay within a fixed budget at any image size.
  int band_rows() const;
  int halo_rows() const;
  // One band covers the image: the filter reads the inputs in place instead of copies of their rows.
  bool single_band() const { return band_rows() >= size_.height; }
  std::size_t fast_bytes_per_pixel() const;
  bool exact() const { return options_.method == FilterMethod::Exact || options_.sharp_boundaries; }
  // In-range settings the filter cannot draw in reasonable time, or at all, are refused when it is built.
  void refuse_exact_work_beyond_bound() const;
  // The exact filter's samples over the image, and the stroke row that takes the most per pixel.
  std::pair<double, const StrokeRow*> exact_samples() const;
  void refuse_unresolved_intensity_sigma() const;
  void run_exact(StageContext& context);
  void run_fast(StageContext& context);

  ImageSize size_;
  int layers_;
  int first_layer_;
  ThickFilterOptions options_;
  std::vector<StrokeRow> rows_;
  ImageBufferKey source_;
  ImageBufferKey target_;
  std::string scratch_suffix_;
  std::string own(const std::string& scratch_name) const { return scratch_name + scratch_suffix_; }
};

// The layers filtered one stage each, gathered into one layered buffer for the composite.
class GatherLayersStage : public Stage {
 public:
  GatherLayersStage(ImageSize size, int layers);
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  int layers_;
};

}  // namespace pastel
