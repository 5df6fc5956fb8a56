#include "apps/codecs.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "apps/jpeg_codec.hpp"
#include "apps/opencv_codecs.hpp"
#include "apps/png_codec.hpp"

namespace pastel {

namespace {

bool is_png(const std::vector<unsigned char>& bytes) {
  static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  return bytes.size() >= 8 && std::memcmp(bytes.data(), signature, 8) == 0;
}

bool is_jpeg_file(const std::vector<unsigned char>& bytes) {
  return bytes.size() >= 3 && bytes[0] == 0xff && bytes[1] == 0xd8 && bytes[2] == 0xff;
}

bool names_png(const std::string& path) {
  auto extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension == ".png";
}

}  // namespace

cv::Mat decode_image_file(const std::vector<unsigned char>& bytes, int flags) {
  const bool color = flags == cv::IMREAD_COLOR;
  if (is_png(bytes) && (color || flags == cv::IMREAD_UNCHANGED)) {
    if (auto decoded = decode_png(bytes, color)) return *decoded;
  } else if (is_jpeg_file(bytes) && (color || flags == (cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR))) {
    if (auto decoded = decode_jpeg(bytes, color, true)) return *decoded;
  }
  return opencv_decode(bytes, flags);
}

bool encode_image_file(const std::string& extension, const cv::Mat& image, std::vector<unsigned char>& bytes) {
  if (extension == ".png" && encode_png(image, bytes)) return true;
  return opencv_encode(extension, image, bytes);
}

bool can_write_image_file(const std::string& path) { return names_png(path) || opencv_has_writer(path); }

}  // namespace pastel
