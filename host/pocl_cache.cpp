#include "host/pocl_cache.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <sstream>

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

// What the manifest records of a file. The modification time lets a run trust a file it finds as recorded
// without reading it (as make and git trust theirs): a write cut short changes the length or the time.
struct FileRecord {
  std::uint64_t size = 0;
  std::int64_t modified = 0;  // ns since the file clock's epoch
  std::uint64_t checksum = 0;
  bool operator==(const FileRecord& other) const {
    return size == other.size && modified == other.modified && checksum == other.checksum;
  }
  bool operator!=(const FileRecord& other) const { return !(*this == other); }
};

using Manifest = std::map<std::string, FileRecord>;

std::int64_t modification_time(const fs::directory_entry& entry, std::error_code& error) {
  return static_cast<std::int64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(entry.last_write_time(error).time_since_epoch()).count());
}

// Written into the folder when the tool creates it: only a folder holding it is ever removed, so a `pocl`
// folder of the user's own under the cache folder is never touched.
constexpr const char* kOwnedMarker = "pastel-owned";
// A manifest lists a line per file PoCL keeps (a few hundred at most); anything longer is damage.
constexpr std::uintmax_t kMaxManifestBytes = 4u << 20;

// PoCL leaves a temporary file (empty, `tempfile_XXXXXX`) in the folder's top on every start and never reads
// one back: like `last_accessed`, which it touches on every use, those are no part of the record.
bool is_pocl_temporary(const std::string& name) { return name.rfind("tempfile_", 0) == 0; }

bool skipped(const std::string& name) {
  return name == kManifest || name == kOwnedMarker || name == "last_accessed" || is_pocl_temporary(name);
}

// Files PoCL writes into its cache (the program's bitcode, a shared object per kernel and work-group size,
// build logs), and ours beside them.
bool pocl_file_name(const std::string& name) {
  const auto ends_with = [&](const char* suffix) {
    const std::size_t n = std::strlen(suffix);
    return name.size() >= n && name.compare(name.size() - n, n, suffix) == 0;
  };
  return skipped(name) || name.rfind("pastel-", 0) == 0 || ends_with(".bc") || ends_with(".so") ||
         name == "build.log" || ends_with(".partial");
}

// Every file PoCL keeps, by path relative to the folder, with its length, time and checksum; a file `known`
// records with the same length and time keeps its checksum unread. PoCL touches `last_accessed` on every use,
// so those are not part of the record.
Manifest survey(const fs::path& folder, const Manifest& known) {
  Manifest files;
  std::error_code error;
  for (auto it = fs::recursive_directory_iterator(folder, error); !error && it != fs::recursive_directory_iterator();
       it.increment(error)) {
    if (!it->is_regular_file(error) || skipped(it->path().filename().string())) continue;
    const std::string path = it->path().lexically_relative(folder).string();
    FileRecord record{it->file_size(error), modification_time(*it, error), 0};
    const auto entry = known.find(path);
    if (entry != known.end() && entry->second.size == record.size && entry->second.modified == record.modified) {
      record.checksum = entry->second.checksum;
    } else {
      std::uint64_t size = 0;
      record.checksum = file_checksum(it->path(), &size);
      record.size = size;
    }
    files[path] = record;
  }
  return files;
}

// Whether the folder holds what the manifest records: every recorded file with its length and checksum, and
// (when `exactly`) nothing else. Lengths are compared before anything is read, a file with its recorded time
// is not read, and anything that is neither a file nor a folder (a FIFO PoCL would block on) is damage.
bool holds(const fs::path& folder, const Manifest& recorded, bool exactly) {
  std::size_t matched = 0;
  std::error_code error;
  for (auto it = fs::recursive_directory_iterator(folder, error); !error && it != fs::recursive_directory_iterator();
       it.increment(error)) {
    const auto status = it->symlink_status(error);
    if (fs::is_directory(status)) continue;
    if (!fs::is_regular_file(status)) return false;
    if (skipped(it->path().filename().string())) continue;
    const auto entry = recorded.find(it->path().lexically_relative(folder).string());
    if (entry == recorded.end()) {
      if (exactly) return false;
      continue;
    }
    if (it->file_size(error) != entry->second.size) return false;
    if (modification_time(*it, error) != entry->second.modified) {
      std::uint64_t size = 0;
      if (file_checksum(it->path(), &size) != entry->second.checksum) return false;
    }
    ++matched;
  }
  return !error && matched == recorded.size();
}

// The manifest, if it is a regular file of a sensible size (a FIFO would block, /dev/zero never ends).
std::optional<Manifest> read_manifest(const fs::path& folder) {
  const fs::path where = folder / kManifest;
  std::error_code error;
  if (!fs::is_regular_file(fs::symlink_status(where, error)) || fs::file_size(where, error) > kMaxManifestBytes) {
    return std::nullopt;
  }
  std::ifstream file(where);
  if (!file) return std::nullopt;
  Manifest files;
  std::string line;
  while (std::getline(file, line)) {
    std::istringstream fields(line);
    FileRecord record;
    std::string path;
    if (fields >> record.size >> record.modified >> std::hex >> record.checksum >> std::dec &&
        std::getline(fields >> std::ws, path)) {
      files[path] = record;
    }
  }
  return files;
}

