// Image sizes read from headers alone, as the decoder would find them, for every format the reader knows;
// nothing for what it cannot read.
#include <filesystem>
#include <fstream>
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
  for (const char* extension : {".png", ".jpg", ".tif", ".bmp"}) {
    for (int trial = 0; trial < 3; ++trial) {
      const int width = fresh.integer(1, 700), height = fresh.integer(1, 500);
      const auto file = (folder / (std::string("image") + extension)).string();
      ASSERT_TRUE(cv::imwrite(file, cv::Mat(height, width, trial == 0 ? CV_8UC1 : CV_8UC3, cv::Scalar::all(90))));
      const auto size = read_image_size(file);
      ASSERT_TRUE(size.has_value()) << extension;
      EXPECT_EQ(size->width, width) << extension;
      EXPECT_EQ(size->height, height) << extension;
      // Cut short before its size: nothing, and the decoder decides.
      fs::resize_file(file, 10);
      EXPECT_FALSE(read_image_size(file).has_value()) << extension;
    }
  }
  std::ofstream(folder / "text.png") << "not an image at all, just some words";
  EXPECT_FALSE(read_image_size((folder / "text.png").string()).has_value());
  EXPECT_FALSE(read_image_size((folder / "missing.png").string()).has_value());
  fs::remove_all(folder);
}

}  // namespace
}  // namespace pastel::test
