#include "apps/png_codec.hpp"

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <opencv2/imgproc.hpp>

namespace pastel {

std::optional<cv::Mat> decode_png(const std::vector<unsigned char>& bytes, bool color) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) return cv::Mat();
  if (image.format & PNG_FORMAT_FLAG_LINEAR) {
    png_image_free(&image);
    return std::nullopt;
  }
  const bool alpha = (image.format & PNG_FORMAT_FLAG_ALPHA) != 0;
  int channels = 1;
  if (alpha) {
    image.format = PNG_FORMAT_BGRA, channels = 4;
  } else if (color || (image.format & PNG_FORMAT_FLAG_COLOR)) {
    image.format = PNG_FORMAT_BGR, channels = 3;
  } else {
    image.format = PNG_FORMAT_GRAY;
  }
  cv::Mat mat(static_cast<int>(image.height), static_cast<int>(image.width), CV_8UC(channels));
  if (!png_image_finish_read(&image, nullptr, mat.data, 0, nullptr)) {
    png_image_free(&image);
    return cv::Mat();
  }
  if (color && alpha) cv::cvtColor(mat, mat, cv::COLOR_BGRA2BGR);
  return mat;
}

namespace {

struct Sink {
  std::vector<unsigned char>* bytes;
  bool failed = false;  // out of memory: an exception must not unwind through libpng
};

void append(png_structp png, png_bytep data, png_size_t length) {
  auto* sink = static_cast<Sink*>(png_get_io_ptr(png));
  if (sink->failed) return;
  try {
    sink->bytes->insert(sink->bytes->end(), data, data + length);
  } catch (...) {
    sink->failed = true;
  }
}

void no_flush(png_structp) {}

// libpng reports a failure by longjmp to here: nothing in this frame has a destructor to skip.
bool write_rows(png_structp png, png_infop info, const cv::Mat& image, png_bytepp rows, Sink* sink) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, sink, append, no_flush);
  const int channels = image.channels();
  const int type = channels == 1 ? PNG_COLOR_TYPE_GRAY : channels == 3 ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_RGB_ALPHA;
  const int depth = image.depth() == CV_16U ? 16 : 8;
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.cols), static_cast<png_uint_32>(image.rows), depth, type,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_level(png, Z_BEST_SPEED);
  png_set_compression_strategy(png, Z_RLE);
  png_set_rows(png, info, rows);
  int transforms = channels >= 3 ? PNG_TRANSFORM_BGR : PNG_TRANSFORM_IDENTITY;
  if (depth == 16) transforms |= PNG_TRANSFORM_SWAP_ENDIAN;  // cv::Mat holds host (little-endian) order
  png_write_png(png, info, transforms, nullptr);
  return true;
}

}  // namespace

bool encode_png(const cv::Mat& image, std::vector<unsigned char>& bytes) {
  const int channels = image.channels();
  if (image.empty() || (image.depth() != CV_8U && image.depth() != CV_16U) ||
      (channels != 1 && channels != 3 && channels != 4)) {
    return false;
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.rows));
  for (int y = 0; y < image.rows; ++y) rows[static_cast<std::size_t>(y)] = const_cast<png_bytep>(image.ptr(y));
  bytes.clear();
  Sink sink{&bytes};
  const bool written = info != nullptr && write_rows(png, info, image, rows.data(), &sink);
  png_destroy_write_struct(&png, info ? &info : nullptr);
  return written && !sink.failed;
}

}  // namespace pastel
