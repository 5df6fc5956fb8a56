#pragma once
#include <string>
#include <vector>

#include "pipeline/image.hpp"

namespace pastel {

// Decodes any image OpenCV reads (8/16-bit or float; gray, RGB or RGBA); throws pastel::Error with a
// one-line reason for a missing, unreadable or non-image file.
RawImage load_image(const std::string& path);

// Encodes an RGB or gray float image in [0,1] for `path`'s type: 8-bit, 16-bit for .tif/.tiff (any case).
std::vector<unsigned char> encode_image(const std::string& path, const FloatImage& image);

// ".png" for "A.PNG": the extension with its dot, in lower case.
std::string lowercase_extension(const std::string& path);

// Throws pastel::Error when OpenCV has no writer for `output`'s extension.
void check_image_type(const std::string& output);

}  // namespace pastel
