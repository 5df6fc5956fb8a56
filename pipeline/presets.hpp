#pragma once
#include <string>
#include <vector>

#include "pipeline/image.hpp"

namespace pastel {

// Stroke parameters of one region (pastel paper, Table 1): bold-noise rectangle l x w, thick filter extent
// S along and T across the stroke, angular spread τ in degrees, and density, the fraction of the area the
// darts' rectangles add up to (coverage; 1 covers the region once on average).
struct StrokeParams {
  float length = 35.0f;
  float width = 3.0f;
  int along = 31;
  int across = 1;
  float spread_degrees = 15.0f;
  float density = 2.5f;
};

struct Preset {
  std::string name;
  std::string origin;  // which picture and region of Table 1 it comes from
  StrokeParams stroke;
};

// Parameters of the pencil styles: Sun & Huang's noise λ1, λ2, the dark noise level (negative: the region's
// mean, the paper's default) and variation threshold T, the LIC half length in steps of one pixel, and the
// outline darkness.
struct PencilPreset {
  std::string name;
  std::string origin;
  float lambda1 = 0.7f;
  float lambda2 = 0.3f;
  float noise_min = -1.0f;
  float variation_threshold = 0.7f;
  int lic_steps = 15;
  float outline = 0.5f;
  float tone = 0.0f;  // how far the hatching follows the photo's tone (0: Sun & Huang's own)
  // SegmentOptions::reduction. 1: full size, as the paper has it, except that with line outlines a photo of a
  // quarter megapixel or more is segmented at half size (pipeline/styles.cpp).
  int segment_reduction = 1;
  float lic_step = 1.0f;      // pixels per LIC step: the streak is lic_steps x lic_step long each way
};

const std::vector<Preset>& presets();
const std::vector<PencilPreset>& pencil_presets();
const PencilPreset& find_pencil_preset(const std::string& name);
// Throws pastel::Error naming the known presets when `name` is not one of them.
const Preset& find_preset(const std::string& name);
// The range of each stroke parameter, under the field name validate()'s messages use (the CLI and the region
// files name the same ranges by their flags and keys).
struct StrokeRange {
  const char* field;
  double low, high;
};
namespace stroke_ranges {
inline constexpr StrokeRange kLength{"stroke.length", 1, 400};
inline constexpr StrokeRange kWidth{"stroke.width", 1, 100};
inline constexpr StrokeRange kAlong{"stroke.along", 0, 200};
inline constexpr StrokeRange kAcross{"stroke.across", 0, 50};
inline constexpr StrokeRange kSpread{"stroke.spread_degrees", 0, 90};
inline constexpr StrokeRange kDensity{"stroke.density", 0.01, 8};
}  // namespace stroke_ranges
// Throws pastel::Error naming the field ("stroke.length must be in [1, 400], got 500") for parameters outside
// those ranges.
void validate(const StrokeParams& stroke);

// Stroke sizes are given at the reference size, the size of Table 1's pictures (468 to 1024 pixels wide):
// a picture whose diagonal lies between these gets them as they are, a larger or smaller one in
// proportion to its diagonal, so a 4000-pixel photo looks as a 1000-pixel one does.
constexpr double kReferenceDiagonalLow = 585.0;    // 468 x 351
constexpr double kReferenceDiagonalHigh = 1280.0;  // 1024 x 768
double automatic_stroke_scale(ImageSize size);
// l, w, S and T times `scale` (within the ranges validate() accepts); τ and density stay.
StrokeParams scale_stroke(const StrokeParams& stroke, double scale);

}  // namespace pastel
