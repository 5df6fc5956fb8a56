#include "apps/image_header.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>

namespace pastel {

namespace {

std::uint32_t big_endian(const unsigned char* p, int bytes) {
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}
std::uint32_t little_endian(const unsigned char* p, int bytes) {
  std::uint32_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

std::optional<ImageSize> sized(std::uint64_t width, std::uint64_t height) {
  // Dimensions beyond int are reported as the largest int: still far over any budget.
  const auto clamp = [](std::uint64_t v) { return static_cast<int>(std::min<std::uint64_t>(v, 0x7fffffff)); };
  if (width == 0 || height == 0) return std::nullopt;
  return ImageSize{clamp(width), clamp(height)};
}

bool jpeg_magic(const unsigned char* head) { return head[0] == 0xff && head[1] == 0xd8; }

std::optional<ImageSize> jpeg_size(std::ifstream& file) {
  // Markers after SOI; a start-of-frame (C0-CF but C4, C8, CC) holds height then width.
  file.seekg(2);
  unsigned char marker[4];
  while (file.read(reinterpret_cast<char*>(marker), 2)) {
    if (marker[0] != 0xff) return std::nullopt;
    if (marker[1] == 0xff) {
      file.seekg(-1, std::ios::cur);
      continue;
    }
    if (!file.read(reinterpret_cast<char*>(marker + 2), 2)) return std::nullopt;
    const std::uint32_t length = big_endian(marker + 2, 2);
    const unsigned char type = marker[1];
    if (type >= 0xc0 && type <= 0xcf && type != 0xc4 && type != 0xc8 && type != 0xcc) {
      unsigned char frame[5];
      if (!file.read(reinterpret_cast<char*>(frame), 5)) return std::nullopt;
      return sized(big_endian(frame + 3, 2), big_endian(frame + 1, 2));
    }
    if (length < 2) return std::nullopt;
    file.seekg(length - 2, std::ios::cur);
  }
  return std::nullopt;
}

std::optional<ImageSize> tiff_size(std::ifstream& file, bool little) {
  const auto read = [&](std::uint64_t at, int bytes) -> std::optional<std::uint32_t> {
    unsigned char b[4];
    file.seekg(static_cast<std::streamoff>(at));
    if (!file.read(reinterpret_cast<char*>(b), bytes)) return std::nullopt;
    return little ? little_endian(b, bytes) : big_endian(b, bytes);
  };
  const auto directory = read(4, 4);
  if (!directory) return std::nullopt;
  const auto entries = read(*directory, 2);
  if (!entries) return std::nullopt;
  std::uint64_t width = 0, height = 0;
  for (std::uint32_t e = 0; e < *entries && e < 512; ++e) {
    const std::uint64_t at = *directory + 2 + 12ull * e;
    const auto tag = read(at, 2), type = read(at + 2, 2);
    if (!tag || !type) return std::nullopt;
    const auto value = read(at + 8, *type == 3 ? 2 : 4);  // SHORT or LONG
    if (!value) return std::nullopt;
    if (*tag == 256) width = *value;
    if (*tag == 257) height = *value;
  }
  return sized(width, height);
}

}  // namespace

std::optional<ImageSize> read_image_size(const std::string& path) {
  // Only a regular file: opening a FIFO would block (load_image refuses the others with a message).
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) return std::nullopt;
  std::ifstream file(path, std::ios::binary);
  std::array<unsigned char, 26> head{};
  if (!file.read(reinterpret_cast<char*>(head.data()), static_cast<std::streamsize>(head.size()))) return std::nullopt;
  static const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (std::equal(png, png + 8, head.begin()) && head[12] == 'I' && head[13] == 'H' && head[14] == 'D' && head[15] == 'R') {
    return sized(big_endian(&head[16], 4), big_endian(&head[20], 4));
  }
  if (jpeg_magic(head.data())) return jpeg_size(file);
  if ((head[0] == 'I' && head[1] == 'I' && head[2] == 42 && head[3] == 0) ||
      (head[0] == 'M' && head[1] == 'M' && head[2] == 0 && head[3] == 42)) {
    return tiff_size(file, head[0] == 'I');
  }
  if (head[0] == 'B' && head[1] == 'M') {
    // BITMAPINFOHEADER: signed width and height (negative height: top-down rows).
    const auto width = static_cast<std::int32_t>(little_endian(&head[18], 4));
    const auto height = static_cast<std::int32_t>(little_endian(&head[22], 4));
    return sized(static_cast<std::uint64_t>(std::abs(static_cast<std::int64_t>(width))),
                 static_cast<std::uint64_t>(std::abs(static_cast<std::int64_t>(height))));
  }
  return std::nullopt;
}

bool is_jpeg(const std::string& path) {
  unsigned char head[2] = {0, 0};
  std::ifstream(path, std::ios::binary).read(reinterpret_cast<char*>(head), 2);
  return jpeg_magic(head);
}

}  // namespace pastel
