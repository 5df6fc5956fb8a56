#include "apps/codecs.hpp"

#include <opencv2/imgcodecs.hpp>

#include "apps/image_header.hpp"
#include "apps/jpeg_codec.hpp"
#include "apps/opencv_codecs.hpp"
#include "apps/png_codec.hpp"

namespace pastel {

cv::Mat decode_image_file(const std::vector<unsigned char>& bytes, int flags) {
  const bool color = flags == cv::IMREAD_COLOR;
  if (is_png(bytes) && (color || flags == cv::IMREAD_UNCHANGED)) {
    if (auto decoded = decode_png(bytes, color)) return *decoded;
  } else if (is_jpeg(bytes) && (color || flags == (cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR))) {
    if (auto decoded = decode_jpeg(bytes, color)) return *decoded;
  }
  return opencv_decode(bytes, flags);
}

bool encode_image_file(const std::string& extension, const cv::Mat& image, std::vector<unsigned char>& bytes) {
  if (extension == ".png" && encode_png(image, bytes)) return true;
  return opencv_encode(extension, image, bytes);
}

bool can_write_image_file(const std::string& extension) {
  return extension == ".png" || opencv_has_writer("picture" + extension);
}

}  // namespace pastel
