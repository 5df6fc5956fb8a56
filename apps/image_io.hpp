#pragma once
#include <string>

#include "pipeline/image.hpp"

namespace pastel {

// Decodes any image OpenCV reads (8/16-bit or float; gray, RGB or RGBA); throws pastel::Error with a
// one-line reason for a missing, unreadable or non-image file.
RawImage load_image(const std::string& path);

// Writes an RGB or gray float image in [0,1] as 8-bit (16-bit for .tif/.tiff), through a temporary file in
// the same folder renamed into place, so the output appears whole or not at all.
void save_image(const std::string& path, const FloatImage& image);

// Throws pastel::Error when `output` cannot be written: same file as `input`, missing folder, unknown type.
void check_output_path(const std::string& output, const std::string& input);

}  // namespace pastel
