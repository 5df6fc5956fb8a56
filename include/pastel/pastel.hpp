#pragma once
// Pastel's public C++ interface: photographs into drawings in color pastel, pencil, colored pencil and
// charcoal, on any OpenCL device. This header, pastel/error.hpp and pastel/version.hpp are all that is
// installed; what they declare stays source-compatible within a major version (0.x: within a minor one).
//
//   pastel::Renderer renderer;                       // the default device; compiles on first use
//   pastel::Options options;
//   options.style = "pencil";
//   options.settings["outline"] = "0.8";             // any `pastel render` flag, by its long name
//   pastel::Image drawing = renderer.render(photo, options);
//
// Errors are thrown as pastel::Error (its message is one line a user can be shown); arguments the library
// refuses (unknown names, values out of range, images it cannot take) as its subclass pastel::InvalidArgument.
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "pastel/error.hpp"
#include "pastel/version.hpp"

namespace pastel {

enum class SampleType { UInt8, UInt16, Float32 };  // float samples are in [0, 1]

// Pixels the library reads and does not keep: rows top to bottom, samples interleaved in R, G, B(, A) order
// (1 channel: grey; where alpha is below 1 the paper shows through), in the machine's byte order; float
// samples outside [0, 1] are clamped. row_stride is the distance in bytes from one row's start to the next
// (0: rows packed); it lets a caller hand over a window of a larger image.
struct ImageView {
  const void* data = nullptr;
  int width = 0, height = 0, channels = 0;
  SampleType type = SampleType::UInt8;
  std::size_t row_stride = 0;
};

// An image the library returns: packed rows, RGB, of the photo's sample type.
struct Image {
  int width = 0, height = 0, channels = 0;
  SampleType type = SampleType::UInt8;
  std::vector<unsigned char> bytes;
  ImageView view() const { return {bytes.data(), width, height, channels, type, 0}; }
};

// What to draw. `settings` takes every flag of `pastel render` that sets the drawing, by its long name
// without the dashes and with its value as the command line spells it: {"length", "20"}, {"palette",
// "artist-24"}, {"regions", "map.png"}, {"transparency", "0.2,0.5"}; a switch takes "true" or "false".
// Flags that name this run's files or devices (input, output, profile, device) are not settings.
struct Options {
  std::string style = "pastel";  // pastel, pencil, pencil-classic, charcoal or colored-pencil
  std::string preset;            // empty: the style's own (auto for pastel and charcoal)
  std::uint32_t seed = 1;        // every random choice follows from it: the same seed, the same picture
  std::map<std::string, std::string> settings;
};

// An OpenCL device the library can render on.
struct DeviceInfo {
  int index = 0;            // what Renderer's `device` takes (as a number)
  std::string name;         // as the driver names it
  std::string description;  // platform, type, compute units, memory
};

// One row of `pastel presets`: a named set of stroke or pencil parameters.
struct PresetInfo {
  std::string name;
  std::string styles;  // the styles that take it: "pastel, charcoal" or "pencil, pencil-classic"
  std::string source;  // where its values come from
};

// One row of `pastel palettes`: a built-in pencil set for colored pencil.
struct PaletteInfo {
  std::string name;
  int pencils = 0;
};

PASTEL_API std::vector<DeviceInfo> available_devices();  // empty where OpenCL finds none
PASTEL_API std::vector<PresetInfo> available_presets();
PASTEL_API std::vector<PaletteInfo> available_palettes();
PASTEL_API std::vector<std::string> available_styles();

// Where a Renderer draws. `device` as `pastel render --device` takes it: an index from available_devices(),
// "cpu", "gpu" or a substring of a device's name, several separated by commas; empty: the first GPU, else
// the first CPU device. With several devices the per-pixel stages run on the fastest and the host-heavy ones
// beside the host; `place` moves stages, as "STAGE=DEVICE" entries (`pastel render --place`), DEVICE one of
// `device`'s. `device_memory_limit_mib` pretends each device has only that much memory (0: its own), so that
// photos too large for it are refused as they would be on a smaller device.
struct RendererOptions {
  std::string device;
  std::vector<std::string> place;
  double device_memory_limit_mib = 0.0;
};

struct RendererAccess;  // the command line's way in (not installed)

// Renders photos on one device (or several, comma separated), keeping its context, compiled programs and
// caches from one render to the next: the first render compiles (or reads compiled programs from the disk
// cache), later ones of any size compile nothing. One render at a time per Renderer; calls from several
// threads wait for each other. A Renderer moved from throws pastel::Error from every call but assignment.
// Listing or choosing a device sets POCL_WORK_GROUP_SPECIALIZATION=0 in the process's environment unless it
// is set already: PoCL then compiles each kernel once, not once per work-group size (half a cold start).
class PASTEL_API Renderer {
 public:
  explicit Renderer(const std::string& device = {});  // RendererOptions::device
  explicit Renderer(const RendererOptions& options);
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // The drawing of `photo`: RGB, the photo's size and sample type.
  Image render(const ImageView& photo, const Options& options = {});
  // Throws what render() would throw for these options and a photo of this size, without a photo: a caller
  // can check before it decodes or copies one.
  void check(int width, int height, const Options& options = {}) const;

  std::string device_name() const;
  // The last render's stage times and timeline as JSON (the document `pastel render --profile` writes).
  std::string last_profile() const;
  // How many OpenCL programs this Renderer has built or read from the disk cache so far. This and
  // last_profile() wait for a render in progress.
  std::size_t programs_built() const;

 private:
  friend struct RendererAccess;
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace pastel
