#include "pipeline/bilateral_levels.hpp"

#include <algorithm>
#include <cmath>

namespace pastel {

namespace {
double gaussian(double delta, double sigma) { return std::exp(-delta * delta / (2.0 * sigma * sigma)); }
double level(int b, int levels) { return static_cast<double>(b) / (levels - 1); }

// Solves the symmetric positive definite system m a = r in place (Cholesky); m is n x n row-major.
std::vector<double> solve_spd(std::vector<double> m, std::vector<double> r, int n) {
  const auto at = [n](int i, int j) { return static_cast<std::size_t>(i * n + j); };
  for (int j = 0; j < n; ++j) {
    double d = m[at(j, j)];
    for (int k = 0; k < j; ++k) d -= m[at(j, k)] * m[at(j, k)];
    m[at(j, j)] = std::sqrt(std::max(d, 1e-300));
    for (int i = j + 1; i < n; ++i) {
      double s = m[at(i, j)];
      for (int k = 0; k < j; ++k) s -= m[at(i, k)] * m[at(j, k)];
      m[at(i, j)] = s / m[at(j, j)];
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < i; ++k) r[static_cast<std::size_t>(i)] -= m[at(i, k)] * r[static_cast<std::size_t>(k)];
    r[static_cast<std::size_t>(i)] /= m[at(i, i)];
  }
  for (int i = n - 1; i >= 0; --i) {
    for (int k = i + 1; k < n; ++k) r[static_cast<std::size_t>(i)] -= m[at(k, i)] * r[static_cast<std::size_t>(k)];
    r[static_cast<std::size_t>(i)] /= m[at(i, i)];
  }
  return r;
}
}  // namespace

BilateralLevels fit_bilateral_levels(double sigma, int levels, int steps) {
  constexpr int kSamples = 512;
  const auto n = static_cast<std::size_t>(levels);
  std::vector<double> basis((kSamples + 1) * n);
  for (int s = 0; s <= kSamples; ++s) {
    for (int b = 0; b < levels; ++b) {
      basis[static_cast<std::size_t>(s) * n + static_cast<std::size_t>(b)] =
          gaussian(level(b, levels) - static_cast<double>(s) / kSamples, sigma);
    }
  }
  std::vector<double> normal(n * n, 0.0);
  for (int s = 0; s <= kSamples; ++s) {
    const double* g = &basis[static_cast<std::size_t>(s) * n];
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) normal[i * n + j] += g[i] * g[j];
  }
  // Neighbouring Gaussians overlap: a tiny ridge keeps the system positive definite at many levels.
  double trace = 0.0;
  for (std::size_t i = 0; i < n; ++i) trace += normal[i * n + i];
  for (std::size_t i = 0; i < n; ++i) normal[i * n + i] += 1e-10 * trace;

  BilateralLevels fit{levels, steps, std::vector<float>(static_cast<std::size_t>(steps + 1) * n)};
  for (int row = 0; row <= steps; ++row) {
    const double x = static_cast<double>(row) / steps;
    std::vector<double> rhs(n, 0.0);
    for (int s = 0; s <= kSamples; ++s) {
      const double target = gaussian(x - static_cast<double>(s) / kSamples, sigma);
      for (std::size_t b = 0; b < n; ++b) rhs[b] += basis[static_cast<std::size_t>(s) * n + b] * target;
    }
    const auto a = solve_spd(normal, rhs, levels);
    for (std::size_t b = 0; b < n; ++b) fit.coefficients[static_cast<std::size_t>(row) * n + b] = static_cast<float>(a[b]);
  }
  return fit;
}

double approximate_range_weight(const BilateralLevels& fit, double sigma, double x, double y) {
  const double u = std::clamp(x, 0.0, 1.0) * fit.steps;
  const int row = std::min(static_cast<int>(u), fit.steps - 1);
  const double f = u - row;
  const auto n = static_cast<std::size_t>(fit.levels);
  double sum = 0.0;
  for (int b = 0; b < fit.levels; ++b) {
    const double a0 = fit.coefficients[static_cast<std::size_t>(row) * n + static_cast<std::size_t>(b)];
    const double a1 = fit.coefficients[static_cast<std::size_t>(row + 1) * n + static_cast<std::size_t>(b)];
    sum += (a0 + f * (a1 - a0)) * gaussian(level(b, fit.levels) - y, sigma);
  }
  return sum;
}

double worst_range_weight_error(const BilateralLevels& fit, double sigma) {
  constexpr int kGrid = 100;
  double worst = 0.0;
  for (int a = 0; a <= kGrid; ++a) {
    for (int b = 0; b <= kGrid; ++b) {
      const double x = static_cast<double>(a) / kGrid, y = static_cast<double>(b) / kGrid;
      worst = std::max(worst, std::abs(approximate_range_weight(fit, sigma, x, y) - gaussian(x - y, sigma)));
    }
  }
  return worst;
}

double finest_resolved_sigma(int levels, double max_error) {
  // The error falls as σ grows past the levels' spacing: bisect in log σ between a σ that fails and one that fits.
  double fails = 1e-3, fits = 10.0;
  while (fits / fails > 1.01) {
    const double middle = std::sqrt(fails * fits);
    (worst_range_weight_error(fit_bilateral_levels(middle, levels), middle) <= max_error ? fits : fails) = middle;
  }
  return fits;
}

int default_bilateral_levels(double sigma) {
  return std::clamp(static_cast<int>(std::ceil(1.0 / sigma)) + 1, 2, 16);
}

}  // namespace pastel
