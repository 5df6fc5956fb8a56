#include "api/render_settings.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <utility>

#include "apps/region_map.hpp"
#include "host/error.hpp"
#include "pipeline/palette.hpp"
#include "pipeline/presets.hpp"
#include "pipeline/stages/stage_util.hpp"

namespace pastel {
namespace {

constexpr float kColoredPencilSegmentK = 100.0f;
// Below a twentieth every stroke is at its least (1 pixel wide, 1 long): smaller scales change nothing.
constexpr double kLeastStrokeScale = 0.05, kMostStrokeScale = 20.0;

std::string style_help() {
  std::string help = "the drawing to make:";
  for (const auto& def : style_registry()) help += std::string("\n  ") + def.name + ": " + def.summary;
  return help;
}

// Runs `check` (a validation of the library's own ranges, none of which depends on the photo's size),
// rewriting the field its message names to the flag that sets it.
template <class Check>
void with_flag_names(Check check) {
  static const std::pair<const char*, const char*> kFlags[] = {{"composite.grain", "--grain"},
                                                               {"lines.strength", "--lines"},
                                                               {"detail.strength", "--detail"},
                                                               {"stroke_scale", "--stroke-scale"},
                                                               {"etf.radius", "--etf-radius"},
                                                               {"etf.iterations", "--etf-iterations"},
                                                               {"segment.sigma", "--seg-sigma"},
                                                               {"segment.k", "--seg-k"},
                                                               {"segment.min_size", "--seg-min-size"},
                                                               {"segment.reduction", "the segmentation's reduction"},
                                                               {"layers", "--layers"},
                                                               {"coordination.strength", "--coordination"},
                                                               {"jitter_degrees", "--jitter"},
                                                               {"filter.intensity_sigma", "--intensity-sigma"},
                                                               {"filter.angle_sigma_ratio", "--angle-sigma"},
                                                               {"filter.orientations", "--filter-orientations"},
                                                               {"filter.intensity_bins", "--filter-bins"},
                                                               {"pencil.noise.lambda1", "--lambda1"},
                                                               {"pencil.noise.lambda2", "--lambda2"},
                                                               {"pencil.noise.max", "--noise-max"},
                                                               {"pencil.noise.min", "--noise-min"},
                                                               {"pencil.lic.steps", "--lic-length"},
                                                               {"pencil.lic.step", "--lic-step"},
                                                               {"pencil.outline", "--outline"},
                                                               {"pencil.tone.strength", "--tone"},
                                                               {"colored.search.transparencies", "--transparency"},
                                                               {"colored.search.hue_prior", "--hue-prior"},
                                                               {"colored.hatch_degrees", "--hatch-angle"},
                                                               {"colored.lic.steps", "--lic-length"},
                                                               {"segment.variation_threshold", "--variation-threshold"},
                                                               {stroke_ranges::kLength.field, "stroke length -l"},
                                                               {stroke_ranges::kWidth.field, "stroke width -w"},
                                                               {stroke_ranges::kAlong.field, "filter length -S"},
                                                               {stroke_ranges::kAcross.field, "filter width -T"},
                                                               {stroke_ranges::kSpread.field, "angular spread --tau"},
                                                               {stroke_ranges::kDensity.field, "coverage --density"}};
  try {
    check();
  } catch (const Error& error) {
    const std::string message = error.what();
    for (const auto& [field, flag] : kFlags) {
      const std::string prefix = std::string(field) + " ";
      if (message.rfind(prefix, 0) == 0) throw Error(flag + message.substr(std::string(field).size()));
    }
    throw;
  }
}

// Every --place stage must be one the style's graph has (built here for a small stand-in photo).
void check_placed_stages(const Placement& placement, Style style, const StyleOptions& options, bool automatic) {
  if (placement.overrides().empty()) return;
  Graph graph;
  build_graph(graph, style, stand_in_photo({64, 64}), options);
  std::set<std::string> names;
  for (const auto& stage : graph.stages()) names.insert(stage->name());
  // The automatic strokes replace the stroke table by per-region rows, chosen by an analysis of the photo.
  if (automatic) {
    names.erase("stroke-parameters");
    names.insert("auto-param-labels");
    for (const auto& name : analysis_stage_names()) names.insert(name);
  }
  for (const auto& [stage, device] : placement.overrides()) {
    if (names.count(stage)) continue;
    std::string known;
    for (const auto& name : names) known += (known.empty() ? "" : ", ") + name;
    throw Error("--place: style " + style_name(style) + " has no stage '" + stage + "' (its stages: " + known + ")");
  }
}

// The stroke flags given, over `stroke`.
StrokeParams apply_stroke_settings(const RenderSettings& settings, StrokeParams stroke) {
  if (settings.length) stroke.length = *settings.length;
  if (settings.width) stroke.width = *settings.width;
  if (settings.along) stroke.along = *settings.along;
  if (settings.across) stroke.across = *settings.across;
  if (settings.spread) stroke.spread_degrees = *settings.spread;
  if (settings.density) stroke.density = *settings.density;
  with_flag_names([&] { validate(stroke); });
  return stroke;
}

// The pencil styles' parameters: the preset, then any flag given.
void apply_pencil_settings(const RenderSettings& settings, Style style, StyleOptions& options) {
  apply_pencil_preset(settings.preset.empty() ? default_pencil_preset(style) : find_pencil_preset(settings.preset),
                      options);
  if (settings.lambda1) options.pencil.noise.lambda1 = *settings.lambda1;
  if (settings.lambda2) options.pencil.noise.lambda2 = *settings.lambda2;
  if (settings.variation_threshold) options.segment.variation_threshold = *settings.variation_threshold;
  if (settings.noise_min) options.pencil.noise.min1 = options.pencil.noise.min2 = *settings.noise_min;
  if (settings.lic_length) options.pencil.lic.steps = *settings.lic_length;
  if (settings.lic_step) options.pencil.lic.step = *settings.lic_step;
  if (settings.outline) options.pencil.outline = *settings.outline;
  if (settings.tone) options.pencil.tone.strength = *settings.tone;
  options.pencil.outline_source = parse_outline_source(settings.outline_source);
  options.pencil.lic.sharp_boundaries = options.filter.sharp_boundaries;
}

// Settings each in range that together leave the paper blank, or are contradictory, are refused.
void refuse_settings_that_draw_nothing(const StyleOptions& options, Style style) {
  if (style != Style::Pencil) return;
  const auto& noise = options.pencil.noise;
  if (noise.min1 >= 0.0f && noise.min1 > noise.max1) {
    throw Error("--noise-min " + rounded(noise.min1, 4) + " is above --noise-max " + rounded(noise.max1, 4) +
                " (the dark level over the light one)");
  }
  const bool one_level = (noise.lambda1 == 0.0f && noise.lambda2 == 0.0f) || noise.min1 == noise.max1;
  if (one_level && options.pencil.outline == 0.0f && options.pencil.tone.strength == 0.0f) {
    throw Error(
        "these pencil settings draw nothing but paper: noise of one level (--lambda1 and --lambda2 0, or "
        "--noise-min equal to --noise-max), no outlines (--outline 0) and no tone (--tone 0); raise one of them");
  }
}

// A palette whose every pencil is the paper's colour draws nothing that shows.
void refuse_invisible_palette(const Palette& palette, const std::array<float, 3>& paper) {
  constexpr float kVisible = 0.05f;  // in sRGB units: about 12 of 255
  for (const auto& pencil : palette.pencils) {
    const float distance = std::hypot(pencil.srgb[0] - paper[0], pencil.srgb[1] - paper[1], pencil.srgb[2] - paper[2]);
    if (distance >= kVisible) return;
  }
  throw Error("palette '" + palette.name + "': every pencil is within " + rounded(kVisible * 255, 2) +
              " of 255 of the paper's colour, so nothing would show");
}

int pencil_index(const Palette& palette, const std::string& name) {
  for (std::size_t i = 0; i < palette.pencils.size(); ++i)
    if (palette.pencils[i].name == name) return static_cast<int>(i);
  throw Error("palette '" + palette.name + "' has no pencil named '" + name + "' (see `pastel palettes`)");
}

}  // namespace

void add_render_settings(CLI::App& render, RenderSettings& settings) {
  auto& o = settings.options;
  const std::string common = "Common", pastel = "Pastel and charcoal", filter = "Thick filter (pastel, charcoal)",
                    pencil = "Pencil", colored = "Colored pencil", segmentation = "Segmentation";
  render.add_option("--style", settings.style, style_help())->group(common);
  render
      .add_option("--preset", settings.preset,
                  "the style's preset, see `pastel presets`; auto (pastel, charcoal): chosen per region")
      ->group(common);
  render.add_option("--seed", o.seed, "seed of every random choice")->group(common);
  render
      .add_option("--lines", settings.lines,
                  "pastel, charcoal, colored-pencil: darkness of contours along flow-based DoG lines (0 none .. 1; "
                  "default 0.5 for charcoal and colored-pencil, else 0)")
      ->group(common);
  render.add_option("--regions", settings.regions, "label map: an image whose colours name regions")->group(common);
  render.add_option("--region-presets", settings.region_presets, "JSON from #rrggbb to preset (or preset + overrides)")
      ->group(common);

  render
      .add_option("--stroke-scale", settings.stroke_scale,
                  "multiply stroke sizes (given at the reference size) by this; default: from the image diagonal")
      ->group(pastel);
  render
      .add_option("--detail", settings.detail,
                  "strength of the detail pass, thin strokes where the picture misses the photo (0 off .. 1; "
                  "default 0.5 with --preset auto, else 0)")
      ->group(pastel);
  render.add_option("-l,--length", settings.length, "bold noise length l (pixels)")->group(pastel);
  render.add_option("-w,--width", settings.width, "bold noise width w (pixels)")->group(pastel);
  render.add_option("--density", settings.density, "pigment coverage (1: the area once)")->group(pastel);
  render.add_option("--layers", o.layers, "number of pigment layers")->group(pastel);
  render.add_option("--composite", settings.composite, "layer rendering: media (participating media) or alpha")
      ->group(pastel);
  render.add_option("--coordination", o.coordination.strength, "probability a stroke's colour is coordinated")
      ->group(pastel);
  render.add_flag("--darker", settings.darker, "coordinate towards darker colours (E = c^2)")->group(pastel);
  render.add_option("--saturated-on", settings.saturated_on, "layer of the most saturated strokes: top or bottom")
      ->group(pastel);
  render.add_option("--jitter", o.jitter_degrees, "random perturbation of stroke angles (degrees)")->group(pastel);
  render.add_option("--grain", o.composite.grain, "how much more pigment the paper's peaks catch")->group(pastel);
  render.add_option("--etf-radius", o.etf.radius, "edge tangent flow radius")->group(pastel);
  render.add_option("--etf-iterations", o.etf.iterations, "edge tangent flow iterations")->group(pastel);

  render.add_option("-S,--along", settings.along, "half length S (pixels)")->group(filter);
  render.add_option("-T,--across", settings.across, "half width T (pixels)")->group(filter);
  render.add_option("--tau", settings.spread, "angular spread (degrees)")->group(filter);
  render.add_option("--intensity-sigma", o.filter.intensity_sigma, "sigma2 on luminance")->group(filter);
  render.add_option("--angle-sigma", o.filter.angle_sigma_ratio, "sigma1 as a fraction of tau")->group(filter);
  render
      .add_flag("--sharp-boundaries", o.filter.sharp_boundaries,
                "never smear across segmentation boundaries (uses the exact thick filter)")
      ->group(filter);
  render.add_option("--filter", settings.filter, "fast (running sums) or exact (eq. 4 sample by sample)")
      ->group(filter);
  render.add_option("--filter-orientations", o.filter.orientations, "fast filter: directions over 180 degrees")
      ->group(filter);
  render.add_option("--filter-bins", o.filter.intensity_bins, "fast filter: intensity levels of the bilateral weight")
      ->group(filter);
  render
      .add_option("--filter-band-mib", settings.filter_band_mib, "fast filter: working memory per band of rows (MiB)")
      ->group(filter);

  render.add_option("--lambda1", settings.lambda1, "Sun & Huang's λ1 (pixels at or below their region's mean)")
      ->group(pencil);
  render.add_option("--lambda2", settings.lambda2, "Sun & Huang's λ2 (pixels above their region's mean)")
      ->group(pencil);
  render.add_option("--noise-max", o.pencil.noise.max1, "the light noise level max1 = max2 (0..255)")
      ->each([&o](const std::string&) { o.pencil.noise.max2 = o.pencil.noise.max1; })
      ->group(pencil);
  render
      .add_option("--noise-min", settings.noise_min, "the dark noise level min1 = min2 (0..255; -1: the region's mean)")
      ->group(pencil);
  render
      .add_option("--variation-threshold", settings.variation_threshold,
                  "Sun & Huang's T for uniform region directions")
      ->group(pencil);
  render.add_option("--lic-length", settings.lic_length, "LIC steps on each side of a pixel (colored pencil too)")
      ->group(pencil);
  render.add_option("--lic-step", settings.lic_step, "LIC step in pixels")->group(pencil);
  render.add_option("--outline", settings.outline, "darkness of the outlines (0: none)")->group(pencil);
  render
      .add_option("--tone", settings.tone,
                  "0 keeps Sun & Huang's tone, 1 brings the hatching to the photo's (the preset's: pencil-drawn, the "
                  "default, 0.6)")
      ->group(pencil);
  render
      .add_option("--outline-source", settings.outline_source,
                  "lines (flow-based DoG along the contours), regions (segment boundaries) or both")
      ->group(pencil);

  render.add_option("--palette", settings.palette, "a built-in pencil set or a GIMP .gpl file")->group(colored);
  render.add_option("--hatch-angle", settings.hatch, "top strokes against bottom ones (0 parallel, 90 cross)")
      ->group(colored);
  render
      .add_option("--hue-prior", settings.hue_prior,
                  "preference for pencils near a region's hue over mixes that only average to it (0 none .. 4; "
                  "default 1)")
      ->group(colored);
  render.add_option("--boundaries", settings.boundaries, "soft or sharp (strokes never cross regions)")->group(colored);
  render.add_option("--km-mode", settings.km_mode, "stroke density as covered share (coverage) or KM thickness")
      ->group(colored);
  render.add_flag("--fit-gamut", settings.fit_gamut, "fit the whole sRGB range into each pencil pair's gamut")
      ->group(colored);
  render.add_option("--transparency", settings.transparencies, "transparencies the search tries")
      ->delimiter(',')
      ->group(colored);

  render.add_option("--seg-sigma", o.segment.sigma, "Gaussian sigma")->group(segmentation);
  render.add_option("--seg-k", o.segment.k, "scale k")->group(segmentation);
  render.add_option("--seg-min-size", o.segment.min_size, "minimum region size")->group(segmentation);
}

void record_given_settings(const CLI::App& render, RenderSettings& settings) {
  for (const auto* option : render.get_options())
    if (option->count() > 0) settings.given.insert(option->get_name());
}

Style checked_style(const RenderSettings& settings) {
  const Style style = parse_style(settings.style);
  using P = OptionPart;
  // Which part of the options each flag sets; the registry says which styles read that part.
  const std::vector<std::pair<std::vector<std::string>, OptionPart>> table{
      {{"--stroke-scale", "--detail", "--save-regions", "--length", "--width", "--along", "--across", "--tau",
        "--density", "--etf-radius", "--etf-iterations", "--coordination", "--jitter", "--intensity-sigma",
        "--angle-sigma", "--filter", "--filter-orientations", "--filter-bins", "--filter-band-mib"},
       P::Strokes},
      {{"--layers", "--composite", "--saturated-on", "--darker"}, P::Layering},
      {{"--grain"}, P::Grain},
      {{"--sharp-boundaries"}, P::SharpBoundaries},
      {{"--lines"}, P::Lines},
      {{"--regions", "--region-presets"}, P::RegionMaps},
      {{"--lambda1", "--lambda2", "--noise-max", "--noise-min"}, P::PencilNoise},
      {{"--variation-threshold", "--lic-step", "--outline", "--tone", "--outline-source"}, P::PencilShading},
      {{"--lic-length"}, P::LicLength},
      {{"--palette", "--hatch-angle", "--hue-prior", "--boundaries", "--km-mode", "--fit-gamut", "--transparency"},
       P::PencilSearch}};
  for (const auto& [names, part] : table) {
    if (style_def(style).reads_part(part)) continue;
    for (const auto& name : names) {
      if (!settings.given.count(name)) continue;
      std::string which;
      for (const auto& def : style_registry())
        if (def.reads_part(part)) which += (which.empty() ? "" : ", ") + std::string(def.name);
      throw Error(name + " applies to " + which + ", not " + settings.style);
    }
  }
  const bool sharp = settings.options.filter.sharp_boundaries;
  if (sharp && settings.given.count("--filter") && settings.filter == "fast") {
    throw Error("--sharp-boundaries draws with the exact thick filter; it cannot go with --filter fast");
  }
  // The exact filter (chosen, or for sharp boundaries) has no directions, levels or bands to set.
  if (settings.filter == "exact" || sharp) {
    for (const char* name : {"--filter-orientations", "--filter-bins", "--filter-band-mib"}) {
      if (settings.given.count(name)) {
        throw Error(
            std::string(name) + " applies to the fast thick filter, not " +
            (settings.filter == "exact" ? "--filter exact" : "--sharp-boundaries (its filter is the exact one)"));
      }
    }
  }
  return style;
}

ResolvedSettings resolve_settings(RenderSettings& settings, Style style, const Placement& placement) {
  ResolvedSettings resolved;
  resolved.style = style;
  if (settings.regions.empty() != settings.region_presets.empty()) {
    throw Error("--regions and --region-presets go together");
  }
  if (settings.composite != "media" && settings.composite != "alpha") {
    throw Error("--composite must be media or alpha, got '" + settings.composite + "'");
  }
  if (settings.saturated_on != "top" && settings.saturated_on != "bottom") {
    throw Error("--saturated-on must be top or bottom, got '" + settings.saturated_on + "'");
  }
  auto& options = settings.options;
  // Where --place names a layer's filter (thick-filter-1), each layer's is a stage of its own; otherwise the
  // layers stay one stage, which finds the directions' shares once for all of them.
  const auto& placed = placement.overrides();
  options.filter_layers_apart = std::any_of(placed.begin(), placed.end(), [](const auto& entry) {
    const std::string prefix = "thick-filter-";
    return entry.first.size() > prefix.size() && entry.first.compare(0, prefix.size(), prefix) == 0 &&
           std::isdigit(static_cast<unsigned char>(entry.first[prefix.size()]));
  });
  const bool pencil = style == Style::Pencil || style == Style::PencilClassic;
  if (pencil) apply_pencil_settings(settings, style, options);
  refuse_settings_that_draw_nothing(options, style);
  const bool strokes_style = style == Style::Pastel || style == Style::Charcoal;
  const std::string named_preset = style == Style::Charcoal ? "charcoal" : "building";
  const std::string stroke_preset = !pencil && !settings.preset.empty() ? settings.preset
                                    : strokes_style                     ? "auto"
                                                                        : named_preset;
  // With a user map, "auto" leaves the strokes to the map's JSON; colours it does not name get the named preset.
  resolved.automatic = stroke_preset == "auto" && strokes_style && settings.regions.empty();
  if (settings.given.count("--save-regions") && !resolved.automatic) {
    throw Error("--save-regions writes the automatic map: it needs --preset auto, without --regions");
  }
  // The detail pass belongs to the automatic choice; named presets render as the paper has them.
  options.detail.strength =
      settings.detail.value_or(stroke_preset == "auto" && strokes_style ? kAutoDetailStrength : 0.0f);
  options.lines.strength = settings.lines.value_or(style_def(style).line_strength);
  resolved.stroke =
      apply_stroke_settings(settings, find_preset(stroke_preset == "auto" ? named_preset : stroke_preset).stroke);
  options.region_strokes = {resolved.stroke};
  options.composite.mode = settings.composite == "alpha" ? Compositing::Alpha : Compositing::Media;
  if (settings.boundaries != "soft" && settings.boundaries != "sharp") {
    throw Error("--boundaries must be soft or sharp, got '" + settings.boundaries + "'");
  }
  if (style == Style::ColoredPencil) {
    options.colored.palette = load_palette(settings.palette);
    refuse_invisible_palette(options.colored.palette, options.composite.paper_color);
    options.colored.sharp_boundaries = settings.boundaries == "sharp";
    if (settings.hatch) options.colored.hatch_degrees = *settings.hatch;
    if (settings.hue_prior) options.colored.search.hue_prior = *settings.hue_prior;
    if (!settings.transparencies.empty()) options.colored.search.transparencies = settings.transparencies;
    if (settings.lic_length) options.colored.lic.steps = *settings.lic_length;
    options.colored.search.fit_gamut = settings.fit_gamut;
    // One pair of pencils per region wants colour-homogeneous regions, as the paper's colour segmentation.
    if (!settings.given.count("--seg-k")) options.segment.k = kColoredPencilSegmentK;
    if (settings.km_mode != "coverage" && settings.km_mode != "thickness") {
      throw Error("--km-mode must be coverage or thickness, got '" + settings.km_mode + "'");
    }
    options.colored.composite.density_is_thickness = settings.km_mode == "thickness";
  }
  options.coordination.darker = settings.darker;
  options.filter.method = parse_filter_method(settings.filter);
  if (!(settings.filter_band_mib >= 1.0 && settings.filter_band_mib <= 65536.0)) {
    throw Error("--filter-band-mib must be in [1, 65536] MiB");
  }
  options.filter.band_bytes = static_cast<std::size_t>(settings.filter_band_mib * 1048576.0);
  options.coordination.saturated_on_top = settings.saturated_on == "top";
  if (settings.stroke_scale &&
      !(*settings.stroke_scale >= kLeastStrokeScale && *settings.stroke_scale <= kMostStrokeScale)) {
    throw Error("--stroke-scale must be in [" + rounded(kLeastStrokeScale, 3) + ", " + rounded(kMostStrokeScale, 3) +
                "]");
  }
  with_flag_names([&] { validate(options, ImageSize{1, 1}); });
  check_placed_stages(placement, style, options, resolved.automatic);
  return resolved;
}

AutoRegions fit_settings_to_photo(RenderSettings& settings, const ResolvedSettings& resolved,
                                  const Placement& placement, const std::shared_ptr<const RawImage>& image) {
  auto& options = settings.options;
  const Style style = resolved.style;
  if (style == Style::Pastel || style == Style::Charcoal) {
    options.stroke_scale = settings.stroke_scale.value_or(automatic_stroke_scale(image->size));
  }
  AutoRegions analysis;
  if (resolved.automatic) {
    const float detail = options.detail.strength;
    analysis = use_automatic_strokes(placement, image, options);
    options.detail.strength = detail;
    for (auto& region_stroke : options.region_strokes) region_stroke = apply_stroke_settings(settings, region_stroke);
  }
  if (!settings.regions.empty()) {
    auto assignment = load_region_map(settings.regions, settings.region_presets, image->size, resolved.stroke,
                                      style == Style::ColoredPencil ? RegionEntries::Pencils : RegionEntries::Strokes);
    for (const auto& row : assignment.rows) validate(row);
    options.region_strokes = assignment.rows;
    options.region_map = assignment.map;
    if (style == Style::ColoredPencil) {
      options.colored.search.region_map = assignment.map;
      for (const auto& names : assignment.pencils) {
        std::vector<int> indices;
        for (const auto& name : names) indices.push_back(pencil_index(options.colored.palette, name));
        options.colored.search.allowed_by_row.push_back(indices);
      }
    }
  }
  return analysis;
}

std::vector<ProgramKey> programs_to_render(const RenderSettings& settings, const ResolvedSettings& resolved,
                                           const std::shared_ptr<const RawImage>& image) {
  std::vector<ProgramKey> programs;
  if (resolved.automatic) programs = analysis_programs();
  StyleOptions options = settings.options;
  // Strokes the analysis has not chosen yet: the preset's stand in (the kernels are the same).
  if (options.region_strokes.empty()) options.region_strokes = {resolved.stroke};
  add_programs(programs, render_programs(resolved.style, image, options));
  return programs;
}

}  // namespace pastel
