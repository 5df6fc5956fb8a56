// Bold noise: anti-aliased coverage of oriented rectangles against a polygon-clipping oracle of its slab model and
// the exact clip, the premultiplied accumulation against a brute-force sum, and the pastel paper's Fig. 7
// experiment.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include "pipeline/stages/darts_stage.hpp"
#include "pipeline/stages/directions_stage.hpp"
#include "pipeline/stages/noise_stage.hpp"
#include "pipeline/stages/stroke_stage.hpp"
#include "tests/oracles.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

struct Dart {
  double x, y, angle, half_length, half_width;
  float r, g, b;
  int layer;
};

// Half the rectangle's diagonal plus half the pixel's: past it no pixel is touched.
float dart_reach(const Dart& d) { return static_cast<float>(std::hypot(d.half_length, d.half_width) + 0.7072); }

// The deposit's model of a pixel's coverage: the product of its slabs' (oracle::pixel_dart_coverage), where its
// centre is within the dart's reach; beyond it a pixel overlaps the rectangle nowhere, and one diagonally past a
// corner, inside both slabs' reach, gets none of their product's small remainder. None for a centre within
// rounding of the reach, where the kernel's float test may fall either way.
std::optional<double> dart_coverage(int x, int y, const Dart& d) {
  const double distance = std::hypot(x + 0.5 - d.x, y + 0.5 - d.y), reach = dart_reach(d);
  if (std::fabs(distance - reach) < 1e-4) return std::nullopt;
  if (distance > reach) return 0.0;
  return oracle::pixel_dart_coverage(x, y, {d.x, d.y}, d.angle, d.half_length, d.half_width);
}

// Deposits `darts` with the bold-noise stage, binning them by cell as the dart stage would.
std::vector<float> deposit(std::vector<Dart> darts, ImageSize size, int layers, int cell) {
  DartLayout layout;
  layout.cell = cell;
  for (const auto& d : darts) layout.reach = std::max(layout.reach, dart_reach(d));
  const auto grid = dart_grid(size.width, size.height, layout);
  const auto cell_of = [&](const Dart& d) {
    return static_cast<int>(d.y) / cell * grid.cells_x + static_cast<int>(d.x) / cell;
  };
  std::stable_sort(darts.begin(), darts.end(), [&](const Dart& a, const Dart& b) { return cell_of(a) < cell_of(b); });
  std::vector<float> shape, extent, colour;
  std::vector<std::uint32_t> ranges(2 * static_cast<std::size_t>(grid.cells_x * grid.cells_y), 0);
  for (std::size_t k = 0; k < darts.size(); ++k) {
    const auto& d = darts[k];
    shape.insert(shape.end(), {static_cast<float>(d.x), static_cast<float>(d.y), static_cast<float>(std::cos(d.angle)),
                               static_cast<float>(std::sin(d.angle))});
    extent.insert(extent.end(), {static_cast<float>(d.half_length), static_cast<float>(d.half_width), dart_reach(d), 0.0f});
    colour.insert(colour.end(), {d.r, d.g, d.b, static_cast<float>(d.layer)});
    ranges[2 * cell_of(d) + 1] = static_cast<std::uint32_t>(k + 1);
  }
  for (int c = 0; c < grid.cells_x * grid.cells_y; ++c) {
    ranges[2 * c] = c == 0 ? 0 : std::max(ranges[2 * (c - 1) + 1], ranges[2 * c]);
    ranges[2 * c + 1] = std::max(ranges[2 * c + 1], ranges[2 * c]);
  }
  Graph graph;
  graph.emplace<HostBuffers>().add("dart-shape", shape).add("dart-size", extent).add("dart-color", colour).add("cell-ranges", ranges);
  graph.emplace<BoldNoiseStage>(size, layers, grid);
  auto executor = run_all(graph);
  return read<float>(executor, "noise");
}

