#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "pipeline/image.hpp"

namespace pastel {

// The width and height an image declares, read from its header alone, so a huge image is refused before
// anything is decoded or allocated. It knows every format this tool decodes: PNG (IHDR), JPEG (start of
// frame), TIFF (first directory), BMP, WebP (VP8, VP8L, VP8X), the PNM family (PBM, PGM, PPM, PAM, PFM),
// JPEG 2000 (the codestream's SIZ, bare or in JP2), Sun raster and Radiance HDR. Nothing for anything else, for a
// header that cannot be read, or for a file that is not a regular one.
std::optional<ImageSize> read_image_size(const std::string& path);
std::optional<ImageSize> declared_image_size(const std::vector<unsigned char>& bytes);

// The formats read_image_size knows, for messages.
constexpr const char* kReadableFormats = "PNG, JPEG, TIFF, BMP, WebP, PNM/PAM/PFM, JPEG 2000, Sun raster, Radiance HDR";

// Whether the bytes start as a PNG does (its signature), a JPEG (start-of-image marker), or a TIFF (either
// byte order).
bool is_png(const std::vector<unsigned char>& bytes);
bool is_jpeg(const std::vector<unsigned char>& bytes);
bool is_tiff(const std::vector<unsigned char>& bytes);
// Whether a JPEG's segments and entropy-coded scans run to its end-of-image marker: libjpeg decodes a file
// cut short from memory without a word, filling the rest with grey.
bool jpeg_reaches_its_end(const std::vector<unsigned char>& bytes);

}  // namespace pastel
