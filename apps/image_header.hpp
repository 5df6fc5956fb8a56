#pragma once
#include <optional>
#include <string>

#include "pipeline/image.hpp"

namespace pastel {

// The width and height an image file declares, read from its header alone (PNG's IHDR, a JPEG's start of
// frame, a TIFF's first directory, a BMP's info header), so a huge image is refused before anything is
// decoded or allocated. Nothing for other formats, a header that cannot be read or a file that is not a
// regular one: the decoder (or the loader's own checks) decides.
std::optional<ImageSize> read_image_size(const std::string& path);

// Whether the file starts as a JPEG does (start-of-image marker).
bool is_jpeg(const std::string& path);

}  // namespace pastel
