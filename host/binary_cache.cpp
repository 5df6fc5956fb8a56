#include "host/binary_cache.hpp"

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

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
std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  return hash;
}

}  // namespace

BinaryCache::BinaryCache() : folder_(default_folder()) {}

std::string BinaryCache::path(const std::string& key) const {
  char name[32];
  std::snprintf(name, sizeof(name), "%016llx.bin", static_cast<unsigned long long>(fnv1a(key)));
  return folder_ + "/" + name;
}

std::optional<std::vector<unsigned char>> BinaryCache::load(const std::string& key) const {
  if (!enabled()) return std::nullopt;
  std::ifstream file(path(key), std::ios::binary);
  if (!file) return std::nullopt;
  std::uint64_t key_size = 0;
  if (!file.read(reinterpret_cast<char*>(&key_size), sizeof(key_size)) || key_size != key.size()) return std::nullopt;
  std::string stored(key.size(), '\0');
  if (!file.read(stored.data(), static_cast<std::streamsize>(stored.size())) || stored != key) return std::nullopt;
  std::vector<unsigned char> binary((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (binary.empty()) return std::nullopt;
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
    const std::uint64_t key_size = key.size();
    file.write(reinterpret_cast<const char*>(&key_size), sizeof(key_size));
    file.write(key.data(), static_cast<std::streamsize>(key.size()));
    file.write(reinterpret_cast<const char*>(binary.data()), static_cast<std::streamsize>(binary.size()));
    if (!file) {
      fs::remove(temporary, error);
      return;
    }
  }
  fs::rename(temporary, target, error);
  if (error) fs::remove(temporary, error);
}

}  // namespace pastel
