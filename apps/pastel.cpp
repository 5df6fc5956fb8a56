// The `pastel` command-line tool: parse, load, run a style, save. Everything else lives in the library.
#include "pastel/pastel.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <thread>

#include "api/profile.hpp"
#include "api/program_helper.hpp"
#include "api/render_settings.hpp"
#include "api/renderer_access.hpp"
#include "apps/image_header.hpp"
#include "apps/image_io.hpp"
#include "apps/output_files.hpp"
#include "apps/region_map.hpp"
#include "apps/stage_dump.hpp"
#include "host/binary_cache.hpp"
#include "host/device.hpp"
#include "host/error.hpp"
#include "host/pocl_cache.hpp"
#include "host/quiet_stderr.hpp"
#include "pipeline/palette.hpp"
#include "pipeline/presets.hpp"
#include "pipeline/stages/stage_util.hpp"
#include "pipeline/styles.hpp"

namespace {

using namespace pastel;

// A default render of a 3000x2000 photo takes about 17 s on the reference CPU.
constexpr double kAnnouncedRenderSeconds = 30.0;

// The command line's render: the settings every front end takes, and the files and devices of this run.
struct RenderArguments : RenderSettings {
  std::vector<std::string> inputs;  // photos, or folders of them (a batch with --output-dir)
  std::string input;                // the photo render_photo renders
  std::string output, output_dir;
  std::string device;
  std::vector<std::string> place;  // STAGE=DEVICE entries
  std::string profile, dump_stages, save_regions;
  double memory_limit_mib = 0.0;
};

int list_devices_command() {
  const auto found = available_devices();
  if (found.empty()) throw Error("no OpenCL device found; install a driver, e.g. `apt-get install pocl-opencl-icd`");
  for (const auto& device : found) std::cout << device.index << ": " << device.description << "\n";
  return 0;
}

// What `pastel --version` prints: the library's version, the devices OpenCL offers and where compiled
// kernels are kept.
std::string version_text() {
  std::string text = std::string("pastel ") + version() + "\n";
  const auto found = available_devices();
  text += found.empty() ? "OpenCL devices: none found (install a driver, e.g. pocl-opencl-icd)\n" : "OpenCL devices:\n";
  for (const auto& device : found) text += "  " + std::to_string(device.index) + ": " + device.description + "\n";
  return text + "kernel cache: " + BinaryCache().folder();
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

// The files this run reads; none of them may be written.
std::vector<std::string> input_files(const RenderArguments& args) {
  std::vector<std::string> inputs{args.input, args.regions, args.region_presets};
  // A palette that names a file is protected even where the style reads none.
  std::error_code error;
  if (std::filesystem::exists(args.palette, error)) inputs.push_back(args.palette);
  return inputs;
}

// MAP.png's presets: MAP.json beside it.
std::string region_presets_path(const std::string& map) {
  if (map.empty()) return {};
  return std::filesystem::path(map).replace_extension(".json").string();
}

// Settings in range can still multiply a render's time; whoever asked for them hears so before it starts.
void announce_long_render(const RenderEstimate& estimate, const RenderSettings& settings, const std::string& input) {
  if (estimate.seconds < kAnnouncedRenderSeconds) return;
  const bool exact = settings.filter == "exact" || settings.options.filter.sharp_boundaries;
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
  std::cerr << "pastel: note: " << one_line(input) << ": this render takes about " << rounded(estimate.seconds, 2)
            << " s on a 2-core CPU (less on a GPU), most of it in " << estimate.heaviest
            << (options != raised_by.end() ? " (" + options->second + ")" : std::string()) << "\n";
}

enum class RenderStep { CheckOptions, Render };

// Decodes a photo of at most so many pixels (load_image; a batch hands over the photo it decoded ahead).
using PhotoReader = std::function<RawImage(const std::string& path, std::size_t max_pixels)>;
// What is left once the picture is drawn: encoding it and writing every output (a batch does it while the
// next photo renders).
using WriteOutputs = std::function<void()>;

// One photo into args.output, through `renderer`; CheckOptions stops once every option is checked, before
// the photo or an output is looked at (a batch checks its options once, not once per photo).
WriteOutputs render_photo(RenderArguments args, Renderer& renderer, RenderStep stop_after = RenderStep::Render,
                          const PhotoReader& read_photo = load_image) {
  const Style style = checked_style(args);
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
  RenderSettings checked = args;
  RendererAccess::resolve(renderer, checked);
  if (stop_after == RenderStep::CheckOptions) return {};
  // An image too large for this run's memory is refused from its header, before anything is decoded.
  if (const auto declared = read_image_size(args.input)) {
    try {
      RendererAccess::check_size(renderer, style, declared->width, declared->height);
    } catch (const Error& error) {
      throw Error("input '" + args.input + "': " + error.what());
    }
  }
  auto image = std::make_shared<const RawImage>(read_photo(args.input, RendererAccess::pixel_limit(renderer, style)));
  RenderHooks hooks;
  hooks.before_building = [](Runtime& runtime, const std::vector<ProgramKey>& programs) {
    return std::make_shared<ProgramHelper>(runtime, programs,
                                           std::vector<std::string>{"/proc/self/exe", "build-programs"});
  };
  hooks.before_rendering = [&args](const RenderEstimate& estimate, const RenderSettings& settings) {
    announce_long_render(estimate, settings, args.input);
  };
  hooks.keep_stages = !args.dump_stages.empty();
  auto drawn = std::make_shared<ToolRendering>(RendererAccess::render(renderer, image, args, hooks));
  const std::string profile = args.profile.empty() ? std::string() : renderer.last_profile();
  return [args, outputs, drawn, image, profile, save_presets] {
    outputs->add(args.output, "output", encode_image(args.output, drawn->rendering.picture));
    if (!args.profile.empty()) outputs->add(args.profile, "--profile", {profile.begin(), profile.end()});
    if (drawn->executor) dump_stages(*drawn->executor, args.dump_stages, *outputs);
    if (!args.save_regions.empty()) {
      auto files = region_map_files(drawn->rendering.param_labels, image->size, drawn->region_strokes);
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

int render_batch(const RenderArguments& args, const RendererOptions& devices) {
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
  std::vector<Renderer> renderers = RendererAccess::one_per_device(devices);
  render_photo(args, renderers.front(), RenderStep::CheckOptions);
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
  const auto work = [&](Renderer& renderer) {
    const auto decode_ahead = [&](std::size_t i) {
      if (i >= photos.size()) return std::future<RawImage>();
      return std::async(std::launch::async, load_image, photos[i], RendererAccess::pixel_limit(renderer, style));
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
        auto write = render_photo(one, renderer, RenderStep::Render, read_ahead);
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
  std::vector<std::thread> workers;
  for (std::size_t d = 1; d < renderers.size(); ++d) workers.emplace_back(work, std::ref(renderers[d]));
  work(renderers.front());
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
  std::vector<Renderer> renderers = RendererAccess::one_per_device(RendererOptions{device_spec, {}, 0.0});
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
  for (auto& renderer : renderers) {
    for (const auto& def : style_registry()) {
      const auto start = std::chrono::steady_clock::now();
      for (const auto& photo : photos) {
        RenderArguments args;
        args.style = def.name;
        args.input = photo;
        args.output = (folder / "picture.png").string();
        render_photo(args, renderer);  // the picture is not written
      }
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::cerr << "pastel: warm-up: " << def.name << " on " << one_line(renderer.device_name()) << " in "
                << rounded(seconds, 3) << " s\n";
    }
  }
  return 0;
}

int render_command(RenderArguments& args) {
  if (args.inputs.size() > 1 && args.output_dir.empty()) {
    throw Error("several photos need --output-dir DIR (each becomes DIR/NAME.png); one photo takes -o");
  }
  const RendererOptions devices{args.device, args.place, args.memory_limit_mib};
  if (!args.output_dir.empty()) return render_batch(args, devices);
  Renderer renderer(devices);
  args.input = args.inputs.front();
  render_photo(args, renderer)();
  return 0;
}

}  // namespace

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
  app.set_version_flag("--version", version_text, "print the version, the OpenCL devices and the kernel cache folder");
  auto* devices = app.add_subcommand("devices", "list OpenCL platforms and devices");
  auto* preset_list = app.add_subcommand("presets", "list the stroke presets (the pastel paper's Table 1)");
  auto* palette_list = app.add_subcommand("palettes", "list the built-in pencil sets (colored-pencil)");
  auto* render = app.add_subcommand("render", "render an image");
  auto* warm_up = app.add_subcommand(
      "warm-up", "compile every style's kernels for a device now, so that the first render is as fast as the next");
  std::string warm_up_device;
  // Started by a render whose caches are empty (api/program_helper.hpp); not for users, so not in the help.
  auto* build_programs = app.add_subcommand("build-programs", "")->group("");
  std::string build_device, build_version;
  std::vector<std::string> build_list;
  build_programs->add_option("--device", build_device)->required();
  build_programs->add_option("--for-version", build_version)->required();
  build_programs->add_option("programs", build_list);
  warm_up->add_option("--device", warm_up_device,
                      "OpenCL device(s) to compile for: an index, cpu, gpu or a name substring; several separated "
                      "by commas (default: the one render would take)");

  RenderArguments args;
  add_render_settings(*render, args);
  const std::string device_group = "Devices", output_group = "Input and output";
  render->add_option("input", args.inputs, "input photograph; with --output-dir, photos and folders of them")->required();
  render->add_option("-o,--output", args.output, "output image (.png, .jpg, .tif)")->group(output_group);
  render
      ->add_option("--output-dir", args.output_dir,
                   "render every input (photos, folders of them) into this folder as NAME.png, with progress")
      ->group(output_group);
  render
      ->add_option("--device", args.device,
                   "OpenCL device(s): an index, cpu, gpu or a name substring; several separated by commas")
      ->group(device_group);
  render
      ->add_option("--place", args.place,
                   "STAGE=DEVICE,...: run these stages there (default: per-pixel stages on the fastest device, "
                   "host-heavy ones on another CPU device)")
      ->delimiter(',')
      ->group(device_group);
  render->add_option("--device-memory-limit", args.memory_limit_mib, "pretend the device has only this many MiB")
      ->group(device_group);
  render->footer(
      "Examples:\n"
      "  pastel render photo.jpg -o drawing.png\n"
      "      color pastel, strokes chosen per region of the photo\n"
      "  pastel render photo.jpg -o sketch.png --style pencil --preset pencil-long --outline 0.8\n"
      "      graphite with long strokes and firm outlines\n"
      "  pastel render holiday/ --output-dir drawings --style colored-pencil --palette artist-24\n"
      "      every photo of a folder in colored pencil, with progress");
  render
      ->add_option("--save-regions", args.save_regions,
                   "write the automatic region map (MAP.png) and its presets (MAP.json) for --regions")
      ->group(output_group);
  render->add_option("--profile", args.profile, "write per-stage times as JSON")->group(output_group);
  render->add_option("--dump-stages", args.dump_stages, "write every stage's output into this folder")
      ->group(output_group);
  // CLI11 takes an empty string for a number as no value at all and as a value for a name: neither is meant.
  const CLI::Validator not_empty([](std::string& value) { return value.empty() ? std::string("empty value") : std::string(); }, "");
  for (auto* option : render->get_options())
    if (option->get_type_size() != 0) option->check(not_empty);

  try {
    app.parse(argc, argv);
    record_given_settings(*render, args);
  } catch (const CLI::CallForHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForAllHelp& help) {
    return app.exit(help);
  } catch (const CLI::CallForVersion& version) {
    return app.exit(version);
  } catch (const CLI::ParseError& error) {
    std::cerr << "pastel: error: " << pastel::one_line(parse_error_line(error, *render, {argv + 1, argv + argc}))
              << "\n";
    return 2;
  }
  try {
    if (*preset_list) return list_presets_command();
    if (*palette_list) return list_palettes_command();
    const PoclCacheGuard pocl_cache(BinaryCache().folder());
    const int status = *devices          ? list_devices_command()
                       : *warm_up        ? warm_up_command(warm_up_device)
                       : *build_programs ? build_programs_command(build_version, build_device, build_list)
                                         : render_command(args);
    if (status == 0) pocl_cache.record();
    return status;
  } catch (const std::exception& error) {
    std::cerr << "pastel: error: " << pastel::one_line(error.what()) << "\n";
    return 1;
  }
  return 0;
}
