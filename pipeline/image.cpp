#include "pipeline/image.hpp"

#include <string>

#include "host/error.hpp"

namespace pastel {

std::shared_ptr<RawImage> stand_in_photo(ImageSize size) {
  auto photo = std::make_shared<RawImage>();
  photo->size = size;
  photo->channels = 3;
  photo->bytes_per_sample = 1;
  photo->samples.assign(size.pixels() * 3, 128);
  return photo;
}

void validate(const RawImage& image) {
  if (image.size.width <= 0 || image.size.height <= 0) throw Error("the image is empty (zero width or height)");
  if (image.channels != 1 && image.channels != 3 && image.channels != 4) {
    throw Error("unsupported channel count " + std::to_string(image.channels) + " (gray, RGB or RGBA expected)");
  }
  if (image.bytes_per_sample != 1 && image.bytes_per_sample != 2 && image.bytes_per_sample != 4) {
    throw Error("unsupported sample size (8-bit, 16-bit or float expected)");
  }
  const std::size_t expected =
      image.size.pixels() * static_cast<std::size_t>(image.channels) * static_cast<std::size_t>(image.bytes_per_sample);
  if (image.samples.size() != expected) throw Error("image sample buffer has the wrong size");
}

}  // namespace pastel
