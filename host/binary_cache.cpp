#include "host/binary_cache.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <thread>

namespace pastel {

namespace fs = std::filesystem;

namespace {

std::string default_folder() {
  if (const char* explicit_folder = std::getenv("PASTEL_CACHE_DIR")) {
    return std::string(explicit_folder) == "off" ? std::string() : std::string(explicit_folder);
  }
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return std::string(xdg) + "/pastel";
  if (const char* home = std::getenv("HOME"); home && *home) return std::string(home) + "/.cache/pastel";
  return {};
}

// FNV-1a, 64 bits: stable across builds and machines, unlike std::hash.
std::uint64_t fnv1a(const unsigned char* bytes, std::size_t size) {
  std::uint64_t hash = 14695981039346656037ull;
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= bytes[i];
    hash *= 1099511628211ull;
  }
  return hash;
}
std::uint64_t fnv1a(const std::string& text) { return fnv1a(reinterpret_cast<const unsigned char*>(text.data()), text.size()); }

// A holder that stopped (or hangs) keeps its claim: past this, the waiter goes on without one.
constexpr std::chrono::seconds kLongestClaimWait{120};

// The file format's first bytes; a file written by an older format reads as damaged and is replaced.
constexpr char kMagic[8] = {'P', 'A', 'S', 'T', 'E', 'L', 'C', '2'};

}  // namespace

BinaryCache::BinaryCache() : folder_(default_folder()) {}

std::string BinaryCache::path(const std::string& key) const {
  char name[32];
  std::snprintf(name, sizeof(name), "%016llx.bin", static_cast<unsigned long long>(fnv1a(key)));
  return folder_ + "/" + name;
}

namespace {

// Reads the magic word and the key; false for another key or format.
bool header_matches(std::ifstream& file, const std::string& key) {
  char magic[sizeof(kMagic)];
  std::uint64_t key_size = 0;
  if (!file.read(magic, sizeof(magic)) || !std::equal(magic, magic + sizeof(magic), kMagic)) return false;
  if (!file.read(reinterpret_cast<char*>(&key_size), sizeof(key_size)) || key_size != key.size()) return false;
  std::string stored(key.size(), '\0');
  return file.read(stored.data(), static_cast<std::streamsize>(stored.size())) && stored == key;
}

bool is_regular_file(const std::string& where) {
  std::error_code error;
  return fs::is_regular_file(fs::symlink_status(where, error));
}

}  // namespace

bool BinaryCache::contains(const std::string& key) const {
  if (!enabled()) return false;
  const std::string where = path(key);
  if (!is_regular_file(where)) return false;
  std::ifstream file(where, std::ios::binary);
  return file && header_matches(file, key);
}

BinaryCache::Claim::~Claim() {
  if (descriptor_ >= 0) ::close(descriptor_);  // closing releases the flock
}

BinaryCache::Claim BinaryCache::claim(const std::string& key, Wait wait) const {
  if (!enabled()) return {};
  std::error_code error;
  fs::create_directories(folder_, error);
  const std::string where = path(key) + ".lock";
  // O_NOFOLLOW and O_NONBLOCK: a link or a FIFO put there is neither followed nor waited on.
  const int descriptor = ::open(where.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0644);
  if (descriptor < 0) return {};
  struct stat status {};
  if (::fstat(descriptor, &status) == 0 && S_ISREG(status.st_mode)) {
    const auto start = std::chrono::steady_clock::now();
    while (::flock(descriptor, LOCK_EX | LOCK_NB) != 0) {
      if (errno != EWOULDBLOCK || wait == Wait::No || std::chrono::steady_clock::now() - start > kLongestClaimWait) {
        ::close(descriptor);
        return {};
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return Claim(descriptor);
  }
  ::close(descriptor);
  return {};
}

std::optional<std::vector<unsigned char>> BinaryCache::load(const std::string& key) const {
  if (!enabled()) return std::nullopt;
  const std::string where = path(key);
  // Only a regular file: opening a FIFO put there would block forever. Anything else is replaced.
  std::error_code status_error;
  const auto status = fs::symlink_status(where, status_error);
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    fs::remove(where, status_error);
    return std::nullopt;
  }
  std::ifstream file(where, std::ios::binary);
  if (!file) return std::nullopt;
  const auto verified = [&]() -> std::optional<std::vector<unsigned char>> {
    std::uint64_t size = 0, checksum = 0;
    if (!header_matches(file, key)) return std::nullopt;
    if (!file.read(reinterpret_cast<char*>(&size), sizeof(size)) || !file.read(reinterpret_cast<char*>(&checksum), sizeof(checksum)))
      return std::nullopt;
    // The length is checked against the file before anything that large is allocated.
    const auto at = file.tellg();
    file.seekg(0, std::ios::end);
    if (size == 0 || static_cast<std::uint64_t>(file.tellg() - at) != size) return std::nullopt;
    file.seekg(at);
    std::vector<unsigned char> binary(size);
    if (!file.read(reinterpret_cast<char*>(binary.data()), static_cast<std::streamsize>(size))) return std::nullopt;
    if (fnv1a(binary.data(), binary.size()) != checksum) return std::nullopt;
    return binary;
  };
  auto binary = verified();
  if (!binary) {
    file.close();
    std::error_code error;
    fs::remove(where, error);
  }
  return binary;
}

void BinaryCache::store(const std::string& key, const std::vector<unsigned char>& binary) const {
  if (!enabled() || binary.empty()) return;
  std::error_code error;
  fs::create_directories(folder_, error);
  const std::string target = path(key);
  const std::string temporary = target + "." + std::to_string(std::random_device{}()) + ".partial";
  {
    std::ofstream file(temporary, std::ios::binary);
    const std::uint64_t key_size = key.size(), size = binary.size(), checksum = fnv1a(binary.data(), binary.size());
    file.write(kMagic, sizeof(kMagic));
    file.write(reinterpret_cast<const char*>(&key_size), sizeof(key_size));
    file.write(key.data(), static_cast<std::streamsize>(key.size()));
    file.write(reinterpret_cast<const char*>(&size), sizeof(size));
    file.write(reinterpret_cast<const char*>(&checksum), sizeof(checksum));
    file.write(reinterpret_cast<const char*>(binary.data()), static_cast<std::streamsize>(binary.size()));
    file.flush();
    if (!file) {
      file.close();
      fs::remove(temporary, error);
      return;
    }
  }
  fs::rename(temporary, target, error);
  if (error) fs::remove(temporary, error);
}

}  // namespace pastel
