#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace pastel {

struct ImageSize {
  int width = 0;
  int height = 0;
  std::size_t pixels() const { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
};

// An image as decoded from a file: interleaved samples in OpenCV's BGR(A) order, 1, 3 or 4 channels of
// 8-bit, 16-bit or 32-bit float samples. The load stage turns it into float RGB on the device.
struct RawImage {
  ImageSize size;
  int channels = 0;
  int bytes_per_sample = 0;  // 1: uint8, 2: uint16, 4: float
  std::vector<unsigned char> samples;
};

// Interleaved float samples, what stages produce and tests compare.
struct FloatImage {
  ImageSize size;
  int channels = 0;
  std::vector<float> data;

  FloatImage() = default;
  FloatImage(ImageSize s, int c) : size(s), channels(c), data(s.pixels() * static_cast<std::size_t>(c), 0.0f) {}
  float& at(int x, int y, int c = 0) { return data[(static_cast<std::size_t>(y) * size.width + x) * channels + c]; }
  float at(int x, int y, int c = 0) const {
    return data[(static_cast<std::size_t>(y) * size.width + x) * channels + c];
  }
};

// A mid-grey 8-bit RGB photo of `size`: what a graph is built on to list its stages before the photo is read.
std::shared_ptr<RawImage> stand_in_photo(ImageSize size);

// Throws pastel::Error when the image cannot be rendered (empty, odd channel count or sample size).
void validate(const RawImage& image);

}  // namespace pastel
