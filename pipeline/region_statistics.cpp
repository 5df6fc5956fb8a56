#include "pipeline/region_statistics.hpp"

#include <algorithm>
#include <cmath>

namespace pastel {

RegionTable region_statistics(const std::vector<std::uint32_t>& labels, std::uint32_t region_count, ImageSize size,
                              const float* rgb, const float* luma, const float* gradient,
                              const SegmentOptions& options) {
  struct Sums {
    double rgb[3] = {0, 0, 0};
    double luma = 0, gx = 0, gy = 0, g2 = 0, cos2 = 0, sin2 = 0;
    std::uint32_t textured = 0;
  };
  std::vector<Sums> sums(region_count);
  RegionTable table;
  table.regions.resize(region_count);
  for (auto& region : table.regions) region.bbox = {size.width, size.height, -1, -1};
  // A Sobel vector shorter than this (in luma units of [0,1]) carries no direction.
  constexpr double kTextureFloor = 1e-3;
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * size.width + x;
      auto& region = table.regions[labels[i]];
      auto& s = sums[labels[i]];
      region.pixels++;
      region.bbox = {std::min(region.bbox[0], x), std::min(region.bbox[1], y), std::max(region.bbox[2], x),
                     std::max(region.bbox[3], y)};
      for (int c = 0; c < 3; ++c) s.rgb[c] += rgb[4 * i + c];
      s.luma += luma[i];
      const double gx = gradient[2 * i];
      const double gy = gradient[2 * i + 1];
      s.gx += gx;
      s.gy += gy;
      s.g2 += gx * gx + gy * gy;
      const double squared = gx * gx + gy * gy;
      if (squared > kTextureFloor * kTextureFloor) {
        // The stroke runs along the edge: the unit tangent (-gy, gx) / |g| as a doubled angle,
        // (cos 2θ, sin 2θ) = ((gy² - gx²), -2 gx gy) / |g|², without the square root.
        const double inverse = 1.0 / squared;
        s.cos2 += (gy * gy - gx * gx) * inverse;
        s.sin2 += -2.0 * gx * gy * inverse;
        s.textured++;
      }
    }
  }
  const double default_angle = options.default_angle_degrees * M_PI / 180.0;
  for (std::uint32_t r = 0; r < region_count; ++r) {
    auto& region = table.regions[r];
    const auto& s = sums[r];
    const double n = std::max<std::uint32_t>(region.pixels, 1);
    for (int c = 0; c < 3; ++c) region.mean_rgb[c] = static_cast<float>(s.rgb[c] / n);
    region.mean_luma = static_cast<float>(s.luma / n);
    region.sobel_mean = {static_cast<float>(s.gx / n), static_cast<float>(s.gy / n)};
    region.sobel_variance = static_cast<float>(s.g2 / n - (s.gx * s.gx + s.gy * s.gy) / (n * n));
    double angle = default_angle;
    if (s.textured > 0) {
      const double mc = s.cos2 / s.textured;
      const double ms = s.sin2 / s.textured;
      region.spread = static_cast<float>(std::max(0.0, 1.0 - (mc * mc + ms * ms)));
      region.coherent = region.spread <= options.variation_threshold;
      if (mc * mc + ms * ms > 1e-12) angle = 0.5 * std::atan2(ms, mc);
    } else {
      region.spread = 0.0f;
      region.coherent = true;
    }
    region.direction = {static_cast<float>(std::cos(angle)), static_cast<float>(std::sin(angle))};
  }
  return table;
}

}  // namespace pastel
