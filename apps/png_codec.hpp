#pragma once
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace pastel {

// PNG by libpng, as OpenCV's reader gives it (the same transforms: BGR, BGRA, gray; no gamma handling): `color`
// drops alpha, repeats gray and turns the picture as its eXIf chunk says (IMREAD_COLOR), else the channels
// come as stored, a transparency chunk of RGB or a palette and gray with alpha as BGRA (IMREAD_UNCHANGED).
// Empty when libpng finds the file damaged (IEND included); nullopt for 16-bit files, left to OpenCV.
std::optional<cv::Mat> decode_png(const std::vector<unsigned char>& bytes, bool color);

// A PNG of an 8- or 16-bit gray, BGR or BGRA image, tuned for speed as OpenCV's writer is (zlib level 1,
// run-length strategy, the Sub filter). False when libpng fails.
bool encode_png(const cv::Mat& image, std::vector<unsigned char>& bytes);

}  // namespace pastel
