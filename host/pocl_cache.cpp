#include "host/pocl_cache.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace pastel {

namespace fs = std::filesystem;

namespace {

constexpr const char* kManifest = "pastel-manifest";

// FNV-1a over 8-byte words (the tail byte by byte): a corruption detector fast enough to run over the folder
// at every start.
std::uint64_t file_checksum(const fs::path& path, std::uint64_t* size) {
  std::ifstream file(path, std::ios::binary);
  std::uint64_t hash = 14695981039346656037ull;
  *size = 0;
  char buffer[1 << 16];
  while (file.read(buffer, sizeof(buffer)) || file.gcount() > 0) {
    const auto count = static_cast<std::size_t>(file.gcount());
    std::size_t i = 0;
    for (; i + 8 <= count; i += 8) {
      std::uint64_t word;
      std::memcpy(&word, buffer + i, 8);
      hash = (hash ^ word) * 1099511628211ull;
    }
    for (; i < count; ++i) hash = (hash ^ static_cast<unsigned char>(buffer[i])) * 1099511628211ull;
    *size += count;
  }
  return hash;
}

// Every file PoCL keeps, by path relative to the folder: (length, checksum). PoCL touches `last_accessed`
// on every use, so those are not part of the record.
std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> survey(const fs::path& folder) {
  std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> files;
  std::error_code error;
  for (auto it = fs::recursive_directory_iterator(folder, error); !error && it != fs::recursive_directory_iterator();
       it.increment(error)) {
    if (!it->is_regular_file(error)) continue;
    const auto name = it->path().filename().string();
    if (name == kManifest || name == "last_accessed") continue;
    std::uint64_t size = 0;
    const auto checksum = file_checksum(it->path(), &size);
    files[fs::relative(it->path(), folder, error).string()] = {size, checksum};
  }
  return files;
}

std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> read_manifest(const fs::path& folder, bool* found) {
  std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> files;
  std::ifstream file(folder / kManifest);
  *found = static_cast<bool>(file);
  std::string line;
  while (std::getline(file, line)) {
    std::istringstream fields(line);
    std::uint64_t size = 0, checksum = 0;
    std::string path;
    if (fields >> size >> std::hex >> checksum >> std::dec && std::getline(fields >> std::ws, path)) files[path] = {size, checksum};
  }
  return files;
}

}  // namespace

PoclCacheGuard::PoclCacheGuard(const std::string& cache_folder) {
  if (std::getenv("POCL_CACHE_DIR") || cache_folder.empty()) return;
  const fs::path shared = fs::path(cache_folder) / "pocl";
  std::error_code error;
  fs::create_directories(cache_folder, error);
  lock_ = ::open((shared.string() + ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_ < 0) return;  // no lock, no sharing: PoCL keeps its default folder
  folder_ = shared.string();
  bool found = false;
  if (::flock(lock_, LOCK_EX | LOCK_NB) == 0) {
    if (fs::exists(shared, error)) {
      const auto recorded = read_manifest(shared, &found);
      if (!found || recorded != survey(shared)) fs::remove_all(shared, error);
    }
    ::flock(lock_, LOCK_SH);
  } else {
    ::flock(lock_, LOCK_SH);
    const auto recorded = read_manifest(shared, &found);
    const auto present = survey(shared);
    const bool damaged = std::any_of(recorded.begin(), recorded.end(), [&](const auto& entry) {
      const auto it = present.find(entry.first);
      return it == present.end() || it->second != entry.second;
    });
    if (damaged) {
      folder_ = (fs::path(cache_folder) / ("pocl-" + std::to_string(::getpid()))).string();
      own_folder_ = true;
      fs::remove_all(folder_, error);
    }
  }
  fs::create_directories(folder_, error);
  ::setenv("POCL_CACHE_DIR", folder_.c_str(), 1);
}

PoclCacheGuard::~PoclCacheGuard() {
  std::error_code error;
  if (own_folder_) fs::remove_all(folder_, error);
  if (lock_ >= 0) ::close(lock_);
}

void PoclCacheGuard::record() const {
  if (folder_.empty() || own_folder_ || ::flock(lock_, LOCK_EX | LOCK_NB) != 0) return;
  const fs::path folder(folder_);
  const std::string temporary = (folder / kManifest).string() + "." + std::to_string(std::random_device{}()) + ".partial";
  std::ofstream file(temporary);
  for (const auto& [path, entry] : survey(folder)) {
    if (path.find(".partial") != std::string::npos) continue;
    file << entry.first << ' ' << std::hex << entry.second << std::dec << ' ' << path << '\n';
  }
  file.close();
  std::error_code error;
  if (file) fs::rename(temporary, folder / kManifest, error);
  if (!file || error) fs::remove(temporary, error);
  ::flock(lock_, LOCK_SH);
}

}  // namespace pastel
