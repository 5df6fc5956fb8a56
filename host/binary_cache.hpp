#pragma once
#include <optional>
#include <string>
#include <utility>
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
  // Whether a file for the key is there, by its header alone (load still verifies the binary).
  bool contains(const std::string& key) const;
  // Failures to write are ignored: the cache only saves time.
  void store(const std::string& key, const std::vector<unsigned char>& binary) const;

  // The right to make a key's binary, across processes: an flock on a lock file beside it, released when the
  // Claim goes. A process that finds a binary missing claims it, looks again (another may have stored it
  // meanwhile) and only then makes it, so two processes never make the same one. Without a folder, or
  // where no lock file can be made, no claim is held and callers go on alone.
  class Claim {
   public:
    Claim() = default;
    explicit Claim(int descriptor) : descriptor_(descriptor) {}
    Claim(Claim&& other) noexcept : descriptor_(std::exchange(other.descriptor_, -1)) {}
    Claim& operator=(Claim&&) = delete;
    ~Claim();
    bool held() const { return descriptor_ >= 0; }

   private:
    int descriptor_ = -1;
  };
  enum class Wait { Yes, No };
  // Wait::No: returns at once, holding nothing, when another process holds the claim; Wait::Yes waits for it,
  // for at most two minutes (a holder that stopped must not stop this process too).
  Claim claim(const std::string& key, Wait wait) const;

 private:
  std::string path(const std::string& key) const;
  std::string folder_;
};

}  // namespace pastel
