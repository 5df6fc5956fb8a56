#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "pipeline/image.hpp"

namespace pastel {

// Decodes an image of a format read_image_size knows (8/16-bit or float; gray, RGB or RGBA), after its header
// declared a size of at most `max_pixels`; throws pastel::Error with a one-line reason naming `name` for
// anything else: another format, a damaged file, NaN samples, a decoded size other than the declared one.
RawImage decode_image(const std::vector<unsigned char>& bytes, const std::string& name, std::size_t max_pixels);
// The same for a file, refused first if missing, not a regular file or unreadable.
RawImage load_image(const std::string& path, std::size_t max_pixels);

// Encodes an RGB or gray float image in [0,1] for `path`'s type: 8-bit, 16-bit for .tif/.tiff (any case).
std::vector<unsigned char> encode_image(const std::string& path, const FloatImage& image);

// ".png" for "A.PNG": the extension with its dot, in lower case.
std::string lowercase_extension(const std::string& path);

// Throws pastel::Error when OpenCV has no writer for `output`'s extension.
void check_image_type(const std::string& output);

}  // namespace pastel
