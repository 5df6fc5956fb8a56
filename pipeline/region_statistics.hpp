#pragma once
#include <cstdint>
#include <vector>

#include "pipeline/image.hpp"
#include "pipeline/regions.hpp"

namespace pastel {

// Per-region counts, means, Sobel statistics, directions and bounding boxes. rgb is RGBA float per pixel,
// gradient (gx, gy) per pixel.
RegionTable region_statistics(const std::vector<std::uint32_t>& labels, std::uint32_t region_count, ImageSize size,
                              const float* rgb, const float* luma, const float* gradient,
                              const SegmentOptions& options);

}  // namespace pastel
