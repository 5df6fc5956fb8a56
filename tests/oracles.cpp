#include "tests/oracles.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace pastel::oracle {

void decode(const std::vector<double>& samples, int channels, double max, ImageSize size,
            const std::array<double, 3>& paper, std::vector<double>& rgba, std::vector<double>& luma) {
  rgba.assign(4 * size.pixels(), 1.0);
  luma.assign(size.pixels(), 0.0);
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    const double* p = &samples[i * channels];
    double rgb[3];
    if (channels == 1) {
      rgb[0] = rgb[1] = rgb[2] = p[0] / max;
    } else {
      rgb[0] = p[2] / max;
      rgb[1] = p[1] / max;
      rgb[2] = p[0] / max;
    }
    if (channels == 4) {
      const double a = std::clamp(p[3] / max, 0.0, 1.0);
      for (int c = 0; c < 3; ++c) rgb[c] = a * rgb[c] + (1 - a) * paper[c];
    }
    for (int c = 0; c < 3; ++c) rgba[4 * i + c] = std::clamp(rgb[c], 0.0, 1.0);
    luma[i] = 0.299 * rgba[4 * i] + 0.587 * rgba[4 * i + 1] + 0.114 * rgba[4 * i + 2];
  }
}

std::vector<double> gaussian_blur(const std::vector<double>& image, ImageSize size, int channels, double sigma) {
  const int radius = static_cast<int>(4.0 * sigma + 0.5);
  std::vector<double> weights(2 * radius + 1);
  for (int k = -radius; k <= radius; ++k) weights[k + radius] = std::exp(-0.5 * k * k / (sigma * sigma));
  const double total = std::accumulate(weights.begin(), weights.end(), 0.0);
  for (auto& w : weights) w /= total;
  const auto reflect = [](int i, int n) {
    while (i < 0 || i >= n) i = i < 0 ? -i - 1 : 2 * n - i - 1;
    return i;
  };
  const int w = size.width, h = size.height;
  std::vector<double> rows(image.size()), out(image.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) {
        double sum = 0;
        for (int k = -radius; k <= radius; ++k) sum += weights[k + radius] * image[(y * w + reflect(x + k, w)) * channels + c];
        rows[(y * w + x) * channels + c] = sum;
      }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < channels; ++c) {
        double sum = 0;
        for (int k = -radius; k <= radius; ++k) sum += weights[k + radius] * rows[(reflect(y + k, h) * w + x) * channels + c];
        out[(y * w + x) * channels + c] = sum;
      }
  return out;
}

std::vector<double> sobel(const std::vector<double>& luma, ImageSize size) {
  const int w = size.width, h = size.height;
  const auto at = [&](int x, int y) { return luma[std::clamp(y, 0, h - 1) * w + std::clamp(x, 0, w - 1)]; };
  std::vector<double> g(2 * size.pixels());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double gx = 0, gy = 0;
      for (int d = -1; d <= 1; ++d) {
        const double weight = d == 0 ? 2.0 : 1.0;
        gx += weight * (at(x + 1, y + d) - at(x - 1, y + d));
        gy += weight * (at(x + d, y + 1) - at(x + d, y - 1));
      }
      g[2 * (y * w + x)] = gx;
      g[2 * (y * w + x) + 1] = gy;
    }
  return g;
}

std::vector<Vec2> edge_tangent_flow(const std::vector<double>& gradient, ImageSize size, int radius, int iterations,
                                    double eta) {
  const int w = size.width, h = size.height;
  std::vector<Vec2> t(size.pixels());
  std::vector<double> mag(size.pixels());
  double max_mag = 0;
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    const double gx = gradient[2 * i], gy = gradient[2 * i + 1];
    mag[i] = std::hypot(gx, gy);
    max_mag = std::max(max_mag, mag[i]);
    t[i] = mag[i] > 0 ? Vec2{-gy / mag[i], gx / mag[i]} : Vec2{0, 0};
  }
  for (auto& m : mag) m = max_mag > 0 ? m / max_mag : 0;
  for (int it = 0; it < iterations; ++it) {
    std::vector<Vec2> next(size.pixels());
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Vec2 tx = t[y * w + x];
        Vec2 sum{0, 0};
        for (int dy = -radius; dy <= radius; ++dy)
          for (int dx = -radius; dx <= radius; ++dx) {
            const int xx = x + dx, yy = y + dy;
            if (xx < 0 || yy < 0 || xx >= w || yy >= h || dx * dx + dy * dy >= radius * radius) continue;
            const Vec2 ty = t[yy * w + xx];
            const double d = tx[0] * ty[0] + tx[1] * ty[1];
            const double phi = d > 0 ? 1.0 : (d < 0 ? -1.0 : 0.0);
            const double wm = 0.5 * (1 + std::tanh(eta * (mag[yy * w + xx] - mag[y * w + x])));
            const double wd = std::fabs(d);
            sum[0] += phi * wm * wd * ty[0];
            sum[1] += phi * wm * wd * ty[1];
          }
        const double len = std::hypot(sum[0], sum[1]);
        next[y * w + x] = len > 1e-20 ? Vec2{sum[0] / len, sum[1] / len} : Vec2{0, 0};
      }
    t = next;
  }
  return t;
}

