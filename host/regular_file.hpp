#pragma once
#include <filesystem>
#include <string>

#include "host/error.hpp"

namespace pastel {

// Refuses, before anything opens it, a file that is missing or not a regular one (after symlinks): reading a
// FIFO or a terminal blocks forever, a folder or a device reads nonsense. `what` names it: "input", "palette".
inline void require_regular_file(const std::string& path, const std::string& what) {
  std::error_code error;
  const auto status = std::filesystem::status(path, error);
  if (!std::filesystem::exists(status)) throw Error(what + " '" + path + "' does not exist");
  if (std::filesystem::is_directory(status)) throw Error(what + " '" + path + "' is a folder, not a file");
  if (!std::filesystem::is_regular_file(status)) {
    throw Error(what + " '" + path + "' is not a regular file (a pipe, device or socket)");
  }
}

}  // namespace pastel
