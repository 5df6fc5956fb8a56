// pastel._pastel: the public C++ interface for Python. Arrays come in as NumPy hands them over (read where
// each row's pixels are packed, copied otherwise), the render runs without the GIL, the picture goes back
// as an array that owns the library's buffer.
#include <dlfcn.h>
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/map.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cstring>
#include <new>
#include <pastel/pastel.hpp>

#include "api/program_helper.hpp"

namespace nb = nanobind;

namespace {

using Photo = nb::ndarray<nb::ro, nb::device::cpu>;

struct Layout {
  pastel::SampleType type;
  std::size_t item;
};

Layout layout_of(const Photo& photo) {
  if (photo.dtype() == nb::dtype<std::uint8_t>()) return {pastel::SampleType::UInt8, 1};
  if (photo.dtype() == nb::dtype<std::uint16_t>()) return {pastel::SampleType::UInt16, 2};
  if (photo.dtype() == nb::dtype<float>()) return {pastel::SampleType::Float32, 4};
  throw pastel::InvalidArgument("the photo's dtype must be uint8, uint16 or float32 (convert with .astype)");
}

// A view of the photo: its own memory where every row is packed pixels (any distance between rows),
// otherwise `copy`, packed, once `renderer` has checked the options for a photo of this size (a broadcast
// array can stand for terabytes).
pastel::ImageView view_of(const Photo& photo, const pastel::Renderer& renderer, const pastel::Options& options,
                          std::vector<unsigned char>& copy) {
  const Layout layout = layout_of(photo);
  if (photo.ndim() != 2 && photo.ndim() != 3) {
    throw pastel::InvalidArgument("the photo must be H x W (grey) or H x W x C, not " + std::to_string(photo.ndim()) +
                                  "-dimensional");
  }
  const auto height = static_cast<std::int64_t>(photo.shape(0)), width = static_cast<std::int64_t>(photo.shape(1));
  const auto channels = photo.ndim() == 3 ? static_cast<std::int64_t>(photo.shape(2)) : 1;
  if (height == 0 || width == 0) {
    throw pastel::InvalidArgument("the photo is empty (" + std::to_string(height) + "x" + std::to_string(width) + ")");
  }
  if (channels != 1 && channels != 3 && channels != 4) {
    throw pastel::InvalidArgument("the photo has " + std::to_string(channels) +
                                  " channels; grey (1), RGB (3) or RGBA (4) expected");
  }
  if (width > (1 << 20) || height > (1 << 20)) throw pastel::InvalidArgument("the photo is over 2^20 pixels a side");
  const std::int64_t row = photo.stride(0), pixel = photo.stride(1), sample = photo.ndim() == 3 ? photo.stride(2) : 1;
  pastel::ImageView view{
      photo.data(), static_cast<int>(width), static_cast<int>(height), static_cast<int>(channels), layout.type, 0};
  const bool rows_packed = (channels == 1 || sample == 1) && pixel == channels && row >= width * channels;
  if (rows_packed) {
    view.row_stride = static_cast<std::size_t>(row) * layout.item;
    return view;
  }
  renderer.check(view.width, view.height, options);
  try {
    copy.resize(static_cast<std::size_t>(width * height * channels) * layout.item);
  } catch (const std::bad_alloc&) {
    throw pastel::InvalidArgument("the photo (" + std::to_string(height) + "x" + std::to_string(width) +
                                  ") is too large to copy into packed rows");
  }
  const auto* from = static_cast<const unsigned char*>(photo.data());
  unsigned char* to = copy.data();
  for (std::int64_t y = 0; y < height; ++y)
    for (std::int64_t x = 0; x < width; ++x)
      for (std::int64_t c = 0; c < channels; ++c, to += layout.item)
        std::memcpy(to, from + (y * row + x * pixel + c * sample) * static_cast<std::int64_t>(layout.item),
                    layout.item);
  view.data = copy.data();
  return view;
}

nb::object render(pastel::Renderer& renderer, const Photo& photo, const std::string& style, const std::string& preset,
                  std::uint32_t seed, const std::map<std::string, std::string>& settings) {
  const pastel::Options options{style, preset, seed, settings};
  std::vector<unsigned char> copy;
  const pastel::ImageView view = view_of(photo, renderer, options, copy);
  auto* drawing = new pastel::Image;
  {
    const nb::gil_scoped_release unlocked;
    try {
      *drawing = renderer.render(view, options);
    } catch (...) {
      delete drawing;
      throw;
    }
  }
  const nb::capsule owner(drawing, [](void* image) noexcept { delete static_cast<pastel::Image*>(image); });
  const std::size_t shape[3] = {static_cast<std::size_t>(drawing->height), static_cast<std::size_t>(drawing->width),
                                static_cast<std::size_t>(drawing->channels)};
  const nb::dlpack::dtype dtype = drawing->type == pastel::SampleType::UInt8    ? nb::dtype<std::uint8_t>()
                                  : drawing->type == pastel::SampleType::UInt16 ? nb::dtype<std::uint16_t>()
                                                                                : nb::dtype<float>();
  return nb::cast(nb::ndarray<nb::numpy>(drawing->bytes.data(), 3, shape, owner, nullptr, dtype));
}

// A cold render compiles beside a helper process (api/program_helper.hpp). The wheel holds no `pastel`
// tool, so the helper is this interpreter, isolated and without site packages, loading this module again.
constexpr const char* kHelperScript =
    "import sys, importlib.util as u\n"
    "spec = u.spec_from_file_location('pastel._pastel', sys.argv[1])\n"
    "module = u.module_from_spec(spec)\n"
    "spec.loader.exec_module(module)\n"
    "sys.exit(module._build_programs(sys.argv[2:]))\n";

// Only where sys.executable is a Python: an embedding program (uWSGI, say) names itself there, and would be
// started with the interpreter's arguments.
void use_this_interpreter_as_helper() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&use_this_interpreter_as_helper), &info) == 0 || info.dli_fname == nullptr)
    return;
  const auto executable = nb::cast<std::string>(nb::module_::import_("sys").attr("executable"));
  const std::string name = executable.substr(executable.find_last_of('/') + 1), prefix = "python";
  const bool python =
      name.rfind(prefix, 0) == 0 && name.find_first_not_of("0123456789.", prefix.size()) == std::string::npos;
  if (python) pastel::set_library_helper_command({executable, "-I", "-S", "-c", kHelperScript, info.dli_fname});
}

}  // namespace