namespace {
struct Forest {
  std::vector<std::uint32_t> parent, size;
  std::vector<double> internal;
  explicit Forest(std::size_t n) : parent(n), size(n, 1), internal(n, 0) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t root(std::uint32_t x) {
    while (parent[x] != x) x = parent[x];
    return x;
  }
  void merge(std::uint32_t a, std::uint32_t b, double weight) {
    parent[b] = a;
    size[a] += size[b];
    internal[a] = weight;
  }
};
}  // namespace

Segmentation felzenszwalb(const std::vector<float>& blurred, ImageSize size, double k, int min_size,
                          double key_scale) {
  const int w = size.width, h = size.height;
  const int dx[4] = {1, 1, 0, -1}, dy[4] = {0, 1, 1, 1};
  Segmentation result;
  result.keys.assign(4 * size.pixels(), 0xffffffu);
  std::vector<std::array<std::uint32_t, 2>> ends(4 * size.pixels());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int d = 0; d < 4; ++d) {
        const int nx = x + dx[d], ny = y + dy[d];
        const std::size_t e = 4 * static_cast<std::size_t>(y * w + x) + d;
        if (nx < 0 || nx >= w || ny >= h) continue;
        // Same float arithmetic as the device, so the keys agree bit for bit.
        float d2 = 0;
        for (int c = 0; c < 3; ++c) {
          const float diff = blurred[4 * (ny * w + nx) + c] - blurred[4 * (y * w + x) + c];
          d2 += diff * diff;
        }
        const float scale = static_cast<float>(255.0 * key_scale);
        result.keys[e] = std::min(static_cast<std::uint32_t>(std::sqrt(d2) * scale + 0.5f), 0xfffffeu);
        ends[e] = {static_cast<std::uint32_t>(y * w + x), static_cast<std::uint32_t>(ny * w + nx)};
      }
  result.order.resize(result.keys.size());
  std::iota(result.order.begin(), result.order.end(), 0u);
  std::stable_sort(result.order.begin(), result.order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return result.keys[a] < result.keys[b]; });
  Forest forest(size.pixels());
  for (auto e : result.order) {
    if (result.keys[e] == 0xffffffu) break;
    const auto a = forest.root(ends[e][0]), b = forest.root(ends[e][1]);
    if (a == b) continue;
    const double weight = result.keys[e] / key_scale;
    if (weight < std::min(forest.internal[a] + k / forest.size[a], forest.internal[b] + k / forest.size[b])) {
      forest.merge(a, b, weight);
    }
  }
  for (auto e : result.order) {
    if (result.keys[e] == 0xffffffu) break;
    const auto a = forest.root(ends[e][0]), b = forest.root(ends[e][1]);
    if (a != b && (forest.size[a] < static_cast<std::uint32_t>(min_size) || forest.size[b] < static_cast<std::uint32_t>(min_size))) {
      forest.merge(a, b, result.keys[e] / key_scale);
    }
  }
  std::map<std::uint32_t, std::uint32_t> names;
  result.labels.resize(size.pixels());
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    const auto r = forest.root(static_cast<std::uint32_t>(i));
    const auto found = names.emplace(r, static_cast<std::uint32_t>(names.size())).first;
    result.labels[i] = found->second;
  }
  result.regions = static_cast<std::uint32_t>(names.size());
  return result;
}

bool same_partition(const std::vector<std::uint32_t>& a, const std::vector<std::uint32_t>& b) {
  if (a.size() != b.size()) return false;
  std::map<std::uint32_t, std::uint32_t> forward, backward;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (forward.emplace(a[i], b[i]).first->second != b[i]) return false;
    if (backward.emplace(b[i], a[i]).first->second != a[i]) return false;
  }
  return true;
}