// Marked, or (written before the marker was) holding the tool's manifest, or a folder (not a link) that
// holds nothing but what PoCL and the tool write: one the tool made whose marker went with a removal cut
// short (killed between emptying and marking it), which would otherwise send every run to a cold folder of
// its own for good.
bool owned(const fs::path& folder) {
  std::error_code error;
  if (fs::is_regular_file(fs::symlink_status(folder / kOwnedMarker, error)) ||
      fs::is_regular_file(fs::symlink_status(folder / kManifest, error))) {
    return true;
  }
  if (!fs::is_directory(fs::symlink_status(folder, error))) return false;
  for (auto it = fs::recursive_directory_iterator(folder, error); !error && it != fs::recursive_directory_iterator();
       it.increment(error)) {
    const auto status = it->symlink_status(error);
    if (fs::is_directory(status)) continue;
    if (!fs::is_regular_file(status) || !pocl_file_name(it->path().filename().string())) return false;
  }
  return !error;
}

void mark_owned(const fs::path& folder) {
  std::error_code error;
  fs::create_directories(folder, error);
  std::ofstream(folder / kOwnedMarker) << "a PoCL kernel cache the pastel tool manages; it may remove this folder\n";
}

// Alone under the lock, no other run is using a folder of its own: those left behind by runs that were killed
// (the tool's, marked so), and PoCL's temporary files in the shared folder, go.
void remove_abandoned(const fs::path& cache_folder, const fs::path& shared) {
  std::error_code error;
  for (const auto& entry : fs::directory_iterator(cache_folder, error)) {
    const auto name = entry.path().filename().string();
    if (name.rfind("pocl-run-", 0) == 0 && fs::is_directory(entry.symlink_status(error)) &&
        fs::is_regular_file(fs::symlink_status(entry.path() / kOwnedMarker, error))) {
      fs::remove_all(entry.path(), error);
    }
  }
  for (const auto& entry : fs::directory_iterator(shared, error)) {
    if (is_pocl_temporary(entry.path().filename().string()) && fs::is_regular_file(entry.symlink_status(error))) {
      fs::remove(entry.path(), error);
    }
  }
}

// A new folder for this run alone, under `parent`, that nothing else can have named.
std::string private_folder(const fs::path& parent) {
  std::error_code error;
  fs::create_directories(parent, error);
  std::string pattern = (parent / "pocl-run-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr) return {};
  mark_owned(pattern);
  return pattern;
}

}  // namespace

PoclCacheGuard::PoclCacheGuard(const std::string& cache_folder) {
  if (std::getenv("POCL_CACHE_DIR")) return;  // the user's choice
  std::error_code error;
  const auto use_private = [&](const fs::path& parent) {
    folder_ = private_folder(parent);
    own_folder_ = !folder_.empty();
  };
  if (cache_folder.empty()) {
    // No cache of ours: PoCL still gets a folder only this run uses, not its unchecked default one.
    use_private(fs::temp_directory_path(error));
  } else {
    const fs::path shared = fs::path(cache_folder) / "pocl";
    fs::create_directories(cache_folder, error);
    lock_ = ::open((shared.string() + ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    const bool exists = fs::exists(fs::symlink_status(shared, error));
    if (lock_ < 0 || (exists && !owned(shared))) {
      // No lock to share under, or a folder that is not ours. Under the lock, a run that finds itself alone
      // knows this folder is in use.
      if (lock_ >= 0) ::flock(lock_, LOCK_SH);
      use_private(cache_folder);
    } else if (::flock(lock_, LOCK_EX | LOCK_NB) == 0) {
      if (exists) {
        const auto recorded = read_manifest(shared);
        if (!recorded || !holds(shared, *recorded, true)) fs::remove_all(shared, error);
      }
      remove_abandoned(cache_folder, shared);
      mark_owned(shared);
      folder_ = shared.string();
      ::flock(lock_, LOCK_SH);
    } else {
      ::flock(lock_, LOCK_SH);
      const auto recorded = read_manifest(shared);
      if (recorded && holds(shared, *recorded, false)) {
        folder_ = shared.string();
      } else {
        use_private(cache_folder);
      }
    }
  }
  if (!folder_.empty()) ::setenv("POCL_CACHE_DIR", folder_.c_str(), 1);
}

PoclCacheGuard::~PoclCacheGuard() {
  std::error_code error;
  if (own_folder_) fs::remove_all(folder_, error);
  if (lock_ >= 0) ::close(lock_);
}

void PoclCacheGuard::record() const {
  if (folder_.empty() || own_folder_ || ::flock(lock_, LOCK_EX | LOCK_NB) != 0) return;
  const fs::path folder(folder_);
  // The files the manifest lists were checked when this run started (or by the run that listed them since).
  const Manifest known = read_manifest(folder).value_or(Manifest{});
  Manifest files = survey(folder, known);
  for (auto it = files.begin(); it != files.end();)
    it = it->first.find(".partial") != std::string::npos ? files.erase(it) : std::next(it);
  if (files != known) {
    const std::string temporary =
        (folder / kManifest).string() + "." + std::to_string(std::random_device{}()) + ".partial";
    std::ofstream file(temporary);
    for (const auto& [path, entry] : files) {
      file << entry.size << ' ' << entry.modified << ' ' << std::hex << entry.checksum << std::dec << ' ' << path
           << '\n';
    }
    file.close();
    std::error_code error;
    if (file) fs::rename(temporary, folder / kManifest, error);
    if (!file || error) fs::remove(temporary, error);
  }
  ::flock(lock_, LOCK_SH);
}

}  // namespace pastel
