#include "apps/opencv_codecs.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>

#include "host/error.hpp"

namespace pastel {

namespace {

constexpr const char* kModuleName = "libpastel-opencv-codecs.so";

struct Module {
  int (*decode)(const unsigned char*, std::size_t, int, int*, int*, int*, unsigned char**) = nullptr;
  int (*encode)(const char*, int, int, int, const unsigned char*, unsigned char**, std::size_t*) = nullptr;
  int (*has_writer)(const char*) = nullptr;
  void (*release)(void*) = nullptr;
};

// The folders to look in, nearest first: where the object holding this code lies (the build tree keeps the
// module beside the program and the library; an installed library has it beside it), the library folder of
// an installed program, and the build tree this was compiled in (its tests and fuzzers).
std::vector<std::filesystem::path> module_candidates() {
  std::vector<std::filesystem::path> candidates;
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&module_candidates), &info) != 0 && info.dli_fname != nullptr) {
    const auto folder = std::filesystem::path(info.dli_fname).parent_path();
    candidates.push_back(folder / kModuleName);
    candidates.push_back((folder / PASTEL_BIN_TO_LIB / kModuleName).lexically_normal());
  }
  candidates.push_back(std::filesystem::path(PASTEL_BUILD_DIR) / kModuleName);
  return candidates;
}

template <typename Function>
bool resolve(void* handle, const char* name, Function& function) {
  function = reinterpret_cast<Function>(::dlsym(handle, name));
  return function != nullptr;
}

const Module& module() {
  static std::once_flag once;
  static Module loaded;
  static std::string failure;
  std::call_once(once, [] {
    for (const auto& candidate : module_candidates()) {
      std::error_code error;
      if (!std::filesystem::is_regular_file(candidate, error)) continue;
      void* handle = ::dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle == nullptr) {
        const char* why = ::dlerror();
        failure = "could not load " + candidate.string() + (why ? std::string(": ") + why : std::string());
        continue;
      }
      Module found;
      if (resolve(handle, "pastel_opencv_decode", found.decode) &&
          resolve(handle, "pastel_opencv_encode", found.encode) &&
          resolve(handle, "pastel_opencv_has_writer", found.has_writer) &&
          resolve(handle, "pastel_opencv_free", found.release)) {
        loaded = found;
        return;
      }
      failure = candidate.string() + " is not Pastel's OpenCV codec module";
      ::dlclose(handle);
    }
    if (failure.empty()) failure = std::string(kModuleName) + " was not found beside the program or its library";
  });
  if (loaded.decode == nullptr) {
    throw Error("this image type is read and written by OpenCV through Pastel's codec module, and " + failure);
  }
  return loaded;
}

}  // namespace

cv::Mat opencv_decode(const std::vector<unsigned char>& bytes, int flags) {
  const Module& codecs = module();
  int rows = 0, cols = 0, type = 0;
  unsigned char* pixels = nullptr;
  if (!codecs.decode(bytes.data(), bytes.size(), flags, &rows, &cols, &type, &pixels)) return {};
  const std::unique_ptr<unsigned char, void (*)(void*)> owned(pixels, codecs.release);
  return cv::Mat(rows, cols, type, pixels).clone();
}

bool opencv_encode(const std::string& extension, const cv::Mat& image, std::vector<unsigned char>& bytes) {
  const Module& codecs = module();
  const cv::Mat continuous = image.isContinuous() ? image : image.clone();
  unsigned char* encoded = nullptr;
  std::size_t size = 0;
  if (!codecs.encode(extension.c_str(), continuous.rows, continuous.cols, continuous.type(), continuous.data, &encoded,
                     &size)) {
    return false;
  }
  const std::unique_ptr<unsigned char, void (*)(void*)> owned(encoded, codecs.release);
  bytes.assign(encoded, encoded + size);
  return true;
}

bool opencv_has_writer(const std::string& path) { return module().has_writer(path.c_str()) != 0; }

}  // namespace pastel