namespace {

// The unit pixel [px, px+1] x [py, py+1] as a polygon.
std::vector<Vec2> pixel_square(int px, int py) {
  const double x = px, y = py;
  return {{x, y}, {x + 1, y}, {x + 1, y + 1}, {x, y + 1}};
}

// The part of the convex polygon `in` where n . p <= bound (Sutherland-Hodgman, one edge).
std::vector<Vec2> clip_half_plane(const std::vector<Vec2>& in, Vec2 n, double bound) {
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Vec2 p = in[i], q = in[(i + 1) % in.size()];
    const double fp = n[0] * p[0] + n[1] * p[1] - bound, fq = n[0] * q[0] + n[1] * q[1] - bound;
    if (fp <= 0) out.push_back(p);
    if ((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) {
      const double t = fp / (fp - fq);
      out.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
    }
  }
  return out;
}

// The part of `in` where |n . (p - c)| <= half_width, n a unit vector.
std::vector<Vec2> clip_slab(const std::vector<Vec2>& in, Vec2 c, Vec2 n, double half_width) {
  const double middle = n[0] * c[0] + n[1] * c[1];
  return clip_half_plane(clip_half_plane(in, n, middle + half_width), {-n[0], -n[1]}, half_width - middle);
}

double polygon_area(const std::vector<Vec2>& poly) {
  double area = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 p = poly[i], q = poly[(i + 1) % poly.size()];
    area += p[0] * q[1] - q[0] * p[1];
  }
  return 0.5 * std::fabs(area);
}

}  // namespace

double pixel_rectangle_overlap(int px, int py, Vec2 c, double angle, double hl, double hw) {
  const Vec2 along{std::cos(angle), std::sin(angle)}, across{-std::sin(angle), std::cos(angle)};
  return polygon_area(clip_slab(clip_slab(pixel_square(px, py), c, along, hl), c, across, hw));
}

double pixel_slab_overlap(int px, int py, Vec2 c, Vec2 normal, double half_width) {
  return polygon_area(clip_slab(pixel_square(px, py), c, normal, half_width));
}

double pixel_dart_coverage(int px, int py, Vec2 c, double angle, double hl, double hw) {
  const Vec2 along{std::cos(angle), std::sin(angle)}, across{-std::sin(angle), std::cos(angle)};
  return pixel_slab_overlap(px, py, c, along, hl) * pixel_slab_overlap(px, py, c, across, hw);
}

std::vector<double> thick_filter(const std::vector<float>& noise, int planes, const std::vector<float>& luma,
                                 const std::vector<float>& direction, ImageSize size, const StrokeRow& row,
                                 double angle_step, double angle_sigma_ratio, double intensity_sigma) {
  const int w = size.width, h = size.height;
  const std::size_t pixels = size.pixels();
  std::vector<double> out(4 * pixels * planes, 0.0);
  const int angles = row.spread_radians > 0 ? 2 * static_cast<int>(std::ceil(row.spread_radians / angle_step)) + 1 : 1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      const double base = std::atan2(direction[2 * i + 1], direction[2 * i]);
      std::vector<double> acc(4 * planes, 0.0);
      double total = 0;
      for (int a = 0; a < angles; ++a) {
        const double theta = angles > 1 ? -row.spread_radians + 2 * row.spread_radians * a / (angles - 1) : 0.0;
        const double sigma1 = angle_sigma_ratio * row.spread_radians;
        const double wa = angles > 1 ? std::exp(-theta * theta / (2 * sigma1 * sigma1)) : 1.0;
        const double cs = std::cos(base + theta), sn = std::sin(base + theta);
        for (int s = -row.along; s <= row.along; ++s)
          for (int t = -row.across; t <= row.across; ++t) {
            const int sx = static_cast<int>(std::floor(x + s * cs - t * sn + 0.5));
            const int sy = static_cast<int>(std::floor(y + s * sn + t * cs + 0.5));
            if (sx < 0 || sy < 0 || sx >= w || sy >= h) continue;
            const std::size_t j = static_cast<std::size_t>(sy) * w + sx;
            const double dl = luma[i] - luma[j];
            const double weight = wa * std::exp(-dl * dl / (2 * intensity_sigma * intensity_sigma));
            total += weight;
            for (int p = 0; p < planes; ++p)
              for (int c = 0; c < 4; ++c) acc[4 * p + c] += weight * noise[4 * (p * pixels + j) + c];
          }
      }
      for (int p = 0; p < planes; ++p) {
        const double d = total > 0 ? acc[4 * p + 3] / total : 0.0;
        for (int c = 0; c < 3; ++c) out[4 * (p * pixels + i) + c] = d > 1e-6 ? acc[4 * p + c] / total / d : 0.0;
        out[4 * (p * pixels + i) + 3] = d;
      }
    }
  return out;
}

}  // namespace pastel::oracle

