// The `pastel` command-line tool: parse, load, run a style, save. Everything else lives in the library.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <thread>

#include "apps/image_header.hpp"
#include "apps/image_io.hpp"
#include "apps/output_files.hpp"
#include "apps/region_map.hpp"
#include "apps/stage_dump.hpp"
#include "host/binary_cache.hpp"
#include "host/device.hpp"
#include "host/error.hpp"
#include "host/memory_budget.hpp"
#include "host/pocl_cache.hpp"
#include "host/quiet_stderr.hpp"
#include "pipeline/auto_regions.hpp"
#include "pipeline/palette.hpp"
#include "pipeline/presets.hpp"
#include "pipeline/stages/stage_util.hpp"
#include "pipeline/styles.hpp"

std::string one_line(const std::string& message);

namespace {

using namespace pastel;

constexpr float kColoredPencilSegmentK = 100.0f;
// Below a twentieth every stroke is at its least (1 pixel wide, 1 long): smaller scales change nothing.
constexpr double kLeastStrokeScale = 0.05, kMostStrokeScale = 20.0;
// A default render of a 3000x2000 photo takes about 17 s on the reference CPU.
constexpr double kAnnouncedRenderSeconds = 30.0;

struct RenderArguments {
  std::vector<std::string> inputs;  // photos, or folders of them (a batch with --output-dir)
  std::string input;                // the photo render_photo renders
  std::string output, output_dir;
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
  bool seg_k_given = false;
  std::set<std::string> given;  // the options the command line names
  std::string km_mode = "coverage";
  std::string saturated_on = "top";
  std::string filter = "fast";
  double filter_band_mib = 512.0;
  std::string device;
  std::vector<std::string> place;  // STAGE=DEVICE entries
  std::string regions, region_presets;
  std::string profile, dump_stages, save_regions;
  std::optional<double> stroke_scale;
  std::optional<float> detail, lines;
  double memory_limit_mib = 0.0;
  bool darker = false;
  StyleOptions options;
};

int list_devices_command() {
  const auto entries = list_devices();
  if (entries.empty()) throw Error("no OpenCL device found; install a driver, e.g. `apt-get install pocl-opencl-icd`");
  for (const auto& entry : entries) {
    std::cout << entry.index << ": " << describe_device(entry.device) << "\n";
  }
  return 0;
}

int list_presets_command() {
  std::cout << "stroke presets (--style pastel, charcoal; the default, auto, chooses one per region: README)\n"
               "name           l    w    S    T    tau  density  from\n";
  for (const auto& preset : presets()) {
    const auto& s = preset.stroke;
    std::printf("%-13s %4g %4g %4d %4d %5g %6g    %s\n", preset.name.c_str(), s.length, s.width, s.along, s.across,
                s.spread_degrees, s.density, preset.origin.c_str());
  }
  std::cout << "\npencil presets (--style pencil, pencil-classic; min -1 is the region's mean)\n"
               "name            lambda1 lambda2  min    T   lic  step  outline  tone  from\n";
  for (const auto& preset : pencil_presets()) {
    std::printf("%-15s %6g %7g %5g %4g %4d %5g %7g %5g  %s\n", preset.name.c_str(), preset.lambda1, preset.lambda2,
                preset.noise_min, preset.variation_threshold, preset.lic_steps, preset.lic_step, preset.outline,
                preset.tone, preset.origin.c_str());
  }
  return 0;
}

int pencil_index(const Palette& palette, const std::string& name) {
  for (std::size_t i = 0; i < palette.pencils.size(); ++i) {
    if (palette.pencils[i].name == name) return static_cast<int>(i);
  }
  throw Error("palette '" + palette.name + "' has no pencil named '" + name + "' (see `pastel palettes`)");
}

int list_palettes_command() {
  for (const auto& palette : builtin_palettes()) {
    std::cout << palette.name << " (" << palette.pencils.size() << " pencils)\n";
    for (const auto& pencil : palette.pencils) {
      std::printf("  #%02x%02x%02x  %s\n", static_cast<int>(pencil.srgb[0] * 255 + 0.5f),
                  static_cast<int>(pencil.srgb[1] * 255 + 0.5f), static_cast<int>(pencil.srgb[2] * 255 + 0.5f),
                  pencil.name.c_str());
    }
  }
  return 0;
}

std::string style_help() {
  std::string help = "the drawing to make:";
  for (const auto& def : style_registry()) help += std::string("\n  ") + def.name + ": " + def.summary;
  return help;
}

// The devices of --device, each with its context, queue and programs, and where each stage runs on them.
struct Devices {
  std::vector<std::unique_ptr<Runtime>> runtimes;
  std::unique_ptr<Placement> placement;
  // Where the per-pixel stages, and most of the memory, are.
  Runtime& main() const { return *placement->devices()[placement->fastest()]; }
};

// "--place STAGE=DEVICE,...": DEVICE as --device takes it, one of --device's.
void apply_placement(const std::vector<std::string>& entries, Placement& placement) {
  for (const auto& entry : entries) {
    const std::size_t equals = entry.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == entry.size()) {
      throw Error("--place takes STAGE=DEVICE entries separated by commas, not '" + entry + "'");
    }
    const std::string stage = entry.substr(0, equals);
    compute::device device;
    try {
      device = choose_device(entry.substr(equals + 1));
    } catch (const Error& error) {
      throw Error("--place '" + entry + "': " + error.what());
    }
    const auto& devices = placement.devices();
    std::size_t index = devices.size();
    for (std::size_t i = 0; i < devices.size(); ++i)
      if (devices[i]->device().id() == device.id()) index = i;
    if (index == devices.size()) {
      throw Error("--place '" + entry + "': device '" + device.name() + "' is not one of --device's");
    }
    if (placement.overrides().count(stage)) throw Error("--place names stage '" + stage + "' twice");
    placement.place(stage, index);
  }
}

