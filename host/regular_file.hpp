#pragma once
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "host/error.hpp"

namespace pastel {

// The most a text file the tool reads (a palette, the region presets) may hold: real ones are a few KiB.
constexpr std::uintmax_t kMaxTextFileBytes = 1 << 20;

// Refuses, before anything opens it, a file that is missing or not a regular one (after symlinks): reading a
// FIFO or a terminal blocks forever, a folder or a device reads nonsense. `what` names it: "input", "palette".
// A file larger than `max_bytes` (when given) is refused too, before it is read.
inline void require_regular_file(const std::string& path, const std::string& what, std::uintmax_t max_bytes = 0) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) throw Error(what + " '" + path + "' does not exist");
  if (std::filesystem::is_directory(status)) throw Error(what + " '" + path + "' is a folder, not a file");
  if (!std::filesystem::is_regular_file(status)) {
    throw Error(what + " '" + path + "' is not a regular file (a pipe, device or socket)");
  }
  if (max_bytes > 0) {
    const auto size = std::filesystem::file_size(path, error);
    if (!error && size > max_bytes) {
      throw Error(what + " '" + path + "' is " + std::to_string(size >> 10) + " KiB, more than the " +
                  std::to_string(max_bytes >> 10) + " KiB such a file may have");
    }
  }
}

// The whole of a file require_regular_file has let through; `what` names it in the error.
inline std::vector<unsigned char> read_file_bytes(const std::string& path, const std::string& what) {
  std::ifstream file(path, std::ios::binary);
  if (!file.is_open()) throw Error(what + " '" + path + "' cannot be read");
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) throw Error(what + " '" + path + "' cannot be read");
  return bytes;
}

}  // namespace pastel
