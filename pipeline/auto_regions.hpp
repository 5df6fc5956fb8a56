#pragma once
#include <array>
#include <memory>
#include <vector>

#include "host/device.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"
#include "pipeline/presets.hpp"
#include "pipeline/regions.hpp"
#include "pipeline/stages/auto_region_stages.hpp"
#include "pipeline/styles.hpp"

namespace pastel {

// What the automatic stroke choice knows of one coarse region (README, "Automatic strokes").
struct RegionFeatures {
  double area = 0.0;                 // share of the picture
  double edge_density = 0.0;         // share of its pixels on a strong edge
  double gradient_rms = 0.0;         // root mean gradient energy (luma Sobel)
  double color_deviation = 0.0;      // root mean squared CIELAB distance from the region's mean colour
  double coherence = 0.0;            // |mean doubled-angle stroke direction|: 1 where every stroke runs one way
  double saliency = 0.0;             // region contrast with the rest of the photo, centre-weighted, max 1
  double skin = 0.0;                 // share of skin-coloured pixels
  std::array<double, 2> centroid{};  // in units of the image diagonal
  std::array<double, 3> mean_lab{};
  std::array<float, 3> mean_rgb{};
};

// How finely a region is drawn, 0 (smooth, smeared) to 1 (salient detail, short thin strokes): monotonic
// in detail and in saliency.
double region_detail(const RegionFeatures& features);
double fineness(const RegionFeatures& features);

// The stroke parameters the rule gives a region, at the reference size (presets.hpp).
StrokeParams auto_stroke(const RegionFeatures& features);

struct AutoRegionOptions {
  int analysis_side = 320;     // the photo is reduced by the integer factor that brings its longer side nearest this
  std::uint32_t regions = 32;  // the coarse regions the segmentation's regions are merged into
  // The segmentation of the reduced photo: fine, so that no region straddles a subject and its background
  // (at k 500 a cat's face and the blurred room behind it are one region); merging makes them coarse.
  SegmentOptions segment{0.8f, 60.0f, 20};
  std::array<float, 3> paper_color{0.96f, 0.94f, 0.88f};  // under transparent pixels, as the render shows them
};

struct AutoRegions {
  std::shared_ptr<CoarseRegionMap> map;  // rows: coarse region r uses stroke row r + 1
  std::vector<RegionFeatures> features;  // per coarse region
  std::vector<StrokeParams> strokes;     // per coarse region, at the reference size
  std::vector<StageTiming> stages;       // the analysis graphs' stages
  double wall_ms = 0.0;
};

// The stroke table of a render with this map: row 0 (used by no pixel) is the largest region's, then one
// row per coarse region.
std::vector<StrokeParams> stroke_table(const AutoRegions& regions);

// How strongly the detail pass refines an automatic picture by default (the command line's --detail).
constexpr float kAutoDetailStrength = 0.5f;

// The analysis's stages are placed and reported under their names after this prefix ("auto-etf").
inline constexpr const char* kAnalysisStagePrefix = "auto-";
// Their names so, as `--place` may name them.
std::vector<std::string> analysis_stage_names();
// The programs the analysis builds, in the order its stages first need them.
std::vector<ProgramKey> analysis_programs();

// Reduces the photo, segments it, merges the regions into coarse ones (Ward, on colour and detail),
// measures their features (per-pixel work on the device) and chooses each one's strokes.
AutoRegions analyse_regions(const Placement& placement, std::shared_ptr<const RawImage> image, const AutoRegionOptions& options);

// The defaults of `pastel render` for pastel and charcoal (--preset auto): the analysis, with its stroke
// table and map put in `options`, and the detail pass at kAutoDetailStrength. Returns the analysis (its
// stages and time); the stroke scale is the caller's.
AutoRegions use_automatic_strokes(const Placement& placement, std::shared_ptr<const RawImage> image, StyleOptions& options);

}  // namespace pastel
