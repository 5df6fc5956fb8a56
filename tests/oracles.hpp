#pragma once
// Plain C++ references for every kernel: written for clarity, in double precision where it helps, and
// sharing no code with the kernels they check (only the seeded generator, which defines the randomness).
#include <array>
#include <cstdint>
#include <vector>

#include "pipeline/bilateral_levels.hpp"
#include "pipeline/image.hpp"

namespace pastel::oracle {

using Vec2 = std::array<double, 2>;

// Decoding: samples in BGR(A) order, `max` the sample range; RGBA out (alpha composited on paper), luma.
void decode(const std::vector<double>& samples, int channels, double max, ImageSize size,
            const std::array<double, 3>& paper, std::vector<double>& rgba, std::vector<double>& luma);

// scipy-style Gaussian (radius int(4σ + 0.5), "reflect" border) of an image with `channels` interleaved.
std::vector<double> gaussian_blur(const std::vector<double>& image, ImageSize size, int channels, double sigma);

// Sobel with replicated border: (gx, gy) interleaved.
std::vector<double> sobel(const std::vector<double>& luma, ImageSize size);

// Kang et al.'s ETF from the gradient: t0 ⟂ g normalized, ĝ = |g| / max |g|, `iterations` of the disk filter.
std::vector<Vec2> edge_tangent_flow(const std::vector<double>& gradient, ImageSize size, int radius, int iterations,
                                    double eta);

// Felzenszwalb-Huttenlocher, sequential, from a blurred RGBA float image in [0,1] (the device's blur, so
// the partition can be compared exactly): 8-connected edges keyed by round(255 · key_scale · |Δrgb|),
// std::stable_sort by key, strict `<` merges, min-size pass, labels in raster order of first pixel.
struct Segmentation {
  std::vector<std::uint32_t> keys;      // per edge 4p + d, 0xffffff for edges leaving the image
  std::vector<std::uint32_t> order;     // edge ids sorted
  std::vector<std::uint32_t> labels;
  std::uint32_t regions = 0;
};
Segmentation felzenszwalb(const std::vector<float>& blurred_rgba, ImageSize size, double k, int min_size,
                          double key_scale);

// Same partition up to renaming.
bool same_partition(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b);

// Area of the unit pixel [px, px+1] x [py, py+1] inside the rectangle centred at c, axis angle `angle`,
// half length hl, half width hw: the pixel clipped by the rectangle's four sides.
double pixel_rectangle_overlap(int px, int py, Vec2 c, double angle, double hl, double hw);
// Area of that pixel inside the slab |normal . (p - c)| <= half_width (normal a unit vector).
double pixel_slab_overlap(int px, int py, Vec2 c, Vec2 normal, double half_width);
// The bold noise's coverage of that pixel by that rectangle: the product of the pixel's areas inside the
// rectangle's two slabs, along (|u| <= hl) and across (|v| <= hw), each exact.
double pixel_dart_coverage(int px, int py, Vec2 c, double angle, double hl, double hw);

// The exact thick filter with nearest sampling, in double: planes of premultiplied (dc, d) float4 noise.
struct StrokeRow {
  int along, across;
  double spread_radians;
};
std::vector<double> thick_filter(const std::vector<float>& noise, int planes, const std::vector<float>& luma,
                                 const std::vector<float>& direction, ImageSize size, const StrokeRow& row,
                                 double angle_step, double angle_sigma_ratio, double intensity_sigma);

// The fast thick filter's own algorithm, sum by sum in double (no running sums): per direction k of
// `orientations`, the parallelogram of digital-line steps (fixed-point slope, as the kernel rounds it) over
// an axis-parallel cross extent, the least-squares level coefficients of `levels`, the pixel's angular
// samples split between neighbouring directions, count-scaled to the exact box.
std::vector<double> fast_thick_filter(const std::vector<float>& noise, int planes, const std::vector<float>& luma,
                                      const std::vector<float>& direction, ImageSize size, const StrokeRow& row,
                                      double angle_step, double angle_sigma_ratio, double intensity_sigma,
                                      int orientations, const BilateralLevels& levels);

}  // namespace pastel::oracle

namespace pastel::oracle {

// Line integral convolution as Cabral & Leedom: box average over the streamline traced `steps` steps of
// `step` each way, bilinear noise, sign-aligned bilinear field, stopping at the border or a vanishing field.
// With `labels` (sharp boundaries), also where the bilinear indicator of the pixel's own region falls under
// one half, the noise averaged over the region's own corners.
std::vector<double> line_integral_convolution(const std::vector<float>& noise, const std::vector<float>& field,
                                              ImageSize size, int steps, double step,
                                              const std::vector<std::uint32_t>* labels = nullptr);

}  // namespace pastel::oracle
