// Coherent lines (Kang, Lee & Chui's flow-based DoG): the across-the-flow step against a plain reading, its
// weights' closed form, the composite, and the paper's own case: a dark line on a light ground is found
// along its length and nowhere else.
#include <algorithm>
#include <cmath>

#include "pipeline/stages/lines_stage.hpp"
#include "pipeline/stages/pencil_stage.hpp"
#include "pipeline/styles.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

double bilinear(const std::vector<float>& image, int width, int height, double x, double y) {
  x = std::clamp(x, 0.0, width - 1.0);
  y = std::clamp(y, 0.0, height - 1.0);
  const int x0 = std::min(static_cast<int>(x), std::max(width - 2, 0)),
            y0 = std::min(static_cast<int>(y), std::max(height - 2, 0));
  const int x1 = std::min(x0 + 1, width - 1), y1 = std::min(y0 + 1, height - 1);
  const double fx = x - x0, fy = y - y0;
  const auto at = [&](int xx, int yy) { return static_cast<double>(image[static_cast<std::size_t>(yy) * width + xx]); };
  return (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) + fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1));
}

TEST(Lines, DogWeightsSumToOneMinusRho) {
  for (const float sigma : {0.7f, 1.0f, 2.5f}) {
    int reach = 0;
    const auto f = dog_weights(sigma, 0.99f, &reach);
    EXPECT_EQ(reach, static_cast<int>(std::ceil(3.0 * (1.6 * sigma))));
    double total = f[0];
    for (int s = 1; s <= reach; ++s) total += 2 * f[s];
    EXPECT_NEAR(total, 1.0 - 0.99, 1e-6);
    EXPECT_GT(f[0], 0.0f) << "a positive centre";
    EXPECT_LT(f[reach], 0.0f) << "a negative surround";
  }
  EXPECT_EQ(flow_steps(3.0f), 5) << "a box of half-length 5.2 has G_3's variance";
}

TEST(Lines, AcrossTheFlowMatchesItsOracle) {
  Fresh fresh;
  // One pixel wide, a sample's cell has the same pixel at both of its corners of a row.
  for (ImageSize size : {ImageSize{37, 26}, ImageSize{1, 7}}) {
    const auto luma = fresh.floats(size.pixels());
    std::vector<float> etf(2 * size.pixels());
    for (std::size_t i = 0; i < size.pixels(); ++i) {
      const float a = fresh.uniform(0.0f, 6.2831853f);
      etf[2 * i] = std::cos(a);
      etf[2 * i + 1] = std::sin(a);
    }
    LineOptions options;
    options.sigma_c = fresh.uniform(0.6f, 1.5f);
    Graph graph;
    graph.emplace<HostBuffers>().add("luma", luma).add("etf", etf);
    graph.emplace<LinesStage>(size, options);
    auto executor = run_all(graph);
    const auto got = read<float>(executor, "lines-across");
    int reach = 0;
    const auto f = dog_weights(options.sigma_c, options.rho, &reach);
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * size.width + x;
        const double nx = -etf[2 * i + 1], ny = etf[2 * i];
        double want = f[0] * luma[i];
        for (int s = 1; s <= reach; ++s) {
          want += f[s] * (bilinear(luma, size.width, size.height, x + s * nx, y + s * ny) +
                          bilinear(luma, size.width, size.height, x - s * nx, y - s * ny));
        }
        ASSERT_NEAR(got[i], want, 1e-4) << x << "," << y;
      }
  }
}

