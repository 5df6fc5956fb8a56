// The tool's own PNG and JPEG codecs (libpng, libjpeg) against OpenCV's, which they stand in for: on fresh
// random images of every layout they decode what cv::imdecode decodes, sample for sample, and what they
// encode cv::imdecode reads back exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "apps/codecs.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

// A random image with smooth parts (so a JPEG keeps detail) and noise.
cv::Mat random_image(Fresh& fresh, int depth, int channels) {
  const int width = fresh.integer(1, 70), height = fresh.integer(1, 50);
  cv::Mat image(height, width, CV_MAKETYPE(depth, channels));
  cv::randu(image, 0, depth == CV_16U ? 65536 : 256);
  return image;
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

std::vector<unsigned char> opencv_encoded(const std::string& extension, const cv::Mat& image,
                                          const std::vector<int>& params = {}) {
  std::vector<unsigned char> bytes;
  EXPECT_TRUE(cv::imencode(extension, image, bytes, params));
  return bytes;
}

TEST(Codecs, DecodePngsAsOpenCvDoesInEveryLayout) {
  Fresh fresh;
  for (int round = 0; round < 4; ++round) {
    for (const int depth : {CV_8U, CV_16U}) {
      for (const int channels : {1, 3, 4}) {
        const auto png = opencv_encoded(".png", random_image(fresh, depth, channels));
        for (const int flags : {static_cast<int>(cv::IMREAD_UNCHANGED), static_cast<int>(cv::IMREAD_COLOR)}) {
          const cv::Mat want = cv::imdecode(png, flags);
          EXPECT_TRUE(same(decode_image_file(png, flags), want)) << depth << " " << channels << " " << flags;
        }
      }
    }
  }
  // Cut short: nothing decoded (the caller says why).
  std::vector<unsigned char> damaged = opencv_encoded(".png", random_image(fresh, CV_8U, 3));
  damaged.resize(damaged.size() / 2);
  EXPECT_TRUE(decode_image_file(damaged, cv::IMREAD_UNCHANGED).empty());
}

// The variants OpenCV treats in its own way: gamma chunks ignored, gray with a transparent value kept gray
// (RGB with one gets alpha), the eXIf orientation applied when decoding to colour only, and a file without
// a whole IEND refused. Both decode each the same, or both refuse it.
TEST(Codecs, DecodeUnusualPngsAsOpenCvDoes) {
  Fresh fresh;
  const auto rgb = opencv_encoded(".png", random_image(fresh, CV_8U, 3));
  const auto gray = opencv_encoded(".png", random_image(fresh, CV_8U, 1));
  const std::vector<unsigned char> exif6{'M', 'M', 0, 42, 0, 0, 0, 8, 0, 1, 0x01, 0x12, 0,
                                         3,   0,   0, 0,  1, 0, 6, 0, 0, 0, 0,    0,    0};
  std::vector<unsigned char> bad_end = rgb;
  bad_end.back() ^= 0xff;
  const std::vector<std::pair<std::string, std::vector<unsigned char>>> cases{
      {"gAMA 1.0", with_png_chunk(rgb, "gAMA", {0, 1, 0x86, 0xa0})},
      {"gAMA 0.22 gray", with_png_chunk(gray, "gAMA", {0, 0, 0x55, 0xf0})},
      {"gray tRNS", with_png_chunk(gray, "tRNS", {0, static_cast<unsigned char>(fresh.integer(0, 255))})},
      {"RGB tRNS", with_png_chunk(rgb, "tRNS", {0, 10, 0, 20, 0, 30})},
      {"eXIf 6", with_png_chunk(rgb, "eXIf", exif6)},
      {"no IEND", std::vector<unsigned char>(rgb.begin(), rgb.end() - 12)},
      {"IEND CRC", bad_end}};
  for (const auto& [name, png] : cases) {
    for (const int flags : {static_cast<int>(cv::IMREAD_UNCHANGED), static_cast<int>(cv::IMREAD_COLOR)}) {
      const cv::Mat want = cv::imdecode(png, flags);
      const cv::Mat got = decode_image_file(png, flags);
      EXPECT_TRUE(want.empty() ? got.empty() : same(got, want)) << name << " flags " << flags;
    }
  }
}

TEST(Codecs, DecodeJpegsAsOpenCvDoesGrayAndColourWithTheirOrientation) {
  Fresh fresh;
  for (int round = 0; round < 4; ++round) {
    for (const int channels : {1, 3}) {
      for (const bool progressive : {false, true}) {
        cv::Mat image = random_image(fresh, CV_8U, channels);
        cv::GaussianBlur(image, image, cv::Size(5, 5), 1.5);
        const auto stored = opencv_encoded(
            ".jpg", image,
            {cv::IMWRITE_JPEG_PROGRESSIVE, progressive ? 1 : 0, cv::IMWRITE_JPEG_QUALITY, fresh.integer(30, 100)});
        // APP1 "Exif", a big-endian TIFF header with the one entry Orientation (0x0112) = 1..8.
        const auto orientation = static_cast<unsigned char>(fresh.integer(1, 8));
        const std::vector<unsigned char> exif{0xff, 0xe1, 0x00, 0x22, 'E', 'x',         'i', 'f', 0,    0,    'M', 'M',
                                              0,    42,   0,    0,    0,   8,           0,   1,   0x01, 0x12, 0,   3,
                                              0,    0,    0,    1,    0,   orientation, 0,   0,   0,    0,    0,   0};
        std::vector<unsigned char> jpeg(stored.size() + exif.size());
        std::copy(stored.begin(), stored.begin() + 2, jpeg.begin());
        std::copy(exif.begin(), exif.end(), jpeg.begin() + 2);
        std::copy(stored.begin() + 2, stored.end(), jpeg.begin() + 2 + static_cast<std::ptrdiff_t>(exif.size()));
        for (const int flags :
             {static_cast<int>(cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR), static_cast<int>(cv::IMREAD_COLOR)}) {
          const cv::Mat want = cv::imdecode(jpeg, flags);
          EXPECT_TRUE(same(decode_image_file(jpeg, flags), want))
              << channels << " " << progressive << " orientation " << int(orientation) << " flags " << flags;
        }
      }
    }
  }
}

TEST(Codecs, EncodedPngsReadBackExactly) {
  Fresh fresh;
  for (int round = 0; round < 4; ++round) {
    for (const int depth : {CV_8U, CV_16U}) {
      for (const int channels : {1, 3, 4}) {
        const cv::Mat image = random_image(fresh, depth, channels);
        std::vector<unsigned char> png;
        ASSERT_TRUE(encode_image_file(".png", image, png));
        EXPECT_TRUE(same(cv::imdecode(png, cv::IMREAD_UNCHANGED), image)) << depth << " " << channels;
      }
    }
  }
  EXPECT_TRUE(can_write_image_file(".png"));
  EXPECT_TRUE(can_write_image_file(".jpg"));  // through the OpenCV module
  EXPECT_FALSE(can_write_image_file(".gif"));
}

}  // namespace
}  // namespace pastel::test
