#include "apps/jpeg_codec.hpp"

#include <jpeglib.h>

#include <csetjmp>
#include <cstdio>

#include "apps/exif_orientation.hpp"

namespace pastel {

namespace {

struct ErrorJump {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
};

[[noreturn]] void jump_back(j_common_ptr info) { std::longjmp(reinterpret_cast<ErrorJump*>(info->err)->jump, 1); }

enum class Outcome { Decoded, Damaged, Unsupported };

// libjpeg reports a fatal error by longjmp to here: nothing in this frame has a destructor to skip (`mat` is
// the caller's).
Outcome decompress(jpeg_decompress_struct* info, ErrorJump* error, const std::vector<unsigned char>& bytes, bool color,
                   cv::Mat* mat) {
  if (setjmp(error->jump)) return Outcome::Damaged;
  jpeg_create_decompress(info);
  jpeg_mem_src(info, bytes.data(), static_cast<unsigned long>(bytes.size()));
  if (jpeg_read_header(info, TRUE) != JPEG_HEADER_OK) return Outcome::Damaged;
  const J_COLOR_SPACE space = info->jpeg_color_space;
  if (space != JCS_GRAYSCALE && space != JCS_YCbCr && space != JCS_RGB) return Outcome::Unsupported;
  const bool one_channel = space == JCS_GRAYSCALE && !color;
  info->out_color_space = one_channel ? JCS_GRAYSCALE : JCS_EXT_BGR;
  jpeg_start_decompress(info);
  *mat = cv::Mat(static_cast<int>(info->output_height), static_cast<int>(info->output_width),
                 one_channel ? CV_8UC1 : CV_8UC3);
  while (info->output_scanline < info->output_height) {
    JSAMPROW row = mat->ptr(static_cast<int>(info->output_scanline));
    jpeg_read_scanlines(info, &row, 1);
  }
  jpeg_finish_decompress(info);
  return Outcome::Decoded;
}

}  // namespace

std::optional<cv::Mat> decode_jpeg(const std::vector<unsigned char>& bytes, bool color) {
  jpeg_decompress_struct info{};
  ErrorJump error{};
  info.err = jpeg_std_error(&error.manager);
  error.manager.error_exit = jump_back;
  cv::Mat mat;
  Outcome outcome = Outcome::Damaged;
  try {
    outcome = decompress(&info, &error, bytes, color, &mat);
  } catch (...) {
    jpeg_destroy_decompress(&info);
    throw;
  }
  jpeg_destroy_decompress(&info);
  if (outcome == Outcome::Unsupported) return std::nullopt;
  if (outcome == Outcome::Damaged) return cv::Mat();
  apply_exif_orientation(mat, jpeg_exif_orientation(bytes));
  return mat;
}

}  // namespace pastel
