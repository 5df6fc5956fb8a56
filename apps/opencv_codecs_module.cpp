// The loadable module behind apps/opencv_codecs.hpp: OpenCV's imgcodecs behind a C interface, so that only a
// process that meets an image PNG and JPEG readers cannot handle pays for loading it (Debian's build links
// GDAL and GDCM, about a hundred libraries: 80 ms of dynamic linking in every process that links it).

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <vector>

extern "C" {

// cv::imdecode with `flags`; on success the continuous pixels in a malloc'd buffer the caller frees with
// pastel_opencv_free. 0 when OpenCV cannot decode them (or throws).
__attribute__((visibility("default"))) int pastel_opencv_decode(const unsigned char* bytes, std::size_t size, int flags,
                                                                int* rows, int* cols, int* type,
                                                                unsigned char** pixels) {
  try {
    const cv::Mat mat =
        cv::imdecode(cv::Mat(1, static_cast<int>(size), CV_8U, const_cast<unsigned char*>(bytes)), flags);
    if (mat.empty()) return 0;
    const cv::Mat continuous = mat.isContinuous() ? mat : mat.clone();
    const std::size_t length = continuous.total() * continuous.elemSize();
    *pixels = static_cast<unsigned char*>(std::malloc(length));
    if (*pixels == nullptr) return 0;
    std::memcpy(*pixels, continuous.data, length);
    *rows = mat.rows;
    *cols = mat.cols;
    *type = mat.type();
    return 1;
  } catch (...) {
    return 0;
  }
}

// cv::imencode for `extension` (".jpg", say); the encoded bytes in a malloc'd buffer. 0 on failure.
__attribute__((visibility("default"))) int pastel_opencv_encode(const char* extension, int rows, int cols, int type,
                                                                const unsigned char* pixels, unsigned char** encoded,
                                                                std::size_t* size) {
  try {
    std::vector<unsigned char> bytes;
    if (!cv::imencode(extension, cv::Mat(rows, cols, type, const_cast<unsigned char*>(pixels)), bytes)) return 0;
    *encoded = static_cast<unsigned char*>(std::malloc(bytes.size()));
    if (*encoded == nullptr) return 0;
    std::memcpy(*encoded, bytes.data(), bytes.size());
    *size = bytes.size();
    return 1;
  } catch (...) {
    return 0;
  }
}

// Whether OpenCV has a writer for files named like `path`.
__attribute__((visibility("default"))) int pastel_opencv_has_writer(const char* path) {
  try {
    return cv::haveImageWriter(path) ? 1 : 0;
  } catch (...) {
    return 0;
  }
}

__attribute__((visibility("default"))) void pastel_opencv_free(void* buffer) { std::free(buffer); }

}  // extern "C"
