#pragma once
#include <array>
#include <cstdint>
#include <vector>

namespace pastel {

// One segmentation region's statistics: size, mean colour, Sobel statistics and Sun & Huang's direction rule.
struct Region {
  std::uint32_t pixels = 0;
  std::array<float, 3> mean_rgb{};
  float mean_luma = 0.0f;
  std::array<float, 2> sobel_mean{};  // mean Sobel vector V_i
  float sobel_variance = 0.0f;        // D_i / m_i of the raw Sobel vectors
  // Sun & Huang's rule on stroke directions. A Sobel vector and its negation describe the same stroke, so
  // the unit directions are averaged as doubled angles; spread = 1 - |mean|^2 is D_i/m_i of those.
  std::array<float, 2> direction{};
  float spread = 1.0f;
  bool coherent = false;  // spread under the threshold, or no texture at all
  std::array<int, 4> bbox{};  // x0, y0, x1, y1 inclusive
};

struct RegionTable {
  std::vector<Region> regions;
};

struct SegmentOptions {
  float sigma = 0.8f;
  float k = 500.0f;
  int min_size = 50;
  float key_scale = 16384.0f;       // edge weights are quantized to 1/key_scale of an 8-bit step (24-bit keys)
  float variation_threshold = 0.7f;  // Sun & Huang's T
  float default_angle_degrees = 45.0f;
  // Segment the photo reduced by this (box average; k and min_size scaled to the reduced pixel count) and
  // carry the labels back to full size by nearest pixel: a quarter of the work at 2. 1: full size.
  int reduction = 1;
};

// Labels from edges sorted by (key, edge id): Felzenszwalb-Huttenlocher with the strict `<` of scikit-image,
// then the min_size pass over the same order; labels are compact, numbered in raster order of first pixel.
std::vector<std::uint32_t> felzenszwalb_from_sorted_edges(const std::vector<std::uint32_t>& keys,
                                                          const std::vector<std::uint32_t>& edge_ids, int width,
                                                          int height, const SegmentOptions& options,
                                                          std::uint32_t* region_count);

}  // namespace pastel