// A pixel's coverage is the product of its areas inside the dart's two slabs: the exact clip wherever at most
// one slab's edge crosses the pixel (and everywhere for axis-parallel darts), within 0.025 of it at the corners.
TEST(BoldNoise, CoverageOfOneRectangleIsItsSlabsProductWithinACornerBoundOfExactClipping) {
  Fresh fresh;
  const ImageSize size{48, 40};
  for (int trial = 0; trial < 24; ++trial) {
    // At least 1 px long and wide, as every stroke is.
    Dart d{fresh.uniform(12, 36),
           fresh.uniform(12, 28),
           fresh.uniform(-3.2f, 3.2f),
           fresh.uniform(0.5f, 9.0f),
           fresh.uniform(0.5f, 3.0f),
           0.2f,
           0.4f,
           0.6f,
           0};
    // Axis-parallel darts on the pixel lattice: edges along pixel edges, direction components exactly zero.
    const bool axis_parallel = trial < 4;
    if (axis_parallel) {
      d.x = std::round(d.x) + 0.5f * static_cast<float>(trial % 2);
      d.y = std::round(d.y);
      d.angle = trial < 2 ? 0.0f : 3.14159265f;
      d.half_length = std::round(d.half_length) + 0.5f;
    }
    const auto noise = deposit({d}, size, 1, 16);
    const oracle::Vec2 centre{d.x, d.y}, along{std::cos(d.angle), std::sin(d.angle)},
        across{-std::sin(d.angle), std::cos(d.angle)};
    double mass = 0, model_mass = 0, exact_mass = 0;
    int corners = 0;
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) {
        const float got = noise[4 * (y * size.width + x) + 3];
        const double exact = oracle::pixel_rectangle_overlap(x, y, centre, d.angle, d.half_length, d.half_width);
        const auto model = dart_coverage(x, y, d);
        mass += got;
        model_mass += model ? *model : got;
        exact_mass += exact;
        if (!model) continue;
        ASSERT_NEAR(got, *model, 2e-5) << "pixel " << x << "," << y << " trial " << trial;
        // A corner pixel: both slabs' edges cross it.
        const double in_along = oracle::pixel_slab_overlap(x, y, centre, along, d.half_length);
        const double in_across = oracle::pixel_slab_overlap(x, y, centre, across, d.half_width);
        const bool corner = in_along > 1e-12 && in_along < 1 - 1e-12 && in_across > 1e-12 && in_across < 1 - 1e-12;
        corners += corner;
        // An axis-parallel dart's angle is so to float precision (sin(float π) is 9e-8).
        ASSERT_NEAR(*model, exact,
                    !corner         ? 1e-9
                    : axis_parallel ? 1e-6
                                    : 0.025)
            << "pixel " << x << "," << y << " trial " << trial;
      }
    if (!axis_parallel) {
      EXPECT_GT(corners, 0) << "trial " << trial;
    }
    const double area = 4 * d.half_length * d.half_width;
    EXPECT_NEAR(exact_mass, area, 1e-6 * area);
    EXPECT_NEAR(model_mass, exact_mass, 0.025 * corners + 1e-9);
    EXPECT_NEAR(mass, model_mass, 1e-4 * (1 + area));
  }
}

// The deposit of 120 random darts against a brute-force sum of their coverages, per layer.
void expect_premultiplied_sums(int cell, float longest, int long_darts) {
  Fresh fresh;
  const ImageSize size{45, 33};
  const int layers = 3;
  std::vector<Dart> darts;
  for (int i = 0; i < 120; ++i) {
    const float half_length = i < long_darts ? fresh.uniform(0.5f, longest) : fresh.uniform(0.5f, 2.0f);
    darts.push_back({fresh.uniform(0, 45), fresh.uniform(0, 33), fresh.uniform(-3.2f, 3.2f), half_length,
                     fresh.uniform(0.5f, 2.0f), fresh.uniform(), fresh.uniform(), fresh.uniform(),
                     fresh.integer(0, layers - 1)});
  }
  const auto noise = deposit(darts, size, layers, cell);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      for (int l = 0; l < layers; ++l) {
        double sum = 0, r = 0, g = 0, b = 0;
        bool undecided = false;
        for (const auto& d : darts) {
          if (d.layer != l) continue;
          const auto coverage = dart_coverage(x, y, d);
          undecided |= !coverage;
          const double delta = coverage.value_or(0.0);
          sum += delta;
          r += delta * d.r;
          g += delta * d.g;
          b += delta * d.b;
        }
        if (undecided) continue;
        const double density = std::min(1.0, sum);
        const float* got = &noise[4 * (l * size.pixels() + y * size.width + x)];
        ASSERT_NEAR(got[3], density, 1e-4);
        if (sum > 1e-3) {
          ASSERT_NEAR(got[0], density * r / sum, 1e-4);
          ASSERT_NEAR(got[1], density * g / sum, 1e-4);
          ASSERT_NEAR(got[2], density * b / sum, 1e-4);
        }
      }
    }
}