namespace pastel::oracle {

namespace {
double bilinear(const std::vector<float>& image, ImageSize size, double x, double y) {
  x = std::clamp(x, 0.0, size.width - 1.0);
  y = std::clamp(y, 0.0, size.height - 1.0);
  const int x0 = std::min(static_cast<int>(x), std::max(size.width - 2, 0));
  const int y0 = std::min(static_cast<int>(y), std::max(size.height - 2, 0));
  const int x1 = std::min(x0 + 1, size.width - 1), y1 = std::min(y0 + 1, size.height - 1);
  const double fx = x - x0, fy = y - y0;
  const auto at = [&](int xx, int yy) { return static_cast<double>(image[static_cast<std::size_t>(yy) * size.width + xx]); };
  return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) + fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1));
}
}  // namespace

std::vector<double> line_integral_convolution(const std::vector<float>& noise, const std::vector<float>& field,
                                              ImageSize size, int steps, double step,
                                              const std::vector<std::uint32_t>* labels) {
  std::vector<double> out(size.pixels());
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * size.width + x;
      double sum = noise[i];
      int count = 1;
      for (int direction : {-1, 1}) {
        double px = x, py = y;
        double vx = direction * field[2 * i], vy = direction * field[2 * i + 1];
        for (int k = 0; k < steps; ++k) {
          if (vx * vx + vy * vy < 0.25) break;
          px += step * vx;
          py += step * vy;
          if (px < -0.5 || py < -0.5 || px > size.width - 0.5 || py > size.height - 0.5) break;
          const double cx = std::clamp(px, 0.0, size.width - 1.0), cy = std::clamp(py, 0.0, size.height - 1.0);
          const int x0 = std::min(static_cast<int>(cx), std::max(size.width - 2, 0));
          const int y0 = std::min(static_cast<int>(cy), std::max(size.height - 2, 0));
          const int x1 = std::min(x0 + 1, size.width - 1), y1 = std::min(y0 + 1, size.height - 1);
          const double fx = cx - x0, fy = cy - y0;
          const std::pair<int, int> corners[4] = {{x0, y0}, {x1, y0}, {x0, y1}, {x1, y1}};
          const double weights[4] = {(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy};
          if (labels) {
            double inside = 0, value = 0;
            for (int c = 0; c < 4; ++c) {
              const std::size_t j = static_cast<std::size_t>(corners[c].second) * size.width + corners[c].first;
              if ((*labels)[j] != (*labels)[i]) continue;
              inside += weights[c];
              value += weights[c] * noise[j];
            }
            if (inside < 0.5) break;
            sum += value / inside;
          } else {
            sum += bilinear(noise, size, px, py);
          }
          ++count;
          // The field at the new point: each corner turned to agree with the current direction.
          double nx = 0, ny = 0;
          for (int c = 0; c < 4; ++c) {
            const std::size_t j = static_cast<std::size_t>(corners[c].second) * size.width + corners[c].first;
            double ux = field[2 * j], uy = field[2 * j + 1];
            if (ux * vx + uy * vy < 0) ux = -ux, uy = -uy;
            nx += weights[c] * ux;
            ny += weights[c] * uy;
          }
          const double len = std::hypot(nx, ny);
          vx = len > 1e-6 ? nx / len : 0.0;
          vy = len > 1e-6 ? ny / len : 0.0;
        }
      }
      out[i] = sum / count;
    }
  return out;
}