TEST(Lines, CompositeLaysTheSoftThresholdedLines) {
  Fresh fresh;
  const ImageSize size{19, 12};
  const auto n = size.pixels();
  const auto picture = fresh.floats(4 * n), along = fresh.floats(n, -0.05f, 0.05f), paper = fresh.floats(n);
  for (const bool black : {false, true}) {
    LineOptions options;
    options.strength = fresh.uniform(0.3f, 1.0f);
    options.black = black;
    Graph graph;
    graph.emplace<HostBuffers>().add(buffers::kLayeredPicture, picture).add("lines-along", along).add("paper", paper);
    graph.emplace<LinesCompositeStage>(size, options, 0.2f, buffers::kLayeredPicture, buffers::kPicture);
    auto executor = run_all(graph);
    const auto got = read<float>(executor, buffers::kPicture);
    for (std::size_t i = 0; i < n; ++i) {
      const double darkness = along[i] < 0 ? -std::tanh(options.sharpness * along[i]) : 0.0;
      const double alpha = std::clamp(options.strength * darkness * (1 + 0.2 * (2 * paper[i] - 1)), 0.0, 1.0);
      const double black_ink[3] = {0.06, 0.06, 0.07};
      for (int c = 0; c < 3; ++c) {
        const double ink = black ? black_ink[c] : picture[4 * i + c] * options.shade;
        ASSERT_NEAR(got[4 * i + c], picture[4 * i + c] + alpha * (ink - picture[4 * i + c]), 1e-5) << i;
      }
    }
  }
}

TEST(Lines, PencilOutlinesFollowTheLinesAndThePapersPressure) {
  Fresh fresh;
  const ImageSize size{21, 14};
  const auto n = size.pixels();
  const auto along = fresh.floats(n, -0.05f, 0.05f), paper = fresh.floats(n), regions = fresh.floats(n);
  for (const bool with_regions : {false, true}) {
    const LineOptions options = pencil_lines();
    const float strength = fresh.uniform(0.2f, 1.0f);
    Graph graph;
    auto& inputs = graph.emplace<HostBuffers>().add("lines-along", along).add("paper", paper);
    if (with_regions) inputs.add("region-outlines", regions);
    graph.emplace<LineOutlinesStage>(size, options, strength, with_regions);
    auto executor = run_all(graph);
    const auto got = read<float>(executor, "outlines");
    for (std::size_t i = 0; i < n; ++i) {
      const double darkness = along[i] < 0 ? -std::tanh(options.sharpness * along[i]) : 0.0;
      const double t = std::clamp((paper[i] - 0.2) / 0.4, 0.0, 1.0);
      double want = strength * darkness * t * t * (3 - 2 * t);
      if (with_regions) want = std::max<double>(want, regions[i]);
      ASSERT_NEAR(got[i], want, 1e-5) << i;
    }
  }
}

TEST(Lines, FindADarkLineAlongItsLengthAndNothingOnFlatGround) {
  // A slanted dark line two pixels wide on a light ground, with the flow along it everywhere.
  const ImageSize size{64, 48};
  const double angle = 0.4, c = std::cos(angle), s = std::sin(angle);
  std::vector<float> luma(size.pixels()), etf(2 * size.pixels());
  std::vector<double> distance(size.pixels());
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * size.width + x;
      distance[i] = std::fabs(-(x - 32) * s + (y - 24) * c);
      luma[i] = distance[i] < 1.0 ? 0.2f : 0.9f;
      etf[2 * i] = static_cast<float>(c);
      etf[2 * i + 1] = static_cast<float>(s);
    }
  LineOptions options;
  Graph graph;
  graph.emplace<HostBuffers>()
      .add("luma", luma)
      .add("etf", etf)
      .add("labels", std::vector<std::uint32_t>(size.pixels()));
  graph.emplace<LinesStage>(size, options);
  graph.emplace<LicStage>(size, LicOptions{flow_steps(options.sigma_m), 1.0f, false}, buffers::kLinesAcross,
                          buffers::kEtf, buffers::kLinesAlong);
  auto executor = run_all(graph);
  const auto along = read<float>(executor, "lines-along");
  for (int y = 12; y < 36; ++y)
    for (int x = 16; x < 48; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * size.width + x;
      const double darkness = along[i] < 0 ? -std::tanh(options.sharpness * along[i]) : 0.0;
      if (distance[i] < 0.5) {
        EXPECT_GT(darkness, 0.8) << "on the line at " << x << "," << y;
      }
      if (distance[i] > 8.0) {
        EXPECT_LT(darkness, 0.05) << "flat ground at " << x << "," << y;
      }
    }
}

}  // namespace
}  // namespace pastel::test
