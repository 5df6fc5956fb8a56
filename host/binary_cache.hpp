#pragma once
#include <optional>
#include <string>
#include <vector>

namespace pastel {

// Bytes kept on disk under a text key, so a process after the first skips slow work: program binaries (the
// key names platform, device, driver version, build options and full source) and the dart sets. One file
// per key, named by a hash of it: a magic word, the key, the binary's length and a 64-bit checksum of it,
// then the binary. What is loaded is verified against all of them; a file that does not match (another
// key, a stale format, a truncated or corrupted binary) is deleted and reads as a miss, so the caller
// rebuilds and stores a good one. Files are written under a temporary name, flushed and renamed, so a
// concurrent reader sees a whole file or none. The folder is $PASTEL_CACHE_DIR, else
// $XDG_CACHE_HOME/pastel, else $HOME/.cache/pastel; PASTEL_CACHE_DIR=off (or no folder) disables it.
class BinaryCache {
 public:
  BinaryCache();
  explicit BinaryCache(std::string folder) : folder_(std::move(folder)) {}

  bool enabled() const { return !folder_.empty(); }
  const std::string& folder() const { return folder_; }
  std::optional<std::vector<unsigned char>> load(const std::string& key) const;
  // Failures to write are ignored: the cache only saves time.
  void store(const std::string& key, const std::vector<unsigned char>& binary) const;

 private:
  std::string path(const std::string& key) const;
  std::string folder_;
};

}  // namespace pastel
