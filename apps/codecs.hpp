#pragma once
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace pastel {

// Image files in and out, as OpenCV's imdecode, imencode and haveImageWriter do them, with `flags` as
// theirs (cv::IMREAD_*). PNG and JPEG, nearly every photo and every picture the tool writes by default, go
// through libpng and libjpeg here; the rest (and the PNG and JPEG variants those readers leave to OpenCV)
// through OpenCV's imgcodecs, loaded only then (apps/opencv_codecs.hpp), so an ordinary run never loads it.

// Empty when the bytes cannot be decoded.
cv::Mat decode_image_file(const std::vector<unsigned char>& bytes, int flags);
// False when the image cannot be encoded as `extension` (".png").
bool encode_image_file(const std::string& extension, const cv::Mat& image, std::vector<unsigned char>& bytes);
// Whether files of `extension` (".png") can be written.
bool can_write_image_file(const std::string& extension);

}  // namespace pastel