std::vector<double> fast_thick_filter(const std::vector<float>& noise, int planes, const std::vector<float>& luma,
                                      const std::vector<float>& direction, ImageSize size, const StrokeRow& row,
                                      double angle_step, double angle_sigma_ratio, double intensity_sigma,
                                      int orientations, const BilateralLevels& levels) {
  const int w = size.width, h = size.height;
  const std::size_t pixels = size.pixels();
  const int bins = levels.levels;
  const auto level_weight = [&](int b, double y) {
    const double d = static_cast<double>(b) / (bins - 1) - y;
    return std::exp(-d * d / (2 * intensity_sigma * intensity_sigma));
  };
  std::vector<double> out(4 * pixels * planes, 0.0);
  const int angles = row.spread_radians > 0 ? 2 * static_cast<int>(std::ceil(row.spread_radians / angle_step)) + 1 : 1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      std::vector<double> share(static_cast<std::size_t>(orientations), 0.0);
      const double base = std::atan2(direction[2 * i + 1], direction[2 * i]) * orientations / M_PI;
      for (int a = 0; a < angles; ++a) {
        const double theta = angles > 1 ? -row.spread_radians + 2 * row.spread_radians * a / (angles - 1) : 0.0;
        const double sigma1 = angle_sigma_ratio * row.spread_radians;
        const double wa = angles > 1 ? std::exp(-theta * theta / (2 * sigma1 * sigma1)) : 1.0;
        double u = base + theta * orientations / M_PI;
        u -= orientations * std::floor(u / orientations);
        const int lower = std::min(static_cast<int>(u), orientations - 1);
        share[static_cast<std::size_t>(lower)] += (1 - (u - lower)) * wa;
        share[static_cast<std::size_t>((lower + 1) % orientations)] += (u - lower) * wa;
      }
      // The pixel's level coefficients, interpolated between table rows as the kernel does.
      const double v = std::clamp(static_cast<double>(luma[i]), 0.0, 1.0) * levels.steps;
      const int table_row = std::min(static_cast<int>(v), levels.steps - 1);
      std::vector<double> coefficient(static_cast<std::size_t>(bins));
      for (int b = 0; b < bins; ++b) {
        const double c0 = levels.coefficients[static_cast<std::size_t>(table_row * bins + b)];
        const double c1 = levels.coefficients[static_cast<std::size_t>((table_row + 1) * bins + b)];
        coefficient[static_cast<std::size_t>(b)] = c0 + (v - table_row) * (c1 - c0);
      }
      std::vector<double> acc(4 * planes + 1, 0.0);
      for (int k = 0; k < orientations; ++k) {
        if (share[static_cast<std::size_t>(k)] <= 0) continue;
        const double angle = M_PI * k / orientations;
        const double c = std::cos(angle), s = std::sin(angle);
        const bool x_major = std::abs(c) >= std::abs(s);
        const double major = x_major ? std::abs(c) : std::abs(s);
        const double exact_slope = x_major ? s / c : c / s;
        const float slope = std::abs(exact_slope) < 1e-9 ? 0.0f : static_cast<float>(exact_slope);
        const int slope_fixed = static_cast<int>(std::round(slope * 65536.0f));
        const int half = static_cast<int>(std::lround(row.along * major));
        const int radius = static_cast<int>(std::lround(row.across / major));
        const double scale = (2.0 * row.along + 1) * (2.0 * row.across + 1) / ((2.0 * half + 1) * (2.0 * radius + 1));
        const int majors = x_major ? w : h, minors = x_major ? h : w;
        const int m0 = x_major ? x : y, n0 = x_major ? y : x;
        const auto offset = [&](int m) { return (m * slope_fixed + 32768) >> 16; };
        const int line = n0 - offset(m0);
        for (int m = m0 - half; m <= m0 + half; ++m) {
          if (m < 0 || m >= majors) continue;
          const int centre = line + offset(m);
          if (centre < 0 || centre >= minors) continue;
          for (int t = -radius; t <= radius; ++t) {
            const int n = centre + t;
            if (n < 0 || n >= minors) continue;
            const std::size_t j = x_major ? static_cast<std::size_t>(n) * w + m : static_cast<std::size_t>(m) * w + n;
            double weight = 0;
            for (int b = 0; b < bins; ++b) weight += coefficient[static_cast<std::size_t>(b)] * level_weight(b, luma[j]);
            weight *= share[static_cast<std::size_t>(k)] * scale;
            acc[static_cast<std::size_t>(4 * planes)] += weight;
            for (int p = 0; p < planes; ++p)
              for (int ch = 0; ch < 4; ++ch) acc[static_cast<std::size_t>(4 * p + ch)] += weight * noise[4 * (p * pixels + j) + ch];
          }
        }
      }
      const double total = acc[static_cast<std::size_t>(4 * planes)];
      for (int p = 0; p < planes; ++p) {
        const double d = total > 0 ? acc[static_cast<std::size_t>(4 * p + 3)] / total : 0.0;
        for (int ch = 0; ch < 3; ++ch)
          out[4 * (p * pixels + i) + ch] = d > 1e-6 ? acc[static_cast<std::size_t>(4 * p + ch)] / total / d : 0.0;
        out[4 * (p * pixels + i) + 3] = d;
      }
    }
  return out;
}

}  // namespace pastel::oracle
