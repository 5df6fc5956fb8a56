#pragma once
#include <vector>

namespace pastel {

// The range weight G_σ(I_x - I_y) = exp(-(I_x - I_y)² / 2σ²) of the fast thick filter as a sum over `levels`
// Gaussians at fixed intensities i_b = b / (levels - 1):  G(I_x - I_y) ≈ Σ_b a_b(I_x) G(i_b - I_y).
// The samples are weighted once per level (G(i_b - I_y)); each pixel mixes the levels with its own
// coefficients a_b(I_x), least-squares fitted over I_y in [0, 1]: at σ 0.2 and 6 levels the worst error is
// 0.015 where linear interpolation between the two nearest levels leaves 0.12.
struct BilateralLevels {
  int levels = 0;
  int steps = 0;                    // rows of the table, at I_x = r / steps
  std::vector<float> coefficients;  // (steps + 1) x levels, row-major
};

BilateralLevels fit_bilateral_levels(double sigma, int levels, int steps = 256);

// Σ_b a_b(x) G(i_b - y), with a_b(x) linearly interpolated between table rows, as the kernel evaluates it.
double approximate_range_weight(const BilateralLevels& fit, double sigma, double x, double y);

// The fast filter's range weight may be off by this much at worst (default levels: 1.5e-2); at 3e-2 the
// brightest edges already speckle, and narrower Gaussians leave intensities between levels without weight.
constexpr double kMaxRangeWeightError = 0.02;

// The largest |approximation - G_σ(x - y)| over a 101 x 101 grid of (x, y) in [0, 1]².
double worst_range_weight_error(const BilateralLevels& fit, double sigma);

// The smallest σ (to 1%) whose fit at `levels` stays within `max_error`: narrower Gaussians fall between the
// levels, and the weight of an intensity between two of them goes to 0.
double finest_resolved_sigma(int levels, double max_error);

// The number of levels that keeps the fit's worst error near 1.5e-2 at σ: 1 / σ + 1.
int default_bilateral_levels(double sigma);

}  // namespace pastel
