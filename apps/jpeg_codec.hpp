#pragma once
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

namespace pastel {

// A JPEG by libjpeg, as cv::imdecode would give it: BGR, gray as one channel unless `color`, turned as its
// EXIF orientation says. The orientation is read as EXIF lays it out, where OpenCV 4.6 has
// quirks: the "Exif" APP1 is found after other APP1 segments (XMP), a damaged tag elsewhere in IFD0 does not
// void it, a LONG value is read as one (OpenCV reads 16 bits, 0 in big-endian files), and an APP1 without the
// "Exif" signature is not EXIF. libjpeg's warnings ("Premature end of JPEG file") go to standard
// error, as with OpenCV, for the caller to judge. Empty when libjpeg finds the file damaged; nullopt for the
// colour spaces OpenCV converts itself (CMYK, YCCK).
std::optional<cv::Mat> decode_jpeg(const std::vector<unsigned char>& bytes, bool color);

}  // namespace pastel
