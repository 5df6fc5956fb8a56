#pragma once
#include <vector>

#include <opencv2/core.hpp>

namespace pastel {

// Every TIFF is read by libtiff from memory, not by OpenCV's decoder, which refuses many sample layouts (32-bit
// unsigned, 16- and 64-bit float, 3- or 4-channel 32-bit integer) and sizes its strip buffer from a hostile
// RowsPerStrip (a 130-byte file asked for 2 GB). Gray and RGB samples of 8 to 64 bits, integer or float, in
// strips or tiles, either planar layout, any compression libtiff decodes, come as 1, 3 or 4 float channels
// in OpenCV's order (BGR, BGRA; gray and alpha as BGRA), integers over their type's positive range; other
// photometric kinds (palette, bilevel, min-is-white, YCbCr, CMYK) as libtiff renders them to 8-bit. Turned as
// the orientation tag says. Empty when libtiff cannot read it.
cv::Mat decode_tiff(const std::vector<unsigned char>& bytes);

}  // namespace pastel