// The library's own ranges (none depends on the photo's size), its messages naming the flags that set the
// fields.
// Runs `check` (a validation), rewriting the field its message names to the flag that sets it.
template <class Check>
void with_flag_names(Check check) {
  static const std::pair<const char*, const char*> kFlags[] = {
      {"composite.grain", "--grain"}, {"lines.strength", "--lines"}, {"detail.strength", "--detail"},
      {"stroke_scale", "--stroke-scale"}, {"etf.radius", "--etf-radius"}, {"etf.iterations", "--etf-iterations"},
      {"segment.sigma", "--seg-sigma"}, {"segment.k", "--seg-k"}, {"segment.min_size", "--seg-min-size"},
      {"segment.reduction", "the segmentation's reduction"}, {"layers", "--layers"},
      {"coordination.strength", "--coordination"}, {"jitter_degrees", "--jitter"},
      {"filter.intensity_sigma", "--intensity-sigma"}, {"filter.angle_sigma_ratio", "--angle-sigma"},
      {"filter.orientations", "--filter-orientations"}, {"filter.intensity_bins", "--filter-bins"},
      {"pencil.noise.lambda1", "--lambda1"}, {"pencil.noise.lambda2", "--lambda2"}, {"pencil.noise.max", "--noise-max"},
      {"pencil.noise.min", "--noise-min"}, {"pencil.lic.steps", "--lic-length"}, {"pencil.lic.step", "--lic-step"},
      {"pencil.outline", "--outline"}, {"pencil.tone.strength", "--tone"},
      {"colored.search.transparencies", "--transparency"}, {"colored.search.hue_prior", "--hue-prior"},
      {"colored.hatch_degrees", "--hatch-angle"}, {"colored.lic.steps", "--lic-length"},
      {"segment.variation_threshold", "--variation-threshold"}, {stroke_ranges::kLength.field, "stroke length -l"},
      {stroke_ranges::kWidth.field, "stroke width -w"}, {stroke_ranges::kAlong.field, "filter length -S"},
      {stroke_ranges::kAcross.field, "filter width -T"}, {stroke_ranges::kSpread.field, "angular spread --tau"},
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

// The stage times, and the run's timeline as Chrome trace events ("traceEvents": chrome://tracing and
// Perfetto open the file as it is), one lane for the host and one per device.
std::vector<unsigned char> profile_json(const Devices& devices, const RunReport& report) {
  const auto& placed = devices.placement->devices();
  const auto timings = [&](const std::vector<StageTiming>& list) {
    nlohmann::json entries = nlohmann::json::array();
    for (const auto& stage : list) {
      entries.push_back({{"name", stage.name},
                         {"device", placed[stage.device]->device().name()},
                         {"device_index", stage.device},
                         {"ms", stage.ms()},
                         {"device_ms", stage.device_ms},
                         {"host_ms", stage.host_ms},
                         {"commands", stage.command_ms},
                         {"command_counts", stage.command_count}});
    }
    return entries;
  };
  nlohmann::json device_names = nlohmann::json::array();
  nlohmann::json trace = nlohmann::json::array();
  const auto lane_name = [&](int lane, const std::string& name) {
    trace.push_back({{"name", "thread_name"}, {"ph", "M"}, {"pid", 1}, {"tid", lane + 1}, {"args", {{"name", name}}}});
  };
  lane_name(TimelineSpan::kHost, "host");
  for (std::size_t d = 0; d < placed.size(); ++d) {
    device_names.push_back(placed[d]->device().name());
    lane_name(static_cast<int>(d), "device " + std::to_string(d) + ": " + placed[d]->device().name());
  }
  for (const auto& span : report.timeline) {
    trace.push_back({{"name", span.stage + ": " + span.command},
                     {"cat", span.stage},
                     {"ph", "X"},
                     {"pid", 1},
                     {"tid", span.lane + 1},
                     {"ts", span.start_us},
                     {"dur", std::max(0.0, span.end_us - span.start_us)}});
  }
  const nlohmann::json document = {{"device", devices.main().device().name()},
                                   {"devices", device_names},
                                   {"stages", timings(report.stages)},
                                   {"transfers", timings(report.transfers)},
                                   {"total_ms", report.wall_ms},
                                   {"peak_device_bytes", report.peak_device_bytes},
                                   {"displayTimeUnit", "ms"},
                                   {"traceEvents", trace}};
  const std::string text = document.dump(2) + "\n";
  return {text.begin(), text.end()};
}

// The files this run reads; none of them may be written.
std::vector<std::string> input_files(const RenderArguments& args) {
  std::vector<std::string> inputs{args.input, args.regions, args.region_presets};
  // A palette that names a file is protected even where the style reads none.
  std::error_code error;
  if (std::filesystem::exists(args.palette, error)) inputs.push_back(args.palette);
  return inputs;
}

// The stroke options given on the command line, over `stroke`.
StrokeParams apply_stroke_arguments(const RenderArguments& args, StrokeParams stroke) {
  if (args.length) stroke.length = *args.length;
  if (args.width) stroke.width = *args.width;
  if (args.along) stroke.along = *args.along;
  if (args.across) stroke.across = *args.across;
  if (args.spread) stroke.spread_degrees = *args.spread;
  if (args.density) stroke.density = *args.density;
  with_flag_names([&] { validate(stroke); });
  return stroke;
}

// MAP.png's presets: MAP.json beside it.
std::string region_presets_path(const std::string& map) {
  if (map.empty()) return {};
  return std::filesystem::path(map).replace_extension(".json").string();
}

// The pencil styles' parameters: the preset, then any option given on the command line.
void apply_pencil_arguments(const RenderArguments& args, Style style, StyleOptions& options) {
  apply_pencil_preset(args.preset.empty() ? default_pencil_preset(style) : find_pencil_preset(args.preset), options);
  if (args.lambda1) options.pencil.noise.lambda1 = *args.lambda1;
  if (args.lambda2) options.pencil.noise.lambda2 = *args.lambda2;
  if (args.variation_threshold) options.segment.variation_threshold = *args.variation_threshold;
  if (args.noise_min) options.pencil.noise.min1 = options.pencil.noise.min2 = *args.noise_min;
  if (args.lic_length) options.pencil.lic.steps = *args.lic_length;
  if (args.lic_step) options.pencil.lic.step = *args.lic_step;
  if (args.outline) options.pencil.outline = *args.outline;
  if (args.tone) options.pencil.tone.strength = *args.tone;
  options.pencil.outline_source = parse_outline_source(args.outline_source);
  options.pencil.lic.sharp_boundaries = options.filter.sharp_boundaries;
}

// The options only some styles read: naming one for another style would be silently ignored.
void refuse_options_the_style_ignores(const RenderArguments& args, Style style) {
  using P = OptionPart;
  // Which part of the options each flag sets; the registry says which styles read that part.
  const std::vector<std::pair<std::vector<std::string>, OptionPart>> table{
      {{"--stroke-scale", "--detail", "--save-regions", "--length", "--width", "--along", "--across", "--tau", "--density",
        "--etf-radius", "--etf-iterations", "--coordination", "--jitter", "--intensity-sigma", "--angle-sigma", "--filter", "--filter-orientations", "--filter-bins",
        "--filter-band-mib"},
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
      if (!args.given.count(name)) continue;
      std::string which;
      for (const auto& def : style_registry())
        if (def.reads_part(part)) which += (which.empty() ? "" : ", ") + std::string(def.name);
      throw Error(name + " applies to " + which + ", not " + args.style);
    }
  }
  if (args.options.filter.sharp_boundaries && args.given.count("--filter") && args.filter == "fast") {
    throw Error("--sharp-boundaries draws with the exact thick filter; it cannot go with --filter fast");
  }
  // The exact filter (chosen, or for sharp boundaries) has no directions, levels or bands to set.
  if (args.filter == "exact" || args.options.filter.sharp_boundaries) {
    for (const char* name : {"--filter-orientations", "--filter-bins", "--filter-band-mib"}) {
      if (args.given.count(name)) {
        throw Error(std::string(name) + " applies to the fast thick filter, not " +
                    (args.filter == "exact" ? "--filter exact" : "--sharp-boundaries (its filter is the exact one)"));
      }
    }
  }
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
    throw Error("these pencil settings draw nothing but paper: noise of one level (--lambda1 and --lambda2 0, or "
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

// Settings in range can still multiply a render's time; whoever asked for them hears so before it starts.
void announce_long_render(const RenderEstimate& estimate, const RenderArguments& args) {
  if (estimate.seconds < kAnnouncedRenderSeconds) return;
  const bool exact = args.filter == "exact" || args.options.filter.sharp_boundaries;
  const std::map<std::string, std::string> raised_by{
      {"thick-filter", exact ? "-S, -T, --tau" : "--filter-orientations, --filter-bins, --layers"},
      {"etf", "--etf-radius, --etf-iterations"},
      {"darts", "--density"},
      {"bold-noise", "--density, --layers"},
      {"lic", "--lic-length"}};
  // A stage per layer ("thick-filter-1") is raised by what raises the filter of all of them.
  auto options = raised_by.find(estimate.heaviest);
  if (options == raised_by.end()) options = raised_by.find(estimate.heaviest.substr(0, estimate.heaviest.rfind('-')));
  const std::lock_guard<std::recursive_mutex> lock(stderr_mutex());
  std::cerr << "pastel: note: " << one_line(args.input) << ": this render takes about " << rounded(estimate.seconds, 2)
            << " s on a 2-core CPU (less on a GPU), most of it in " << estimate.heaviest
            << (options != raised_by.end() ? " (" + options->second + ")" : std::string()) << "\n";
}

enum class RenderStep { CheckOptions, Render };

// One photo into args.output, on `runtime`; CheckOptions stops once every option is checked, before the
// photo or an output is looked at (a batch checks its options once, not once per photo).
// The most pixels a photo may have for `style` on `runtime` and in the host memory available now.
std::size_t photo_pixel_limit(Style style, const Runtime& runtime) {
  const auto per_pixel = style_def(style).memory;
  const std::size_t host_memory = available_memory();
  return static_cast<std::size_t>(
      std::min(static_cast<double>(runtime.memory_limit()) / static_cast<double>(per_pixel.device),
               host_memory > 0 ? static_cast<double>(host_memory) / static_cast<double>(per_pixel.host) : 1e18));
}

// Decodes a photo of at most so many pixels (load_image; a batch hands over the photo it decoded ahead).
using PhotoReader = std::function<RawImage(const std::string& path, std::size_t max_pixels)>;
// What is left once the picture is drawn: encoding it and writing every output (a batch does it while the
// next photo renders).
using WriteOutputs = std::function<void()>;

WriteOutputs render_photo(RenderArguments args, const Devices& devices, RenderStep stop_after = RenderStep::Render,
                          const PhotoReader& read_photo = load_image) {
  Runtime& runtime = devices.main();
  const Style style = parse_style(args.style);
  refuse_options_the_style_ignores(args, style);
  auto outputs = std::make_shared<OutputFiles>(input_files(args));
  const std::string save_presets = region_presets_path(args.save_regions);
  if (stop_after == RenderStep::Render) {
    if (args.output.empty()) throw Error("no output path given (-o)");
    outputs->plan(args.output, "output");
    check_image_type(args.output);
    if (!args.profile.empty()) outputs->plan(args.profile, "--profile");
    if (!args.save_regions.empty()) {
      if (lowercase_extension(args.save_regions) != ".png") {
        throw Error("--save-regions '" + args.save_regions + "' must be a .png (a lossless map reads back exactly)");
      }
      outputs->plan(args.save_regions, "--save-regions");
      outputs->plan(save_presets, "--save-regions JSON");
    }
    if (!args.dump_stages.empty()) outputs->plan_folder(args.dump_stages, "--dump-stages folder");
  }
  if (args.regions.empty() != args.region_presets.empty()) {
    throw Error("--regions and --region-presets go together");
  }
  if (args.composite != "media" && args.composite != "alpha") {
    throw Error("--composite must be media or alpha, got '" + args.composite + "'");
  }
  if (args.saturated_on != "top" && args.saturated_on != "bottom") {
    throw Error("--saturated-on must be top or bottom, got '" + args.saturated_on + "'");
  }
  auto& options = args.options;
  // Where --place names a layer's filter (thick-filter-1), each layer's is a stage of its own; otherwise the
  // layers stay one stage, which finds the directions' shares once for all of them.
  const auto& placed = devices.placement->overrides();
  options.filter_layers_apart = std::any_of(placed.begin(), placed.end(), [](const auto& entry) {
    const std::string prefix = "thick-filter-";
    return entry.first.size() > prefix.size() && entry.first.compare(0, prefix.size(), prefix) == 0 &&
           std::isdigit(static_cast<unsigned char>(entry.first[prefix.size()]));
  });
  const bool pencil = style == Style::Pencil || style == Style::PencilClassic;
  if (pencil) apply_pencil_arguments(args, style, options);
  refuse_settings_that_draw_nothing(options, style);
  const bool strokes_style = style == Style::Pastel || style == Style::Charcoal;
  const std::string named_preset = style == Style::Charcoal ? "charcoal" : "building";
  const std::string stroke_preset = !pencil && !args.preset.empty() ? args.preset : strokes_style ? "auto" : named_preset;
  // With a user map, "auto" leaves the strokes to the map's JSON; colours it does not name get the named preset.
  const bool automatic = stroke_preset == "auto" && strokes_style && args.regions.empty();
  if (!args.save_regions.empty() && !automatic) {
    throw Error("--save-regions writes the automatic map: it needs --preset auto, without --regions");
  }
  // The detail pass belongs to the automatic choice; named presets render as the paper has them.
  options.detail.strength = args.detail.value_or(stroke_preset == "auto" && strokes_style ? kAutoDetailStrength : 0.0f);
  options.lines.strength = args.lines.value_or(style_def(style).line_strength);
  StrokeParams stroke = apply_stroke_arguments(args, find_preset(stroke_preset == "auto" ? named_preset : stroke_preset).stroke);
  options.region_strokes = {stroke};
  options.composite.mode = args.composite == "alpha" ? Compositing::Alpha : Compositing::Media;
  if (args.boundaries != "soft" && args.boundaries != "sharp") {
    throw Error("--boundaries must be soft or sharp, got '" + args.boundaries + "'");
  }
  if (style == Style::ColoredPencil) {
    options.colored.palette = load_palette(args.palette);
    refuse_invisible_palette(options.colored.palette, options.composite.paper_color);
    options.colored.sharp_boundaries = args.boundaries == "sharp";
    if (args.hatch) options.colored.hatch_degrees = *args.hatch;
    if (args.hue_prior) options.colored.search.hue_prior = *args.hue_prior;
    if (!args.transparencies.empty()) options.colored.search.transparencies = args.transparencies;
    if (args.lic_length) options.colored.lic.steps = *args.lic_length;
    options.colored.search.fit_gamut = args.fit_gamut;
    // One pair of pencils per region wants colour-homogeneous regions, as the paper's colour segmentation.
    if (!args.seg_k_given) options.segment.k = kColoredPencilSegmentK;
    if (args.km_mode != "coverage" && args.km_mode != "thickness") {
      throw Error("--km-mode must be coverage or thickness, got '" + args.km_mode + "'");
    }
    options.colored.composite.density_is_thickness = args.km_mode == "thickness";
  }
  options.coordination.darker = args.darker;
  options.filter.method = parse_filter_method(args.filter);
  if (!(args.filter_band_mib >= 1.0 && args.filter_band_mib <= 65536.0)) {
    throw Error("--filter-band-mib must be in [1, 65536] MiB");
  }
  options.filter.band_bytes = static_cast<std::size_t>(args.filter_band_mib * 1048576.0);
  options.coordination.saturated_on_top = args.saturated_on == "top";

  with_flag_names([&] { validate(options, ImageSize{1, 1}); });
  check_placed_stages(*devices.placement, style, options, automatic);
  if (stop_after == RenderStep::CheckOptions) return {};
  // An image too large for this run's memory is refused from its header, before anything is decoded.
  const auto per_pixel = style_def(style).memory;
  const std::size_t host_memory = available_memory();
  const auto check_size = [&](ImageSize size) {
    const auto pixels = static_cast<double>(size.width) * static_cast<double>(size.height);
    const double device = pixels * static_cast<double>(per_pixel.device), host = pixels * static_cast<double>(per_pixel.host);
    const auto mib = [](double bytes) { return std::to_string(static_cast<long long>(bytes / 1048576.0)) + " MiB"; };
    if (device > static_cast<double>(runtime.memory_limit()) || (host_memory > 0 && host > static_cast<double>(host_memory))) {
      throw Error("input '" + args.input + "': " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                  " pixels would need about " + mib(device) + " of device and " + mib(host) + " of host memory for " +
                  args.style + ", more than this run may use (" + mib(static_cast<double>(runtime.memory_limit())) +
                  " and " + mib(static_cast<double>(host_memory)) + "); use a smaller image");
    }
  };
  if (const auto declared = read_image_size(args.input)) check_size(*declared);
  auto image = std::make_shared<RawImage>(read_photo(args.input, photo_pixel_limit(style, runtime)));
  if (args.stroke_scale && !(*args.stroke_scale >= kLeastStrokeScale && *args.stroke_scale <= kMostStrokeScale)) {
    throw Error("--stroke-scale must be in [" + rounded(kLeastStrokeScale, 3) + ", " + rounded(kMostStrokeScale, 3) + "]");
  }
  if (strokes_style) options.stroke_scale = args.stroke_scale.value_or(automatic_stroke_scale(image->size));
  AutoRegions analysis;
  if (automatic) {
    const float detail = options.detail.strength;
    analysis = use_automatic_strokes(*devices.placement, image, options);
    options.detail.strength = detail;
    for (auto& region_stroke : options.region_strokes) region_stroke = apply_stroke_arguments(args, region_stroke);
  }
  if (!args.regions.empty()) {
    auto assignment = load_region_map(args.regions, args.region_presets, image->size, stroke,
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
  announce_long_render(estimate_render(style, image, options), args);
  auto executor = std::make_shared<Executor>(*devices.placement);
  executor->keep_everything(!args.dump_stages.empty());
  auto rendering = std::make_shared<Rendering>(render(*devices.placement, style, image, options, executor.get()));
  auto& stages = rendering->report.stages;
  stages.insert(stages.begin(), analysis.stages.begin(), analysis.stages.end());
  rendering->report.wall_ms += analysis.wall_ms;
  // Only the stage dumps read the executor's buffers after the render: otherwise its device memory goes now.
  if (args.dump_stages.empty()) executor.reset();
  return [args, outputs, rendering, executor, image, strokes = options.region_strokes, save_presets, &devices] {
    outputs->add(args.output, "output", encode_image(args.output, rendering->picture));
    if (!args.profile.empty()) outputs->add(args.profile, "--profile", profile_json(devices, rendering->report));
    if (executor) dump_stages(*executor, args.dump_stages, *outputs);
    if (!args.save_regions.empty()) {
      auto files = region_map_files(rendering->param_labels, image->size, strokes);
      outputs->add(args.save_regions, "--save-regions", std::move(files.map));
      outputs->add(save_presets, "--save-regions JSON", std::move(files.presets));
    }
    outputs->commit();
  };
}

// A batch's photos: files as given, folders as the files in them whose extension names an image type the
// tool reads, in name order.
std::vector<std::string> batch_photos(const std::vector<std::string>& given) {
  static const std::set<std::string> image_extensions{".png", ".jpg", ".jpeg", ".tif", ".tiff", ".webp", ".bmp",
                                                      ".ppm", ".pgm", ".pnm", ".pfm", ".jp2", ".hdr"};
  std::vector<std::string> photos;
  for (const auto& name : given) {
    std::error_code error;
    if (!std::filesystem::is_directory(name, error)) {
      photos.push_back(name);
      continue;
    }
    std::vector<std::string> found;
    for (const auto& entry : std::filesystem::directory_iterator(name, error)) {
      std::error_code entry_error;  // an entry that cannot be followed (a link loop) is skipped, as a FIFO is
      if (entry.is_regular_file(entry_error) && image_extensions.count(lowercase_extension(entry.path().string())))
        found.push_back(entry.path().string());
    }
    if (error) throw Error("cannot list the folder '" + name + "': " + error.message());
    std::sort(found.begin(), found.end());
    photos.insert(photos.end(), found.begin(), found.end());
  }
  return photos;
}

// Where a batch's photo goes: DIR/NAME.png for each input NAME.EXT; two inputs of one name are refused.
std::vector<std::string> batch_outputs(const std::vector<std::string>& photos, const std::string& folder) {
  std::map<std::string, std::string> named;
  std::vector<std::string> outputs;
  for (const auto& photo : photos) {
    const auto output = (std::filesystem::path(folder) / std::filesystem::path(photo).stem()).string() + ".png";
    if (!named.emplace(output, photo).second) {
      throw Error("'" + named[output] + "' and '" + photo + "' would both be written to '" + output + "'");
    }
    outputs.push_back(output);
  }
  return outputs;
}

// Progress on standard error: one line rewritten in place on a terminal, a line per photo otherwise.
class BatchProgress {
 public:
  explicit BatchProgress(std::size_t total) : total_(total), terminal_(::isatty(2) == 1) {}
  void done(std::size_t finished, const std::string& photo, double photo_seconds) {
    const double elapsed = seconds_since(start_), rate = static_cast<double>(finished) / std::max(elapsed, 1e-9);
    const double left = static_cast<double>(total_ - finished) / std::max(rate, 1e-9);
    if (terminal_) {
      std::cerr << "\r\033[K[" << finished << "/" << total_ << "] " << rounded(rate, 3) << " images/s, about "
                << rounded(left, 2) << " s left" << std::flush;
    } else {
      std::cerr << "pastel: [" << finished << "/" << total_ << "] " << one_line(photo) << " in "
                << rounded(photo_seconds, 3) << " s\n";
    }
  }
  void failed(std::size_t finished, const std::string& photo, const std::string& reason) {
    std::cerr << (terminal_ ? "\r\033[K" : "") << "pastel: [" << finished << "/" << total_ << "] failed: "
              << one_line(photo) << ": " << one_line(reason) << "\n";
  }
  double elapsed() const { return seconds_since(start_); }
  void finish() const {
    if (terminal_) std::cerr << "\n";
  }

 private:
  using Clock = std::chrono::steady_clock;
  static double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
  }
  std::size_t total_;
  bool terminal_;
  Clock::time_point start_ = Clock::now();
};

int render_batch(const RenderArguments& args, const Devices& devices) {
  for (const char* option : {"--profile", "--dump-stages", "--save-regions", "--regions", "--region-presets", "--place"}) {
    if (args.given.count(option)) {
      throw Error(std::string(option) + " is for one photo, not a batch (--output-dir" +
                  (std::string(option) == "--place" ? ": each photo renders whole on one of the devices)" : ")"));
    }
  }
  if (!args.output.empty()) throw Error("-o names one picture; with --output-dir each photo becomes DIR/NAME.png");
  std::error_code error;
  if (!std::filesystem::is_directory(args.output_dir, error)) {
    throw Error("--output-dir '" + args.output_dir + "' " +
                (std::filesystem::exists(args.output_dir, error) ? "is not a folder" : "does not exist"));
  }
  render_photo(args, devices, RenderStep::CheckOptions);
  OutputFiles({}).plan_folder(args.output_dir, "--output-dir");  // one line if it takes no file, not one per photo
  const auto photos = batch_photos(args.inputs);
  if (photos.empty()) throw Error("no photos to render: the folders given hold no image files");
  const auto outputs = batch_outputs(photos, args.output_dir);
  BatchProgress progress(photos.size());
  // One worker per device, each rendering whole photos on its device and taking the next photo when done:
  // host work and kernels of different photos overlap across the devices. Each worker also decodes its next
  // photo, and encodes and writes its last picture, on threads of their own while it renders.
  const Style style = parse_style(args.style);
  std::atomic<std::size_t> next{0};
  std::size_t finished = 0;
  std::vector<std::optional<std::string>> failures(photos.size());
  const auto report = [&](std::size_t i, std::optional<std::string> failure, std::chrono::steady_clock::time_point start) {
    const std::lock_guard<std::recursive_mutex> lock(stderr_mutex());
    ++finished;
    if (failure) {
      progress.failed(finished, photos[i], *failure);
    } else {
      progress.done(finished, photos[i], std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    failures[i] = std::move(failure);
  };
  const auto work = [&](Runtime& runtime) {
    Devices one_device;
    one_device.placement = std::make_unique<Placement>(runtime);
    const auto decode_ahead = [&](std::size_t i) {
      if (i >= photos.size()) return std::future<RawImage>();
      return std::async(std::launch::async, load_image, photos[i], photo_pixel_limit(style, runtime));
    };
    struct Writing {
      std::size_t photo;
      std::chrono::steady_clock::time_point start;
      std::future<void> done;
    };
    std::optional<Writing> writing;
    const auto finish_writing = [&] {
      if (!writing) return;
      std::optional<std::string> failure;
      try {
        writing->done.get();
      } catch (const std::exception& reason) {
        failure = reason.what();
      }
      report(writing->photo, std::move(failure), writing->start);
      writing.reset();
    };
    std::size_t current = next++;
    auto decoded = decode_ahead(current);
    while (current < photos.size()) {
      const std::size_t upcoming = next++;
      auto upcoming_decoded = decode_ahead(upcoming);
      RenderArguments one = args;
      one.input = photos[current];
      one.output = outputs[current];
      const auto start = std::chrono::steady_clock::now();
      // The photo decoded ahead, unless the memory now available allows fewer pixels than it has.
      const PhotoReader read_ahead = [&](const std::string& path, std::size_t max_pixels) {
        RawImage image = decoded.get();
        return image.size.pixels() <= max_pixels ? image : load_image(path, max_pixels);
      };
      try {
        auto write = render_photo(one, one_device, RenderStep::Render, read_ahead);
        finish_writing();  // one write at a time: a picture waits in memory for at most one other
        writing = Writing{current, start, std::async(std::launch::async, std::move(write))};
      } catch (const std::exception& reason) {
        finish_writing();
        report(current, std::string(reason.what()), start);
      }
      current = upcoming;
      decoded = std::move(upcoming_decoded);
    }
    finish_writing();
  };
  const auto& placed = devices.placement->devices();
  std::vector<std::thread> workers;
  for (std::size_t d = 1; d < placed.size(); ++d) workers.emplace_back(work, std::ref(*placed[d]));
  work(*placed[0]);
  for (auto& worker : workers) worker.join();
  progress.finish();
  std::vector<std::string> failed;
  for (std::size_t i = 0; i < photos.size(); ++i)
    if (failures[i]) failed.push_back(photos[i]);
  const std::size_t written = photos.size() - failed.size();
  std::string summary = "pastel: " + std::to_string(written) + " of " + std::to_string(photos.size()) +
                        " photos written to '" + args.output_dir + "' in " + rounded(progress.elapsed(), 3) + " s (" +
                        rounded(static_cast<double>(written) / std::max(progress.elapsed(), 1e-9), 3) + " images/s)";
  if (!failed.empty()) {
    summary += "; failed:";
    for (const auto& photo : failed) summary += " '" + photo + "'";
  }
  std::cerr << one_line(summary) << "\n";
  return failed.empty() ? 0 : 1;
}

// A photo with something to draw (a gradient, a disc, stripes), written where the warm-up renders it from.
void write_stand_in_photo(const std::string& path, ImageSize size) {
  FloatImage photo(size, 3);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const double u = static_cast<double>(x) / size.width, v = static_cast<double>(y) / size.height;
      const bool disc = std::hypot(u - 0.35, v - 0.5) < 0.22;
      const bool stripe = u > 0.6 && static_cast<int>(v * 12) % 2 == 0;
      const double rgb[3] = {disc ? 0.8 : 0.3 + 0.5 * u, stripe ? 0.2 : 0.4 + 0.4 * v, disc ? 0.2 : 0.6};
      for (int c = 0; c < 3; ++c) photo.at(x, y, c) = static_cast<float>(rgb[c]);
    }
  }
  const auto bytes = encode_image(path, photo);
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

// Compiles what every style's default render runs, on each device given, so that a first render costs no
// more than the next: a small and a large stand-in photo (any size runs the same kernels; the two take the
// small and the large strokes). The programs, PoCL's kernels and the dart sequence land in the caches later
// runs load them from.
int warm_up_command(const std::string& device_spec) {
  std::vector<compute::device> chosen;
  try {
    chosen = choose_devices(device_spec);
  } catch (const Error& error) {
    throw Error("--device '" + device_spec + "': " + error.what());
  }
  std::error_code error;
  const auto folder = std::filesystem::temp_directory_path(error) / ("pastel-warm-up-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder, error);
  struct RemoveFolder {
    std::filesystem::path path;
    ~RemoveFolder() {
      std::error_code ignored;
      std::filesystem::remove_all(path, ignored);
    }
  } remove_folder{folder};
  const ImageSize sizes[2] = {{96, 72}, {1024, 768}};
  std::vector<std::string> photos;
  for (const auto& size : sizes) {
    photos.push_back((folder / ("stand-in-" + std::to_string(size.width) + ".png")).string());
    write_stand_in_photo(photos.back(), size);
  }
  for (const auto& device : chosen) {
    Devices one;
    one.runtimes.push_back(std::make_unique<Runtime>(device));
    one.placement = std::make_unique<Placement>(*one.runtimes.back());
    for (const auto& def : style_registry()) {
      const auto start = std::chrono::steady_clock::now();
      for (const auto& photo : photos) {
        RenderArguments args;
        args.style = def.name;
        args.input = photo;
        args.output = (folder / "picture.png").string();
        render_photo(args, one);  // the picture is not written
      }
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::cerr << "pastel: warm-up: " << def.name << " on " << one_line(device.name()) << " in " << rounded(seconds, 3)
                << " s\n";
    }
  }
  return 0;
}

int render_command(RenderArguments& args) {
  if (args.inputs.size() > 1 && args.output_dir.empty()) {
    throw Error("several photos need --output-dir DIR (each becomes DIR/NAME.png); one photo takes -o");
  }
  if (!(args.memory_limit_mib >= 0.0 && args.memory_limit_mib <= 1e9)) {
    throw Error("--device-memory-limit must be in [0, 1e9] MiB (0: the device's own)");
  }
  Devices devices;
  std::vector<Runtime*> placed;
  try {
    for (const auto& device : choose_devices(args.device)) {
      devices.runtimes.push_back(std::make_unique<Runtime>(device));
      placed.push_back(devices.runtimes.back().get());
    }
  } catch (const Error& error) {
    throw Error("--device '" + args.device + "': " + error.what());
  }
  share_host_memory(placed);
  for (auto& runtime : devices.runtimes) {
    if (args.memory_limit_mib > 0.0) runtime->set_memory_limit(static_cast<std::size_t>(args.memory_limit_mib * 1048576.0));
  }
  devices.placement = std::make_unique<Placement>(placed);
  apply_placement(args.place, *devices.placement);
  if (!args.output_dir.empty()) return render_batch(args, devices);
  args.input = args.inputs.front();
  render_photo(args, devices)();
  return 0;
}

}  // namespace

// An error is one line whatever names it quotes: control characters (a newline in a file name) are shown
// as escapes.
// Bytes that are not UTF-8 (a file name in another encoding) are escaped as well, so a terminal shows the line
// as it is.
std::string one_line(const std::string& message) {
  std::string out;
  for (std::size_t i = 0; i < message.size();) {
    const auto c = static_cast<unsigned char>(message[i]);
    // The length of a well-formed UTF-8 sequence starting here, 0 if there is none.
    std::size_t length = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    for (std::size_t k = 1; k < length; ++k)
      if (i + k >= message.size() || (static_cast<unsigned char>(message[i + k]) >> 6) != 0x2) length = 0;
    if (length > 1 || (length == 1 && c >= 0x20 && c != 0x7f)) {
      out.append(message, i, length);
      i += length;
      continue;
    }
    char escape[8];
    std::snprintf(escape, sizeof(escape), c == '\n' ? "\\n" : c == '\t' ? "\\t" : "\\x%02x", c);
    out += escape;
    ++i;
  }
  return out;
}

// CLI11's messages in the tool's own words: the flag, what it takes, what it got.
std::string parse_error_line(const CLI::ParseError& error, const CLI::App& render,
                             const std::vector<std::string>& arguments) {
  const std::string message = error.what();
  const auto after = [&](const std::string& prefix) { return message.substr(prefix.size()); };
  if (dynamic_cast<const CLI::ConversionError*>(&error) && message.rfind("Could not convert: ", 0) == 0) {
    const std::string rest = after("Could not convert: ");
    const auto equals = rest.find(" = ");
    const std::string name = rest.substr(0, equals), value = equals == std::string::npos ? "" : rest.substr(equals + 3);
    std::string kind = "a number";
    try {
      const auto* option = render.get_option(name);
      const std::string type = option->get_type_name();
      if (type.find("UINT") != std::string::npos) {
        kind = "a whole number from 0 to 4294967295";
      } else if (type.find("INT") != std::string::npos) {
        kind = "a whole number";
      }
      if (option->get_expected_max() > 1) kind += " or a comma-separated list of them";
    } catch (const CLI::Error&) {
    }
    return name + " takes " + kind + ", not '" + value + "'";
  }
  if (dynamic_cast<const CLI::RequiredError*>(&error)) {
    if (message == "A subcommand is required" || message.find("subcommand") != std::string::npos)
      return "say what to do: pastel render PHOTO -o OUT, or pastel devices, presets or palettes (pastel --help)";
    if (message == "input is required") {
      // CLI11 names the missing photo before an unknown option ("render --bogus"): the option is the mistake.
      for (const auto& argument : arguments) {
        const auto name = argument.substr(0, argument.find('='));
        if (argument.size() > 1 && argument[0] == '-' && !render.get_option_no_throw(name))
          return "unexpected argument '" + argument + "' (pastel --help, pastel render --help)";
      }
      return "no input photo given: pastel render PHOTO -o OUT";
    }
    if (message == "--output is required") return "no output path given: pastel render PHOTO -o OUT";
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&error) && message.find("At Most 1 required") != std::string::npos) {
    return message.substr(0, message.find(':')) + " is given more than once; give it once";
  }
  if (dynamic_cast<const CLI::ArgumentMismatch*>(&error) && message.find(" required ") != std::string::npos &&
      message.find("missing") != std::string::npos) {
    return message.substr(0, message.find(':')) + " needs a value";
  }
  if (dynamic_cast<const CLI::ExtrasError*>(&error)) {
    const auto colon = message.find(": ");
    return "unexpected argument" + (colon == std::string::npos ? std::string() : " '" + message.substr(colon + 2) + "'") +
           " (pastel --help, pastel render --help)";
  }
  return message;
}

int main(int argc, char** argv) {
  CLI::App app{"pastel: photographs into color-pastel drawings, on OpenCL"};
  app.require_subcommand(1);
  auto* devices = app.add_subcommand("devices", "list OpenCL platforms and devices");
  auto* preset_list = app.add_subcommand("presets", "list the stroke presets (the pastel paper's Table 1)");
  auto* palette_list = app.add_subcommand("palettes", "list the built-in pencil sets (colored-pencil)");
  auto* render = app.add_subcommand("render", "render an image");
  auto* warm_up = app.add_subcommand(
      "warm-up", "compile every style's kernels for a device now, so that the first render is as fast as the next");
  std::string warm_up_device;
  warm_up->add_option("--device", warm_up_device,
                      "OpenCL device(s) to compile for: an index, cpu, gpu or a name substring; several separated "
                      "by commas (default: the one render would take)");

  RenderArguments args;
  auto& o = args.options;
  render->add_option("input", args.inputs, "input photograph; with --output-dir, photos and folders of them")->required();
  render->add_option("-o,--output", args.output, "output image (.png, .jpg, .tif)");
  render->add_option("--output-dir", args.output_dir,
                     "render every input (photos, folders of them) into this folder as NAME.png, with progress");
  render->add_option("--style", args.style, style_help());
  render->add_option("--preset", args.preset,
                     "the style's preset, see `pastel presets`; auto (pastel, charcoal): chosen per region");
  render->add_option("--stroke-scale", args.stroke_scale,
                     "multiply stroke sizes (given at the reference size) by this; default: from the image diagonal");
  render->add_option("--detail", args.detail,
                     "pastel, charcoal: strength of the detail pass, thin strokes where the picture misses the photo "
                     "(0 off .. 1; default 0.5 with --preset auto, else 0)");
  render->add_option("--lines", args.lines,
                     "pastel, charcoal, colored-pencil: darkness of contours along flow-based DoG lines (0 none .. 1; "
                     "default 0.5 for charcoal and colored-pencil, else 0)");
  render->add_option("--save-regions", args.save_regions,
                     "write the automatic region map (MAP.png) and its presets (MAP.json) for --regions");
  render->add_option("-l,--length", args.length, "bold noise length l (pixels)");
  render->add_option("-w,--width", args.width, "bold noise width w (pixels)");
  render->add_option("-S,--along", args.along, "thick filter half length S (pixels)");
  render->add_option("-T,--across", args.across, "thick filter half width T (pixels)");
  render->add_option("--tau", args.spread, "thick filter angular spread (degrees)");
  render->add_option("--density", args.density, "pigment coverage (1: the area once)");
  render->add_option("--layers", o.layers, "number of pigment layers");
  render->add_option("--composite", args.composite, "layer rendering: media (participating media) or alpha");
  render->add_option("--seed", o.seed, "seed of every random choice");
  render->add_option("--device", args.device,
                     "OpenCL device(s): an index, cpu, gpu or a name substring; several separated by commas");
  render->add_option("--place", args.place,
                     "STAGE=DEVICE,...: run these stages there (default: per-pixel stages on the fastest device, "
                     "host-heavy ones on another CPU device)")
      ->delimiter(',');
  render->add_option("--seg-sigma", o.segment.sigma, "segmentation Gaussian sigma");
  render->add_option("--seg-k", o.segment.k, "segmentation scale k");
  render->add_option("--seg-min-size", o.segment.min_size, "segmentation minimum region size");
  render->add_option("--etf-radius", o.etf.radius, "edge tangent flow radius");
  render->add_option("--etf-iterations", o.etf.iterations, "edge tangent flow iterations");
  render->add_option("--coordination", o.coordination.strength, "probability a stroke's colour is coordinated");
  render->add_flag("--darker", args.darker, "coordinate towards darker colours (E = c^2)");
  render->add_option("--saturated-on", args.saturated_on, "layer of the most saturated strokes: top or bottom");
  render->add_option("--jitter", o.jitter_degrees, "random perturbation of stroke angles (degrees)");
  render->add_option("--intensity-sigma", o.filter.intensity_sigma, "thick filter sigma2 on luminance");
  render->add_option("--angle-sigma", o.filter.angle_sigma_ratio, "thick filter sigma1 as a fraction of tau");
  render->add_flag("--sharp-boundaries", o.filter.sharp_boundaries,
                   "never smear across segmentation boundaries (uses the exact thick filter)");
  render->add_option("--filter", args.filter, "thick filter: fast (running sums) or exact (eq. 4 sample by sample)");
  render->add_option("--filter-orientations", o.filter.orientations, "fast thick filter: directions over 180 degrees");
  render->add_option("--filter-bins", o.filter.intensity_bins, "fast thick filter: intensity levels of the bilateral weight");
  render->add_option("--filter-band-mib", args.filter_band_mib, "fast thick filter: working memory per band of rows (MiB)");
  render->add_option("--grain", o.composite.grain, "how much more pigment the paper's peaks catch");
  render->add_option("--lambda1", args.lambda1, "pencil: Sun & Huang's λ1 (pixels at or below their region's mean)");
  render->add_option("--lambda2", args.lambda2, "pencil: Sun & Huang's λ2 (pixels above their region's mean)");
  render->add_option("--noise-max", o.pencil.noise.max1, "pencil: the light noise level max1 = max2 (0..255)")
      ->each([&o](const std::string&) { o.pencil.noise.max2 = o.pencil.noise.max1; });
  render->add_option("--noise-min", args.noise_min, "pencil: the dark noise level min1 = min2 (0..255; -1: the region's mean)");
  render->add_option("--variation-threshold", args.variation_threshold, "pencil: Sun & Huang's T for uniform region directions");
  render->add_option("--lic-length", args.lic_length, "pencil: LIC steps on each side of a pixel");
  render->add_option("--lic-step", args.lic_step, "pencil: LIC step in pixels");
  render->add_option("--outline", args.outline, "pencil: darkness of the outlines (0: none)");
  render->add_option("--tone", args.tone,
                     "pencil: 0 keeps Sun & Huang's tone, 1 brings the hatching to the photo's (the preset's: "
                     "pencil-drawn, the default, 0.6)");
  render->add_option("--outline-source", args.outline_source,
                     "pencil: lines (flow-based DoG along the contours), regions (segment boundaries) or both");
  render->add_option("--palette", args.palette, "colored-pencil: a built-in pencil set or a GIMP .gpl file");
  render->add_option("--hatch-angle", args.hatch, "colored-pencil: top strokes against bottom ones (0 parallel, 90 cross)");
  render->add_option("--hue-prior", args.hue_prior,
                     "colored-pencil: preference for pencils near a region's hue over mixes that only average to "
                     "it (0 none .. 4; default 1)");
  render->add_option("--boundaries", args.boundaries, "colored-pencil: soft or sharp (strokes never cross regions)");
  render->add_option("--km-mode", args.km_mode, "colored-pencil: stroke density as covered share (coverage) or KM thickness");
  render->add_flag("--fit-gamut", args.fit_gamut, "colored-pencil: fit the whole sRGB range into each pencil pair's gamut");
  render->add_option("--transparency", args.transparencies, "colored-pencil: transparencies the search tries")->delimiter(',');
  render->add_option("--regions", args.regions, "label map: an image whose colours name regions");
  render->add_option("--region-presets", args.region_presets, "JSON from #rrggbb to preset (or preset + overrides)");
  render->add_option("--profile", args.profile, "write per-stage times as JSON");
  render->add_option("--dump-stages", args.dump_stages, "write every stage's output into this folder");
  render->add_option("--device-memory-limit", args.memory_limit_mib, "pretend the device has only this many MiB");
  // CLI11 takes an empty string for a number as no value at all and as a value for a name: neither is meant.
  const CLI::Validator not_empty([](std::string& value) { return value.empty() ? std::string("empty value") : std::string(); }, "");
  for (auto* option : render->get_options())
    if (option->get_type_size() != 0) option->check(not_empty);

  try {
    app.parse(argc, argv);
    args.seg_k_given = render->count("--seg-k") > 0;
    for (const auto* option : render->get_options())
      if (option->count() > 0) args.given.insert(option->get_name());
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForAllHelp& help) {
    return app.exit(help);
  } catch (const CLI::ParseError& error) {
    std::cerr << "pastel: error: " << one_line(parse_error_line(error, *render, {argv + 1, argv + argc})) << "\n";
    return 2;
  }
  try {
    if (*preset_list) return list_presets_command();
    if (*palette_list) return list_palettes_command();
    const PoclCacheGuard pocl_cache(BinaryCache().folder());
    const int status = *devices   ? list_devices_command()
                       : *warm_up ? warm_up_command(warm_up_device)
                                  : render_command(args);
    if (status == 0) pocl_cache.record();
    return status;
  } catch (const std::exception& error) {
    std::cerr << "pastel: error: " << one_line(error.what()) << "\n";
    return 1;
  }
  return 0;
}
