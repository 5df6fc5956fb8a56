#pragma once
// A render's settings, described once: the command line's `render` flags and the library's
// pastel::Options::settings are parsed by the same CLI11 description and resolved into StyleOptions by the
// same code, so the two front ends take the same names, ranges and refusals.
#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "pipeline/auto_regions.hpp"
#include "pipeline/placement.hpp"
#include "pipeline/styles.hpp"

namespace pastel {

struct RenderSettings {
  std::string style = "pastel";
  std::string preset;  // default: the style's own (auto for pastel and charcoal, pencil, pencil-classic)
  std::optional<float> length, width, spread, density;
  std::optional<int> along, across;
  std::optional<float> lambda1, lambda2, variation_threshold, outline, noise_min, tone;
  std::optional<int> lic_length;
  std::optional<float> lic_step;
  std::string composite = "media";
  std::string outline_source = "lines";
  std::string palette = "artist-24";
  std::string boundaries = "soft";
  std::vector<float> transparencies;
  std::optional<float> hatch;
  std::optional<float> hue_prior;
  bool fit_gamut = false;
  std::string km_mode = "coverage";
  std::string saturated_on = "top";
  std::string filter = "fast";
  double filter_band_mib = 512.0;
  std::string regions, region_presets;
  std::optional<double> stroke_scale;
  std::optional<float> detail, lines;
  bool darker = false;
  std::set<std::string> given;  // the flags named ("--seg-k"), as CLI11 spells them
  StyleOptions options;
};

// Adds every settings flag to `render` (a CLI11 app or subcommand), in help groups by the styles they
// concern; the values land in `settings`.
void add_render_settings(CLI::App& render, RenderSettings& settings);

// After `render` has parsed: which flags were named.
void record_given_settings(const CLI::App& render, RenderSettings& settings);

// The style named, once the flags it ignores are refused (naming one would silently change nothing).
Style checked_style(const RenderSettings& settings);

// What the settings make of a style before the photo is read: every value validated, with the flag's name
// in the message.
struct ResolvedSettings {
  Style style = Style::Pastel;
  bool automatic = false;  // strokes chosen per region by an analysis of the photo
  StrokeParams stroke;     // the named (or fallback) preset with the stroke flags over it
};
ResolvedSettings resolve_settings(RenderSettings& settings, Style style, const Placement& placement);

// The parts that depend on the photo: the stroke scale from its size, the automatic strokes (their
// analysis is returned, for its stage times) and a user region map.
AutoRegions fit_settings_to_photo(RenderSettings& settings, const ResolvedSettings& resolved,
                                  const Placement& placement, const std::shared_ptr<const RawImage>& image);

// The programs a render of the photo with these settings builds (before fit_settings_to_photo: the
// analysis's, then the style's), so that a start with empty caches can build them ahead.
std::vector<ProgramKey> programs_to_render(const RenderSettings& settings, const ResolvedSettings& resolved,
                                           const std::shared_ptr<const RawImage>& image);

}  // namespace pastel
