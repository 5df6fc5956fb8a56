#pragma once
#include <cstdint>
#include <vector>

#include "pipeline/image.hpp"

namespace pastel {

// Each region's description for merging: its pixel count and the mean of a feature vector over its pixels.
struct RegionDescriptor {
  double pixels = 0.0;
  std::vector<double> mean;
};

// A region smaller than this share of the picture is cheaper to merge in proportion to its size.
constexpr double kSmallRegionShare = 0.01;

// Merges 4-adjacent regions of a label map, the pair of least cost first, until `target` regions remain or
// no two regions touch. The cost is the squared distance of their means, times min(1, n / n_small) for the
// smaller one's n pixels: specks go first, and past n_small two regions merge only for being alike (a size
// weight all the way up, as Ward's, would rather merge two large different regions than keep a small
// distinct one, such as an eye, apart). Every merged region is connected. Returns, per input region, its merged region,
// numbered 0.. in raster order of first pixel (a region with no pixel maps to 0); ties are broken by region ids, so the
// result is deterministic.
std::vector<std::uint32_t> merge_regions(const std::vector<std::uint32_t>& labels, ImageSize size,
                                         std::vector<RegionDescriptor> regions, std::uint32_t target,
                                         std::uint32_t* merged_count);

}  // namespace pastel
