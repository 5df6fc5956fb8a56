#pragma once
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace pastel {

// PNG by libpng, in OpenCV's layout (BGR, BGRA, gray), as cv::imdecode would give it: `color` drops alpha
// and repeats gray (IMREAD_COLOR), else the channels come as stored, gray with alpha or a palette with
// transparency as BGRA (IMREAD_UNCHANGED). Empty when libpng finds the file damaged; nullopt for 16-bit
// files, whose samples libpng's simple reader would take as linear light (OpenCV keeps them as stored).
std::optional<cv::Mat> decode_png(const std::vector<unsigned char>& bytes, bool color);

// A PNG of an 8- or 16-bit gray, BGR or BGRA image, tuned for speed as OpenCV's writer is (zlib level 1,
// run-length strategy, the Sub filter). False when libpng fails.
bool encode_png(const cv::Mat& image, std::vector<unsigned char>& bytes);

}  // namespace pastel