NB_MODULE(_pastel, module) {
  static PyObject* error = PyErr_NewExceptionWithDoc(
      "pastel.Error", "Pastel could not draw (one line a user can be shown).", PyExc_Exception, nullptr);
  static PyObject* invalid = PyErr_NewExceptionWithDoc(
      "pastel.InvalidArgument", "An argument Pastel refuses: an unknown name, a value out of range, an unusable array.",
      PyTuple_Pack(2, error, PyExc_ValueError), nullptr);
  module.attr("Error") = nb::handle(error);
  module.attr("InvalidArgument") = nb::handle(invalid);
  nb::register_exception_translator([](const std::exception_ptr& raised, void*) {
    try {
      std::rethrow_exception(raised);
    } catch (const pastel::InvalidArgument& refused) {
      PyErr_SetString(invalid, refused.what());
    } catch (const pastel::Error& failed) {
      PyErr_SetString(error, failed.what());
    }
  });

  module.def("_build_programs", [](const std::vector<std::string>& arguments) {
    if (arguments.size() < 5 || arguments[0] != "--for-version" || arguments[2] != "--device" || arguments[4] != "--")
      throw pastel::InvalidArgument("_build_programs takes --for-version V --device N -- PROGRAMS");
    const nb::gil_scoped_release unlocked;
    return pastel::build_programs_command(arguments[1], arguments[3], {arguments.begin() + 5, arguments.end()});
  });
  use_this_interpreter_as_helper();
  module.def("version", [] { return std::string(pastel::version()); });
  module.def("styles", &pastel::available_styles);
  module.def("devices", [] {
    nb::list found;
    for (const auto& device : pastel::available_devices()) {
      nb::dict entry;
      entry["index"] = device.index;
      entry["name"] = device.name;
      entry["description"] = device.description;
      found.append(entry);
    }
    return found;
  });
  module.def("presets", [] {
    nb::list found;
    for (const auto& preset : pastel::available_presets()) {
      nb::dict entry;
      entry["name"] = preset.name;
      entry["styles"] = preset.styles;
      entry["source"] = preset.source;
      found.append(entry);
    }
    return found;
  });
  module.def("palettes", [] {
    nb::list found;
    for (const auto& palette : pastel::available_palettes()) {
      nb::dict entry;
      entry["name"] = palette.name;
      entry["pencils"] = palette.pencils;
      found.append(entry);
    }
    return found;
  });

  nb::class_<pastel::Renderer>(module, "Renderer")
      .def(
          "__init__",
          [](pastel::Renderer* renderer, const std::string& device, const std::vector<std::string>& place,
             double device_memory_limit_mib) {
            new (renderer) pastel::Renderer(pastel::RendererOptions{device, place, device_memory_limit_mib});
          },
          nb::arg("device"), nb::arg("place"), nb::arg("device_memory_limit_mib"))
      .def("render", &render, nb::arg("photo"), nb::arg("style"), nb::arg("preset"), nb::arg("seed"),
           nb::arg("settings"))
      .def(
          "check",
          [](const pastel::Renderer& renderer, int width, int height, const std::string& style,
             const std::string& preset, std::uint32_t seed, const std::map<std::string, std::string>& settings) {
            renderer.check(width, height, {style, preset, seed, settings});
          },
          nb::arg("width"), nb::arg("height"), nb::arg("style"), nb::arg("preset"), nb::arg("seed"),
          nb::arg("settings"))
      .def_prop_ro("device_name", &pastel::Renderer::device_name)
      .def_prop_ro("programs_built", &pastel::Renderer::programs_built)
      .def("last_profile", &pastel::Renderer::last_profile);
}
