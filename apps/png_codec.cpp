#include "apps/png_codec.hpp"

#include <png.h>
#include <zlib.h>

#include <csetjmp>
#include <cstring>
#include <opencv2/imgproc.hpp>

#include "apps/exif_orientation.hpp"

namespace pastel {

namespace {

struct Source {
  const std::vector<unsigned char>* bytes;
  std::size_t at = 0;
};

void read_from_memory(png_structp png, png_bytep data, png_size_t length) {
  auto* source = static_cast<Source*>(png_get_io_ptr(png));
  if (length > source->bytes->size() - source->at) png_error(png, "Read Error");
  std::memcpy(data, source->bytes->data() + source->at, length);
  source->at += length;
}

enum class Outcome { Decoded, Damaged, Sixteen };

// OpenCV's PngDecoder, step for step: the channels it gives a file (3 for RGB and a palette, 4 with a
// transparency chunk or an alpha channel, gray alone as 1), the same libpng transforms, no gamma handling,
// and the file read through IEND. libpng reports a failure by longjmp to here: nothing in this frame has a
// destructor to skip (`mat` and `rows` are the caller's).
Outcome read_png(png_structp png, png_infop info, Source* source, bool color, cv::Mat* mat,
                 std::vector<png_bytep>* rows) {
  if (setjmp(png_jmpbuf(png))) return Outcome::Damaged;
  png_set_read_fn(png, source, read_from_memory);
  png_read_info(png, info);
  png_uint_32 width = 0, height = 0;
  int depth = 0, type = 0;
  png_get_IHDR(png, info, &width, &height, &depth, &type, nullptr, nullptr, nullptr);
  if (depth == 16) return Outcome::Sixteen;
  const bool transparency = png_get_valid(png, info, PNG_INFO_tRNS) != 0;
  int channels = 1;
  if (color) {
    channels = 3;
  } else if (type == PNG_COLOR_TYPE_RGB || type == PNG_COLOR_TYPE_PALETTE) {
    channels = transparency ? 4 : 3;
  } else if (type == PNG_COLOR_TYPE_GRAY_ALPHA || type == PNG_COLOR_TYPE_RGB_ALPHA) {
    channels = 4;
  }
  if (channels < 4) {
    png_set_strip_alpha(png);
  } else if (transparency) {
    png_set_tRNS_to_alpha(png);
  }
  if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if ((type & PNG_COLOR_MASK_COLOR) == 0 && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (channels > 1) {
    if (type & PNG_COLOR_MASK_COLOR) {
      png_set_bgr(png);
    } else {
      png_set_gray_to_rgb(png);
    }
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (png_get_rowbytes(png, info) != static_cast<png_size_t>(width) * static_cast<png_size_t>(channels)) {
    return Outcome::Damaged;
  }
  *mat = cv::Mat(static_cast<int>(height), static_cast<int>(width), CV_8UC(channels));
  rows->resize(height);
  for (png_uint_32 y = 0; y < height; ++y) (*rows)[y] = mat->ptr(static_cast<int>(y));
  png_read_image(png, rows->data());
  png_read_end(png, nullptr);
  return Outcome::Decoded;
}

}  // namespace

std::optional<cv::Mat> decode_png(const std::vector<unsigned char>& bytes, bool color) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return cv::Mat();
  png_infop info = png_create_info_struct(png);
  Source source{&bytes};
  cv::Mat mat;
  std::vector<png_bytep> rows;
  Outcome outcome = Outcome::Damaged;
  try {
    if (info != nullptr) outcome = read_png(png, info, &source, color, &mat, &rows);
  } catch (...) {
    png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
    throw;
  }
  png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
  if (outcome == Outcome::Sixteen) return std::nullopt;
  if (outcome == Outcome::Damaged) return cv::Mat();
  // OpenCV turns a PNG as its eXIf chunk says when it decodes to colour (IMREAD_COLOR), not as stored.
  if (color) apply_exif_orientation(mat, png_or_webp_exif_orientation(bytes));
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