// Darts of all sizes up to 7 px half length, and small darts among a few long ones in small cells, where most
// cells a strip looks at hold only darts that cannot reach it and are skipped whole.
TEST(BoldNoise, OverlapsAccumulatePremultipliedPerLayer) {
  struct Mix {
    int cell;
    float longest;   // half length of the long darts
    int long_darts;  // of 120
  };
  for (const Mix mix : {Mix{8, 7.0f, 120}, Mix{4, 12.0f, 6}}) {
    SCOPED_TRACE("cell " + std::to_string(mix.cell));
    expect_premultiplied_sums(mix.cell, mix.longest, mix.long_darts);
  }
}

// Counts of filled pixels under every horizontal window of n pixels.
std::vector<int> window_counts(const std::vector<bool>& filled, ImageSize size, int n) {
  std::vector<int> counts;
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x + n <= size.width; ++x) {
      int count = 0;
      for (int k = 0; k < n; ++k) count += filled[y * size.width + x + k];
      counts.push_back(count);
    }
  return counts;
}

double standard_deviation(const std::vector<int>& values) {
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / values.size();
  double var = 0;
  for (int v : values) var += (v - mean) * (v - mean);
  return std::sqrt(var / values.size());
}

TEST(BoldNoise, PaperFigure7BoldNoiseClustersWherePointNoiseAverages) {
  // Fig. 7: half the pixels filled by point noise or by bold noise, counted under a linear kernel of
  // n = 42 along the strokes. Point noise counts cluster at n/2; bold noise spreads over 0..n.
  Fresh fresh;
  const ImageSize size{256, 128};
  const int n = 42;
  std::vector<bool> point(size.pixels());
  for (std::size_t i = 0; i < size.pixels(); ++i) point[i] = fresh.uniform() < 0.5f;

  std::vector<StrokeParams> strokes(1);
  strokes[0].length = 35;
  strokes[0].width = 2;
  strokes[0].density = 0.7f;  // about half the area covered once rectangles overlap
  const auto rows = stroke_rows(strokes);
  const auto grid = dart_grid(size.width, size.height, dart_layout(rows));
  std::vector<float> horizontal(2 * size.pixels(), 0.0f), rgb(4 * size.pixels(), 0.5f), magnitude(size.pixels(), 1.0f);
  for (std::size_t i = 0; i < size.pixels(); ++i) horizontal[2 * i] = 1.0f;
  Graph graph;
  graph.emplace<HostBuffers>().add("direction", horizontal).add("rgb", rgb);
  graph.emplace<StrokeParametersStage>(size, rows, nullptr);
  graph.emplace<DartsStage>(size, grid, fresh.seed());
  graph.emplace<DartShapesStage>(size, grid, fresh.seed(), 0.0f);
  graph.emplace<ColorCoordinationStage>(size, 1, ColorCoordination{0.0f, false, true}, fresh.seed());
  graph.emplace<BoldNoiseStage>(size, 1, grid);
  auto executor = run_all(graph);
  const auto noise = read<float>(executor, "noise");
  std::vector<bool> bold(size.pixels());
  std::size_t filled = 0;
  for (std::size_t i = 0; i < size.pixels(); ++i) filled += bold[i] = noise[4 * i + 3] >= 0.5f;
  EXPECT_NEAR(static_cast<double>(filled) / size.pixels(), 0.5, 0.12);

  const auto point_counts = window_counts(point, size, n);
  const auto bold_counts = window_counts(bold, size, n);
  const auto share = [](const std::vector<int>& counts, int lo, int hi) {
    return static_cast<double>(std::count_if(counts.begin(), counts.end(), [&](int c) { return c >= lo && c <= hi; })) /
           counts.size();
  };
  // Binomial(42, 1/2): standard deviation 3.2, so 21 ± 7 holds 97% of windows.
  EXPECT_GT(share(point_counts, n / 2 - 7, n / 2 + 7), 0.95);
  EXPECT_LT(standard_deviation(point_counts), 4.0);
  // Bold noise: a spread far wider than the binomial, with many windows near empty and near full.
  EXPECT_GT(standard_deviation(bold_counts), 3.0 * standard_deviation(point_counts));
  EXPECT_GT(share(bold_counts, 0, n / 6), 0.1);
  EXPECT_GT(share(bold_counts, n - n / 6, n), 0.1);
}

}  // namespace
}  // namespace pastel::test
