// Image sizes read from headers alone, as the decoder would find them, for every format the reader knows;
// nothing for what it cannot read.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>
#include <opencv2/imgcodecs.hpp>

#include "apps/image_header.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

namespace fs = std::filesystem;

TEST(ImageHeader, ReadsTheSizeEachFormatDeclares) {
  Fresh fresh;
  const fs::path folder = fs::temp_directory_path() / ("pastel-header-" + std::to_string(fresh.seed()));
  fs::create_directories(folder);
  // Every format this OpenCV writes, as its encoder lays it out (PBM, PGM, PPM, PAM: the PNM family).
  for (const char* extension : {".png", ".jpg", ".tif", ".bmp", ".webp", ".pbm", ".pgm", ".ppm", ".pam", ".pfm", ".jp2",
                                ".ras", ".hdr"}) {
    const bool floating = std::string(extension) == ".pfm" || std::string(extension) == ".hdr";
    for (int trial = 0; trial < 3; ++trial) {
      const std::string type = extension;
      const int least = type == ".jp2" ? 33 : 1;  // OpenJPEG's default five resolutions need 32 pixels
      const int width = fresh.integer(least, 700), height = fresh.integer(least, 500);
      const auto file = (folder / (std::string("image") + extension)).string();
      const bool gray_only = type == ".pbm" || type == ".pgm", colour_only = type == ".ppm" || type == ".hdr";
      const int channels = gray_only || (trial == 0 && !colour_only) ? 1 : 3;
      const cv::Mat image(height, width, CV_MAKETYPE(floating ? CV_32F : CV_8U, channels), cv::Scalar::all(floating ? 0.4 : 90));
      ASSERT_TRUE(cv::imwrite(file, image)) << extension;
      const auto size = read_image_size(file);
      ASSERT_TRUE(size.has_value()) << extension;
      EXPECT_EQ(size->width, width) << extension;
      EXPECT_EQ(size->height, height) << extension;
      std::ifstream in(file, std::ios::binary);
      const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      const auto from_memory = declared_image_size(bytes);
      ASSERT_TRUE(from_memory.has_value()) << extension;
      EXPECT_EQ(from_memory->width, width) << extension;
      EXPECT_EQ(from_memory->height, height) << extension;
      // Cut short before its size: nothing, and the loader refuses it.
      fs::resize_file(file, 4);
      EXPECT_FALSE(read_image_size(file).has_value()) << extension;
      EXPECT_FALSE(declared_image_size({bytes.begin(), bytes.begin() + 4}).has_value()) << extension;
    }
  }
  std::ofstream(folder / "text.png") << "not an image at all, just some words";
  EXPECT_FALSE(read_image_size((folder / "text.png").string()).has_value());
  EXPECT_FALSE(read_image_size((folder / "missing.png").string()).has_value());
  fs::remove_all(folder);
}

// The hand-written headers OpenCV's encoders never produce: comments in a PNM header, X-first Radiance
// resolution, a bare JPEG 2000 codestream with an image offset, lossless and extended WebP.
TEST(ImageHeader, ReadsTheLessCommonLayoutsOfEachHeader) {
  const auto bytes = [](const std::string& text) { return std::vector<unsigned char>(text.begin(), text.end()); };
  const auto expect_size = [](const std::vector<unsigned char>& data, int width, int height) {
    const auto size = declared_image_size(data);
    ASSERT_TRUE(size.has_value());
    EXPECT_EQ(size->width, width);
    EXPECT_EQ(size->height, height);
  };
  expect_size(bytes("P6\n# a comment\n 640 # another\n480\n255\n"), 640, 480);
  // A comment glued to a number is read differently by OpenCV's decoder (a 25-byte map it sized at 2 GB):
  // refused, where the same comment after a space is read.
  EXPECT_FALSE(declared_image_size(bytes("P4\n1146#666081\n4\n")).has_value());
  EXPECT_FALSE(declared_image_size(bytes("P5\n16\n4#c\n255\n")).has_value());
  expect_size(bytes("P5\n16 #c\n4\n255\n"), 16, 4);
  expect_size(bytes("P7\nWIDTH 31\nHEIGHT 17\nDEPTH 3\nMAXVAL 255\nENDHDR\n"), 31, 17);
  expect_size(bytes("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n+X 300 -Y 200\n"), 300, 200);
  expect_size(bytes("#?RGBE\n\n-Y 20 +X 10\n"), 10, 20);
  std::vector<unsigned char> codestream{0xff, 0x4f, 0xff, 0x51, 0, 41, 0, 0};
  for (const std::uint32_t v : {1000u, 800u, 10u, 20u})
    for (int shift = 24; shift >= 0; shift -= 8) codestream.push_back(static_cast<unsigned char>(v >> shift));
  expect_size(codestream, 990, 780);
  // VP8L: signature 0x2f, then 14 bits of width - 1 and 14 of height - 1.
  const std::uint32_t bits = (300 - 1) | ((200 - 1) << 14);
  const std::string four_zeros(4, '\0');
  auto lossless = bytes("RIFF" + four_zeros + "WEBPVP8L" + four_zeros);
  lossless.push_back(0x2f);
  for (int shift = 0; shift < 32; shift += 8) lossless.push_back(static_cast<unsigned char>(bits >> shift));
  lossless.resize(30, 0);
  expect_size(lossless, 300, 200);
  auto extended = bytes("RIFF" + four_zeros + "WEBPVP8X" + four_zeros + four_zeros);
  for (const std::uint32_t v : {4999u, 2999u})
    for (int shift = 0; shift < 24; shift += 8) extended.push_back(static_cast<unsigned char>(v >> shift));
  expect_size(extended, 5000, 3000);
  // A TIFF directory naming the width twice: the first counts, as libtiff reads it (the fuzzer's first
  // finding in the region map: the last one declared 5 wide where the decoder allocated 60424).
  std::vector<unsigned char> tiff{'I', 'I', 42, 0, 8, 0, 0, 0, 3, 0};
  for (const auto& [tag, value] : std::vector<std::pair<int, int>>{{256, 40}, {256, 5}, {257, 30}}) {
    const unsigned char entry[12] = {static_cast<unsigned char>(tag & 0xff), static_cast<unsigned char>(tag >> 8), 3, 0, 1, 0, 0, 0,
                                     static_cast<unsigned char>(value), 0, 0, 0};
    tiff.insert(tiff.end(), entry, entry + 12);
  }
  expect_size(tiff, 40, 30);
  tiff[8 + 2 + 2] = 5;  // the first width as a RATIONAL: not a size libtiff takes
  EXPECT_FALSE(declared_image_size(tiff).has_value());
  // OS/2's bitmap header: 16-bit sizes.
  std::vector<unsigned char> os2{'B', 'M', 0, 0, 0, 0, 0, 0, 0, 0, 26, 0, 0, 0, 12, 0, 0, 0, 0x2c, 0x01, 0xc8, 0, 1, 0, 24, 0};
  expect_size(os2, 300, 200);
  EXPECT_FALSE(declared_image_size(bytes("P6\n640")).has_value());
  EXPECT_FALSE(declared_image_size(bytes("#?RADIANCE\n\n+Z 3 -Y 2\n")).has_value());
  EXPECT_FALSE(declared_image_size(bytes("GIF89a\x10\0\x10\0")).has_value()) << "a format the tool does not read";
}

}  // namespace
}  // namespace pastel::test
