#include "apps/exif_orientation.hpp"

#include <cstdint>
#include <cstring>
#include <opencv2/core.hpp>

#include "apps/image_header.hpp"

namespace pastel {

namespace {

constexpr int kAsStored = 1;
constexpr std::uint16_t kOrientationTag = 0x0112;

std::uint32_t read_uint(const unsigned char* p, int bytes, bool little) {
  std::uint32_t value = 0;
  for (int i = 0; i < bytes; ++i) value |= static_cast<std::uint32_t>(p[little ? i : bytes - 1 - i]) << (8 * i);
  return value;
}

// IFD0's orientation in a TIFF-structured EXIF block (some writers put "Exif\0\0" before it).
int tiff_orientation(const unsigned char* data, std::size_t size) {
  if (size >= 6 && std::memcmp(data, "Exif\0\0", 6) == 0) data += 6, size -= 6;
  if (size < 8) return kAsStored;
  const bool little = data[0] == 'I' && data[1] == 'I';
  if (!little && !(data[0] == 'M' && data[1] == 'M')) return kAsStored;
  if (read_uint(data + 2, 2, little) != 42) return kAsStored;
  const std::uint32_t directory = read_uint(data + 4, 4, little);
  if (directory > size - 2 || directory < 8) return kAsStored;
  const std::uint32_t entries = read_uint(data + directory, 2, little);
  for (std::uint32_t i = 0; i < entries; ++i) {
    const std::uint64_t at = directory + 2 + 12ull * i;
    if (at + 12 > size) break;
    if (read_uint(data + at, 2, little) != kOrientationTag) continue;
    const std::uint32_t type = read_uint(data + at + 2, 2, little);
    // SHORT, as EXIF has it, or LONG, as some writers put it.
    const std::uint32_t value = type == 3   ? read_uint(data + at + 8, 2, little)
                                : type == 4 ? read_uint(data + at + 8, 4, little)
                                            : 0;
    return value >= 1 && value <= 8 ? static_cast<int>(value) : kAsStored;
  }
  return kAsStored;
}

int png_orientation(const std::vector<unsigned char>& bytes) {
  std::size_t at = 8;
  while (at + 12 <= bytes.size()) {
    const std::uint32_t length = read_uint(bytes.data() + at, 4, false);
    if (length > bytes.size() - at - 12) break;
    const unsigned char* type = bytes.data() + at + 4;
    if (std::memcmp(type, "eXIf", 4) == 0) return tiff_orientation(bytes.data() + at + 8, length);
    if (std::memcmp(type, "IEND", 4) == 0) break;
    at += 12 + static_cast<std::size_t>(length);
  }
  return kAsStored;
}

int webp_orientation(const std::vector<unsigned char>& bytes) {
  std::size_t at = 12;
  while (at + 8 <= bytes.size()) {
    const std::uint32_t length = read_uint(bytes.data() + at + 4, 4, true);
    if (length > bytes.size() - at - 8) break;
    if (std::memcmp(bytes.data() + at, "EXIF", 4) == 0) return tiff_orientation(bytes.data() + at + 8, length);
    at += 8 + static_cast<std::size_t>(length) + (length & 1u);  // chunks are padded to even sizes
  }
  return kAsStored;
}

// The orientation in a JPEG's APP1 "Exif" segment, looked for among the segments before the scan data.
int jpeg_orientation(const std::vector<unsigned char>& bytes) {
  std::size_t at = 2;
  while (at + 4 <= bytes.size() && bytes[at] == 0xff) {
    const unsigned char marker = bytes[at + 1];
    if (marker == 0xff) {  // a fill byte before the marker
      ++at;
      continue;
    }
    if (marker == 0xda || marker == 0xd9) break;                 // the scan, or the end
    if (marker == 0x01 || (marker >= 0xd0 && marker <= 0xd7)) {  // markers without a length
      at += 2;
      continue;
    }
    const std::uint32_t length = read_uint(bytes.data() + at + 2, 2, false);
    if (length < 2 || length > bytes.size() - at - 2) break;
    if (marker == 0xe1 && length >= 8 && std::memcmp(bytes.data() + at + 4, "Exif\0\0", 6) == 0) {
      return tiff_orientation(bytes.data() + at + 4, length - 2);
    }
    at += 2 + static_cast<std::size_t>(length);
  }
  return kAsStored;
}

}  // namespace

void apply_exif_orientation(cv::Mat& mat, int orientation) {
  switch (orientation) {
    case 2: cv::flip(mat, mat, 1); break;
    case 3: cv::rotate(mat, mat, cv::ROTATE_180); break;
    case 4: cv::flip(mat, mat, 0); break;
    case 5: cv::transpose(mat, mat); break;
    case 6: cv::rotate(mat, mat, cv::ROTATE_90_CLOCKWISE); break;
    case 7: cv::transpose(mat, mat), cv::rotate(mat, mat, cv::ROTATE_180); break;
    case 8: cv::rotate(mat, mat, cv::ROTATE_90_COUNTERCLOCKWISE); break;
    default: break;
  }
}

int png_or_webp_exif_orientation(const std::vector<unsigned char>& bytes) {
  if (is_png(bytes)) return png_orientation(bytes);
  if (bytes.size() >= 12 && std::memcmp(bytes.data(), "RIFF", 4) == 0 && std::memcmp(bytes.data() + 8, "WEBP", 4) == 0)
    return webp_orientation(bytes);
  return kAsStored;
}

int jpeg_exif_orientation(const std::vector<unsigned char>& bytes) {
  return is_jpeg(bytes) ? jpeg_orientation(bytes) : kAsStored;
}

}  // namespace pastel
