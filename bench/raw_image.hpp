#pragma once
#include <memory>
#include <opencv2/core.hpp>

#include "pipeline/image.hpp"

namespace pastel::bench {

// An 8-bit BGR OpenCV image as the pipeline's input image.
inline std::shared_ptr<const RawImage> raw_image(const cv::Mat& bgr) {
  auto image = std::make_shared<RawImage>();
  image->size = {bgr.cols, bgr.rows};
  image->channels = 3;
  image->bytes_per_sample = 1;
  image->samples.assign(bgr.datastart, bgr.dataend);
  return image;
}

}  // namespace pastel::bench
