#include "pipeline/presets.hpp"

#include <algorithm>
#include <cmath>

#include "host/error.hpp"
#include "pipeline/named.hpp"
#include "pipeline/stages/stage_util.hpp"

namespace pastel {

const std::vector<Preset>& presets() {
  // Smearing rows (large S and T) get more pigment so the blended tone is solid; overlaying rows leave gaps.
  static const std::vector<Preset> table = {
      {"building", "Cherry: building", {35, 3, 31, 1, 15, 2.5f}},
      {"botanical", "Cherry: botanical (overlaying)", {9, 7, 20, 1, 40, 2.5f}},
      {"water", "Cherry: water (smearing)", {15, 2, 43, 5, 60, 3.0f}},
      {"leaves", "Tree: leaves", {15, 5, 20, 1, 40, 2.5f}},
      {"sky", "Tree: sky", {15, 2, 43, 1, 60, 3.0f}},
      {"trunk", "Tree: trunk", {35, 3, 43, 1, 15, 2.5f}},
      {"grass", "Tree: grass", {7, 3, 20, 1, 40, 2.5f}},
      {"skin", "Casy: skin (smearing)", {2, 1, 43, 8, 35, 2.5f}},
      {"hair", "Casy: hair (smearing)", {10, 2, 43, 8, 35, 3.0f}},
      {"cloth", "Casy: cloth (overlaying)", {35, 3, 43, 1, 15, 2.5f}},
      {"background", "Casy: background", {25, 4, 43, 1, 15, 2.5f}},
      {"all-smearing", "Pear: all (smearing)", {10, 1, 50, 10, 60, 3.0f}},
      {"label", "Shoes: label", {40, 5, 43, 1, 15, 2.5f}},
      {"others", "Shoes: others", {5, 3, 43, 1, 15, 2.5f}},
      {"beach-fg", "Beach: foreground", {100, 5, 43, 1, 60, 2.5f}},
      {"beach-bg", "Beach: background", {100, 5, 43, 1, 15, 2.5f}},
      // Not in Table 1: the charcoal of Fig. 19/23, broad sticks, short smear.
      {"charcoal", "Fig. 19/23: charcoal (ours)", {25, 5, 20, 2, 20, 2.5f}},
  };
  return table;
}

const std::vector<PencilPreset>& pencil_presets() {
  static const std::vector<PencilPreset> table = {
      {"pencil", "Sun & Huang defaults: λ1 0.7, λ2 0.3, max 255, min R_i, T 0.7", 0.7f, 0.3f, -1.0f, 0.7f, 15, 0.5f},
      // Mao et al.'s 15 px streak in 10 steps of 1.5 px, as pencil-drawn's (below).
      {"pencil-classic", "Mao et al.'s LIC filter (noise white with p = I/255)", 0.7f, 0.3f, -1.0f, 0.7f, 10, 0.5f,
       0.0f, 1, 1.5f},
      {"pencil-long", "Sun & Huang, long strokes", 0.7f, 0.3f, -1.0f, 0.7f, 30, 0.4f},
      {"pencil-dark", "Sun & Huang with min 0 and λ1 0.9, λ2 0.5: the photo's contrast", 0.9f, 0.5f, 0.0f, 0.7f, 15,
       0.6f},
      // The tool's default for --style pencil: Sun & Huang's values, the hatching brought most of the way to
      // the photo's tone (further darkens the drawing but drowns fainter lines), and full-strength lines to
      // carry the contours over that tone: on seven photos ssim2 0.71, edge recall 0.93 at tone 0.6 and
      // outline 1 with pencil_lines(); 0.73 and 0.86 at tone 0.4 and outline 0.8, with weaker lines. Its
      // regions only steer the hatching (directions, noise levels), so they are found at half size; its LIC
      // takes 10 steps of 1.5 px, the paper's 15 px streak in two thirds of the samples (no visible change).
      {"pencil-drawn", "ours: Sun & Huang's values, hatching 0.6 of the way to the photo's tone, firm lines", 0.7f,
       0.3f, -1.0f, 0.7f, 10, 1.0f, 0.6f, 2, 1.5f},
  };
  return table;
}

const PencilPreset& find_pencil_preset(const std::string& name) {
  return find_named(pencil_presets(), name, "pencil preset");
}

const Preset& find_preset(const std::string& name) { return find_named(presets(), name, "preset"); }

namespace {
// In float, as the fields hold them: 0.01 as a float is just under the double 0.01.
void check_range(const StrokeRange& range, double value) {
  const auto v = static_cast<float>(value);
  if (!(v >= static_cast<float>(range.low) && v <= static_cast<float>(range.high))) {
    throw Error(std::string(range.field) + " must be in [" + rounded(range.low, 6) + ", " + rounded(range.high, 6) +
                "], got " + rounded(value, 9));
  }
}
}  // namespace

void validate(const StrokeParams& stroke) {
  using namespace stroke_ranges;
  check_range(kLength, stroke.length);
  check_range(kWidth, stroke.width);
  check_range(kAlong, stroke.along);
  check_range(kAcross, stroke.across);
  check_range(kSpread, stroke.spread_degrees);
  check_range(kDensity, stroke.density);
}

double automatic_stroke_scale(ImageSize size) {
  const double diagonal = std::hypot(static_cast<double>(size.width), static_cast<double>(size.height));
  return diagonal / std::clamp(diagonal, kReferenceDiagonalLow, kReferenceDiagonalHigh);
}

StrokeParams scale_stroke(const StrokeParams& stroke, double scale) {
  if (scale == 1.0) return stroke;
  StrokeParams scaled = stroke;
  using namespace stroke_ranges;
  scaled.length = static_cast<float>(std::clamp(stroke.length * scale, kLength.low, kLength.high));
  scaled.width = static_cast<float>(std::clamp(stroke.width * scale, kWidth.low, kWidth.high));
  scaled.along = static_cast<int>(std::clamp(std::round(stroke.along * scale), kAlong.low, kAlong.high));
  // A thick filter keeps at least its one pixel of width.
  scaled.across = static_cast<int>(
      std::clamp(std::round(stroke.across * scale), stroke.across > 0 ? 1.0 : kAcross.low, kAcross.high));
  return scaled;
}

}  // namespace pastel
