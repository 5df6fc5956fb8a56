#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace pastel {

// OpenCV's imgcodecs for the formats the tool's own PNG and JPEG readers leave (apps/codecs.hpp), loaded
// when first needed from the module `libpastel-opencv-codecs.so` (apps/opencv_codecs_module.cpp): beside
// the library or program holding this code, in the library folder beside an installed program, or in the
// build tree that made it. Each throws pastel::Error naming the module when it cannot be found.

// cv::imdecode(bytes, flags); empty when OpenCV cannot decode them.
cv::Mat opencv_decode(const std::vector<unsigned char>& bytes, int flags);
// cv::imencode(extension, image); false when OpenCV cannot encode it.
bool opencv_encode(const std::string& extension, const cv::Mat& image, std::vector<unsigned char>& bytes);
// cv::haveImageWriter(path).
bool opencv_has_writer(const std::string& path);

}  // namespace pastel
