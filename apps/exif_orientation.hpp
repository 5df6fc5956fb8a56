#pragma once
#include <vector>

#include <opencv2/core.hpp>

namespace pastel {

// The EXIF orientation (1 to 8; 1, as stored, when there is none or it cannot be read) of a PNG (its eXIf
// chunk) or a WebP (its EXIF chunk): OpenCV turns JPEGs and TIFFs as theirs say, but decodes these as
// stored, so a portrait photo saved as PNG or WebP by a phone or an editor would render on its side.
int png_or_webp_exif_orientation(const std::vector<unsigned char>& bytes);

// The EXIF orientation of a JPEG (its APP1 "Exif" segment), as OpenCV's JPEG reader applies it.
int jpeg_exif_orientation(const std::vector<unsigned char>& bytes);

// Turns a picture stored as orientation `orientation` (EXIF's and TIFF's numbering) into the way it is seen.
void apply_exif_orientation(cv::Mat& mat, int orientation);

}  // namespace pastel
