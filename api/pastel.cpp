// The public interface (include/pastel/pastel.hpp) over the pipeline: settings parsed by the command line's
// own description, the photo handed to the load stage as it is, the picture converted back as the
// command line encodes it.
#include "pastel/pastel.hpp"

#include <pthread.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstring>
#include <mutex>
#include <new>
#include <opencv2/core.hpp>

#include "api/profile.hpp"
#include "api/program_helper.hpp"
#include "api/render_settings.hpp"
#include "api/renderer_access.hpp"
#include "host/device.hpp"
#include "host/error.hpp"
#include "host/memory_budget.hpp"
#include "pipeline/palette.hpp"
#include "pipeline/presets.hpp"
#include "pipeline/styles.hpp"

namespace pastel {
namespace {

// A message a user is shown: one line, and not pages of it where a caller quoted a long text back.
std::string shown(const std::string& message) {
  constexpr std::size_t kLongest = 2000;
  const std::string line = one_line(message);
  return line.size() <= kLongest ? line : line.substr(0, kLongest) + "...";
}

// Runs `work`, every failure leaving as pastel::Error or InvalidArgument with a message shown() makes.
template <class Work>
auto one_line_errors(Work work) -> decltype(work()) {
  try {
    return work();
  } catch (const InvalidArgument& refused) {
    throw InvalidArgument(shown(refused.what()));
  } catch (const Error& failed) {
    throw Error(shown(failed.what()));
  } catch (const std::bad_alloc&) {
    throw Error("out of host memory");
  }
}

// PoCL's worker threads do not survive fork(): a child forked after OpenCL was used in this process would
// wait for them forever, so it is told instead.
std::atomic<bool> opencl_used{false}, forked_after_opencl{false};

void use_opencl() {
  static const bool registered = [] {
    pthread_atfork(nullptr, nullptr, [] { forked_after_opencl = opencl_used.load(); });
    return true;
  }();
  (void)registered;
  if (forked_after_opencl) {
    throw Error(
        "this process was forked after it used OpenCL, and OpenCL's threads do not carry over into a "
        "forked child: start workers with spawn (multiprocessing.set_start_method(\"spawn\")), or use pastel "
        "in the children only");
  }
  opencl_used = true;
}

int opencv_depth(SampleType type) {
  return type == SampleType::UInt8 ? CV_8U : type == SampleType::UInt16 ? CV_16U : CV_32F;
}

int bytes_per_sample(SampleType type) {
  switch (type) {
    case SampleType::UInt8:
      return 1;
    case SampleType::UInt16:
      return 2;
    case SampleType::Float32:
      return 4;
  }
  throw InvalidArgument("unknown sample type");
}

// `settings` as the flags they stand for, parsed by the command line's description.
RenderSettings parse_settings(const Options& options) {
  // A message cannot quote a NUL (what() ends at it), and no name or value holds one.
  const auto refuse_nul = [](const std::string& text, const std::string& what) {
    if (text.find('\0') != std::string::npos) throw InvalidArgument(what + " holds a NUL character");
  };
  refuse_nul(options.style, "the style");
  refuse_nul(options.preset, "the preset");
  for (const auto& [name, value] : options.settings) {
    refuse_nul(name, "a setting's name");
    refuse_nul(value, "setting '" + name + "'");
  }
  RenderSettings settings;
  CLI::App parser{"pastel settings"};
  parser.set_help_flag();  // "help" is no setting
  add_render_settings(parser, settings);
  std::vector<std::string> arguments{"--style", options.style, "--seed", std::to_string(options.seed)};
  if (!options.preset.empty()) arguments.insert(arguments.end(), {"--preset", options.preset});
  for (const auto& [name, value] : options.settings) {
    const std::string flag = "--" + name;
    const CLI::Option* option = nullptr;
    try {
      option = parser.get_option(flag);
    } catch (const CLI::OptionNotFound&) {
    }
    if (option == nullptr || name.size() < 2 || name == "style" || name == "preset" || name == "seed") {
      throw InvalidArgument(
          "unknown setting '" + name + "'" +
          (name == "style" || name == "preset" || name == "seed" ? " (it is a field of Options)" : ""));
    }
    if (option->get_expected_max() == 0) {  // a switch
      if (value != "true" && value != "false") {
        throw InvalidArgument("setting '" + name + "' is a switch: \"true\" or \"false\", not '" + value + "'");
      }
      if (value == "true") arguments.push_back(flag);
    } else {
      if (value.empty()) throw InvalidArgument("setting '" + name + "' has an empty value");
      arguments.push_back(flag);
      arguments.push_back(value);
    }
  }
  std::reverse(arguments.begin(), arguments.end());  // CLI11 takes a vector last argument first
  try {
    parser.parse(arguments);
  } catch (const CLI::ParseError& error) {
    throw InvalidArgument(std::string("settings: ") + error.what());
  }
  record_given_settings(parser, settings);
  return settings;
}

// The photo as the load stage takes it: packed rows, BGR(A) order as OpenCV decodes files.
std::shared_ptr<RawImage> raw_photo(const ImageView& photo) {
  if (photo.width <= 0 || photo.height <= 0) {
    throw InvalidArgument("the photo is empty (" + std::to_string(photo.width) + "x" + std::to_string(photo.height) +
                          ")");
  }
  if (photo.channels != 1 && photo.channels != 3 && photo.channels != 4) {
    throw InvalidArgument("the photo has " + std::to_string(photo.channels) +
                          " channels; grey (1), RGB (3) or RGBA (4) expected");
  }
  if (photo.data == nullptr) throw InvalidArgument("the photo has no pixels (null data)");
  const int sample = bytes_per_sample(photo.type);
  const std::size_t row_bytes = static_cast<std::size_t>(photo.width) * photo.channels * sample;
  const std::size_t stride = photo.row_stride == 0 ? row_bytes : photo.row_stride;
  if (stride < row_bytes) {
    throw InvalidArgument("the photo's row stride " + std::to_string(stride) + " is below its row of " +
                          std::to_string(row_bytes) + " bytes");
  }
  auto raw = std::make_shared<RawImage>();
  raw->size = {photo.width, photo.height};
  raw->channels = photo.channels;
  raw->bytes_per_sample = sample;
  const int depth = opencv_depth(photo.type);
  const cv::Mat given(photo.height, photo.width, CV_MAKETYPE(depth, photo.channels), const_cast<void*>(photo.data),
                      stride);
  if (depth == CV_32F && !cv::checkRange(given)) throw InvalidArgument("the photo has NaN or infinite samples");
  raw->samples.resize(row_bytes * static_cast<std::size_t>(photo.height));
  cv::Mat packed(photo.height, photo.width, given.type(), raw->samples.data());
  if (photo.channels == 1) {
    given.copyTo(packed);
  } else {
    const int swap[] = {0, 2, 1, 1, 2, 0, 3, 3};  // R and B trade places; alpha stays
    cv::mixChannels(&given, 1, &packed, 1, swap, static_cast<std::size_t>(photo.channels));
  }
  return raw;
}

// The picture in the photo's sample type, rounded and saturated as the command line encodes it.
Image picture_of(const FloatImage& picture, SampleType type) {
  Image image;
  image.width = picture.size.width;
  image.height = picture.size.height;
  image.channels = picture.channels;
  image.type = type;
  const int sample = bytes_per_sample(type);
  image.bytes.resize(picture.data.size() * static_cast<std::size_t>(sample));
  const cv::Mat from(image.height, image.width, CV_32FC(image.channels), const_cast<float*>(picture.data.data()));
  const int depth = opencv_depth(type);
  cv::Mat to(image.height, image.width, CV_MAKETYPE(depth, image.channels), image.bytes.data());
  from.convertTo(to, to.type(), sample == 1 ? 255.0 : sample == 2 ? 65535.0 : 1.0);
  return image;
}

}  // namespace

const char* version() { return PASTEL_VERSION_STRING; }

std::vector<DeviceInfo> available_devices() {
  std::vector<DeviceInfo> found;
  for (const auto& entry : list_devices())
    found.push_back({entry.index, entry.device.name(), describe_device(entry.device)});
  return found;
}

std::vector<PresetInfo> available_presets() {
  std::vector<PresetInfo> found;
  for (const auto& preset : presets()) found.push_back({preset.name, "pastel, charcoal", preset.origin});
  for (const auto& preset : pencil_presets()) found.push_back({preset.name, "pencil, pencil-classic", preset.origin});
  return found;
}

std::vector<PaletteInfo> available_palettes() {
  std::vector<PaletteInfo> found;
  for (const auto& palette : builtin_palettes())
    found.push_back({palette.name, static_cast<int>(palette.pencils.size())});
  return found;
}

std::vector<std::string> available_styles() {
  std::vector<std::string> names;
  for (const auto& def : style_registry()) names.emplace_back(def.name);
  return names;
}

struct Renderer::State {
  std::vector<std::unique_ptr<Runtime>> runtimes;
  std::unique_ptr<Placement> placement;
  std::mutex rendering;
  std::string profile;
  std::vector<std::string> helper = library_helper_command();  // compiles beside a cold render (api/program_helper.hpp)
  // Where the per-pixel stages, and most of the memory, are.
  const Runtime& main() const { return *placement->devices()[placement->fastest()]; }
};

namespace {

constexpr const char* kMovedFrom =
    "this pastel::Renderer was moved from; only assigning to it or destroying it is left";

// "STAGE=DEVICE": DEVICE as --device takes it, one of the renderer's.
void place_stage(const std::string& entry, Placement& placement) {
  const std::size_t equals = entry.find('=');
  if (equals == std::string::npos || equals == 0 || equals + 1 == entry.size()) {
    throw InvalidArgument("--place takes STAGE=DEVICE entries separated by commas, not '" + entry + "'");
  }
  const std::string stage = entry.substr(0, equals);
  boost::compute::device device;
  try {
    device = choose_device(entry.substr(equals + 1));
  } catch (const Error& error) {
    throw InvalidArgument("--place '" + entry + "': " + error.what());
  }
  const auto& devices = placement.devices();
  std::size_t index = devices.size();
  for (std::size_t i = 0; i < devices.size(); ++i)
    if (devices[i]->device().id() == device.id()) index = i;
  if (index == devices.size()) {
    throw InvalidArgument("--place '" + entry + "': device '" + device.name() + "' is not one of --device's");
  }
  if (placement.overrides().count(stage)) throw InvalidArgument("--place names stage '" + stage + "' twice");
  placement.place(stage, index);
}

std::vector<boost::compute::device> chosen_devices(const std::string& spec) {
  if (spec.find('\0') != std::string::npos) throw InvalidArgument("the device name holds a NUL character");
  try {
    return choose_devices(spec);
  } catch (const Error& error) {
    throw InvalidArgument("--device '" + spec + "': " + error.what());
  }
}

}  // namespace

Renderer::Renderer(const std::string& device) : Renderer(RendererOptions{device, {}, 0.0}) {}

Renderer::Renderer(const RendererOptions& options) : state_(std::make_unique<State>()) {
  one_line_errors([&] {
    use_opencl();
    const double limit = options.device_memory_limit_mib;
    if (!(limit >= 0.0 && limit <= 1e9)) {
      throw InvalidArgument("--device-memory-limit must be in [0, 1e9] MiB (0: the device's own)");
    }
    std::vector<Runtime*> placed;
    for (const auto& one : chosen_devices(options.device)) {
      state_->runtimes.push_back(std::make_unique<Runtime>(one));
      placed.push_back(state_->runtimes.back().get());
    }
    share_host_memory(placed);
    if (limit > 0.0) {
      for (Runtime* runtime : placed) runtime->set_memory_limit(static_cast<std::size_t>(limit * 1048576.0));
    }
    state_->placement = std::make_unique<Placement>(placed);
    for (const auto& entry : options.place) {
      if (entry.find('\0') != std::string::npos) throw InvalidArgument("a --place entry holds a NUL character");
      place_stage(entry, *state_->placement);
    }
  });
}

Renderer::State& RendererAccess::state(const Renderer& renderer) {
  if (!renderer.state_) throw Error(kMovedFrom);
  return *renderer.state_;
}

Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

std::vector<Renderer> RendererAccess::one_per_device(const RendererOptions& options) {
  std::vector<Renderer> renderers;
  std::vector<Runtime*> runtimes;
  const auto listed = list_devices();
  for (const auto& device : chosen_devices(options.device)) {
    for (const auto& entry : listed) {
      if (entry.device.id() != device.id()) continue;
      renderers.emplace_back(RendererOptions{std::to_string(entry.index), {}, options.device_memory_limit_mib});
      runtimes.push_back(renderers.back().state_->runtimes.front().get());
    }
  }
  share_host_memory(runtimes);
  return renderers;
}

ResolvedSettings RendererAccess::resolve(const Renderer& renderer, RenderSettings& settings) {
  return resolve_settings(settings, checked_style(settings), *state(renderer).placement);
}

std::size_t RendererAccess::pixel_limit(const Renderer& renderer, Style style) {
  const auto per_pixel = style_def(style).memory;
  const std::size_t host_memory = available_memory();
  const double device = static_cast<double>(state(renderer).main().memory_limit());
  return static_cast<std::size_t>(
      std::min(device / static_cast<double>(per_pixel.device),
               host_memory > 0 ? static_cast<double>(host_memory) / static_cast<double>(per_pixel.host) : 1e18));
}

void RendererAccess::check_size(const Renderer& renderer, Style style, int width, int height) {
  const auto per_pixel = style_def(style).memory;
  const Runtime& main = state(renderer).main();
  const double device_limit = static_cast<double>(main.memory_limit());
  const double host_limit = static_cast<double>(available_memory());
  const double pixels = static_cast<double>(std::max(width, 0)) * static_cast<double>(std::max(height, 0));
  const double device = pixels * static_cast<double>(per_pixel.device),
               host = pixels * static_cast<double>(per_pixel.host);
  if (device > device_limit || (host_limit > 0 && host > host_limit)) {
    const auto mib = [](double bytes) { return std::to_string(static_cast<long long>(bytes / 1048576.0)) + " MiB"; };
    throw InvalidArgument(std::to_string(width) + "x" + std::to_string(height) + " pixels would need about " +
                          mib(device) + " of device memory and " + mib(host) + " of host memory for " +
                          style_def(style).name + ", more than this run may use (" + mib(device_limit) + " on " +
                          main.device().name() + " and " + mib(host_limit) + "); use a smaller image");
  }
}

ToolRendering RendererAccess::render(Renderer& renderer, std::shared_ptr<const RawImage> photo, RenderSettings settings,
                                     const RenderHooks& hooks) {
  Renderer::State& held = state(renderer);
  const std::lock_guard<std::mutex> lock(held.rendering);
  const Placement& placement = *held.placement;
  const ResolvedSettings resolved = resolve(renderer, settings);
  check_size(renderer, resolved.style, photo->size.width, photo->size.height);
  std::shared_ptr<void> building;
  Runtime& main = *placement.devices()[placement.fastest()];
  const auto programs = programs_to_render(settings, resolved, photo);
  if (hooks.before_building) building = hooks.before_building(main, programs);
  main.programs().preload(programs);
  AutoRegions analysis;
  try {
    analysis = fit_settings_to_photo(settings, resolved, placement, photo);
  } catch (const Error& error) {
    // A user's region map or its presets that cannot be read or do not fit the photo.
    if (!settings.regions.empty()) throw InvalidArgument(error.what());
    throw;
  }
  const StyleOptions& options = settings.options;
  if (hooks.before_rendering) hooks.before_rendering(estimate_render(resolved.style, photo, options), settings);
  ToolRendering drawn;
  if (hooks.keep_stages) {
    drawn.executor = std::make_shared<Executor>(placement);
    drawn.executor->keep_everything(true);
  }
  drawn.rendering = pastel::render(placement, resolved.style, photo, options, drawn.executor.get());
  auto& stages = drawn.rendering.report.stages;
  stages.insert(stages.begin(), analysis.stages.begin(), analysis.stages.end());
  drawn.rendering.report.wall_ms += analysis.wall_ms;
  drawn.region_strokes = options.region_strokes;
  held.profile = profile_json(placement, drawn.rendering.report);
  return drawn;
}

namespace {

// The settings' refusals, and a photo of a size beyond the renderer's memory, as InvalidArgument.
void check_settings(const Renderer& renderer, RenderSettings settings, int width, int height) {
  try {
    const ResolvedSettings resolved = RendererAccess::resolve(renderer, settings);
    RendererAccess::check_size(renderer, resolved.style, width, height);
  } catch (const InvalidArgument&) {
    throw;
  } catch (const Error& error) {
    throw InvalidArgument(error.what());
  }
}

}  // namespace

void Renderer::check(int width, int height, const Options& options) const {
  one_line_errors([&] {
    RendererAccess::state(*this);  // pastel::Error for a Renderer moved from
    use_opencl();
    check_settings(*this, parse_settings(options), width, height);
  });
}

Image Renderer::render(const ImageView& photo, const Options& options) {
  return one_line_errors([&] {
    RendererAccess::state(*this);  // pastel::Error for a Renderer moved from
    use_opencl();
    RenderSettings settings = parse_settings(options);
    check_settings(*this, settings, photo.width, photo.height);  // before the photo is copied
    RenderHooks hooks;
    hooks.before_building = [&helper = RendererAccess::state(*this).helper](Runtime& runtime,
                                                                            const std::vector<ProgramKey>& programs) {
      return std::make_shared<ProgramHelper>(runtime, programs, helper);
    };
    const ToolRendering drawn = RendererAccess::render(*this, raw_photo(photo), std::move(settings), hooks);
    return picture_of(drawn.rendering.picture, photo.type);
  });
}

std::string Renderer::device_name() const { return RendererAccess::state(*this).main().device().name(); }

// Both wait for a render in progress, which writes what they read.
std::string Renderer::last_profile() const {
  State& state = RendererAccess::state(*this);
  const std::lock_guard<std::mutex> lock(state.rendering);
  return state.profile;
}

std::size_t Renderer::programs_built() const {
  State& state = RendererAccess::state(*this);
  const std::lock_guard<std::mutex> lock(state.rendering);
  std::size_t built = 0;
  for (const auto& runtime : state.runtimes) built += runtime->programs().builds();
  return built;
}

}  // namespace pastel
