// Sobel, the Gaussian blur and the edge tangent flow against their oracles; ETF vectors are unit length.
#include <cmath>

#include "pipeline/stages/etf_stage.hpp"
#include "tests/oracles.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

// A smooth random field plus noise: edges of every orientation, and flat parts.
std::vector<float> random_luma(Fresh& fresh, ImageSize size) {
  std::vector<float> luma(size.pixels());
  const float fx = fresh.uniform(0.05f, 0.4f), fy = fresh.uniform(0.05f, 0.4f), phase = fresh.uniform(0, 6.28f);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      luma[y * size.width + x] = 0.5f + 0.3f * std::sin(fx * x + phase) * std::cos(fy * y) + fresh.uniform(-0.1f, 0.1f);
  return luma;
}

struct EtfRun {
  std::vector<float> blurred, gradient, magnitude, etf;
};

EtfRun run_etf(const std::vector<float>& luma, ImageSize size, EtfOptions options) {
  Graph graph;
  graph.emplace<HostBuffers>().add("luma", luma);
  graph.emplace<EtfStage>(size, options);
  auto executor = run_all(graph);
  return {read<float>(executor, "etf-blurred"), read<float>(executor, "gradient"), read<float>(executor, "magnitude"),
          read<float>(executor, "etf")};
}

TEST(Etf, BlurAndSobelMatchTheOracle) {
  Fresh fresh;
  // A random width too, so that rows end anywhere in the blur's 8-float strips.
  const ImageSize random_size{fresh.integer(9, 90), fresh.integer(9, 40)};
  for (ImageSize size : {ImageSize{1, 1}, ImageSize{5, 2}, ImageSize{37, 23}, random_size}) {
    const auto luma = random_luma(fresh, size);
    const auto run = run_etf(luma, size, {});
    const std::vector<double> luma_d(luma.begin(), luma.end());
    const auto blurred = oracle::gaussian_blur(luma_d, size, 1, 1.0);
    for (std::size_t i = 0; i < blurred.size(); ++i) ASSERT_NEAR(run.blurred[i], blurred[i], 1e-5);
    // Sobel of the device's own blur, so only the Sobel arithmetic is compared.
    const auto gradient = oracle::sobel(std::vector<double>(run.blurred.begin(), run.blurred.end()), size);
    for (std::size_t i = 0; i < gradient.size(); ++i) ASSERT_NEAR(run.gradient[i], gradient[i], 1e-5);
  }
}

TEST(Etf, MatchesTheOracleAndIsUnitLength) {
  Fresh fresh;
  // No iterations (the pencil styles): the normalized Sobel tangents, written without the padded planes.
  for (const auto& [size, iterations] :
       {std::pair{ImageSize{3, 4}, 0}, std::pair{ImageSize{29, 31}, 0}, std::pair{ImageSize{3, 4}, fresh.integer(1, 3)},
        std::pair{ImageSize{29, 31}, fresh.integer(1, 3)}, std::pair{ImageSize{64, 17}, fresh.integer(1, 3)}}) {
    EtfOptions options;
    options.radius = fresh.integer(2, 6);
    options.iterations = iterations;
    const auto run = run_etf(random_luma(fresh, size), size, options);
    const auto want = oracle::edge_tangent_flow(std::vector<double>(run.gradient.begin(), run.gradient.end()), size,
                                                options.radius, options.iterations, options.eta);
    std::size_t close = 0;
    for (std::size_t i = 0; i < size.pixels(); ++i) {
      const double x = run.etf[2 * i], y = run.etf[2 * i + 1];
      const double length = std::hypot(x, y);
      // A direction is either defined (unit) or absent (zero): nothing in between.
      ASSERT_TRUE(std::fabs(length - 1.0) < 1e-5 || length == 0.0) << "pixel " << i << " length " << length;
      if (std::hypot(x - want[i][0], y - want[i][1]) < 1e-3) ++close;
    }
    // Float versus double can only flip a direction where the weighted sum nearly cancels.
    EXPECT_GE(close, size.pixels() * 995 / 1000) << size.width << "x" << size.height;
  }
}

TEST(Etf, AlignsTangentsAlongAStraightEdge) {
  const ImageSize size{40, 40};
  std::vector<float> luma(size.pixels());
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) luma[y * size.width + x] = x < 20 ? 0.2f : 0.8f;
  const auto run = run_etf(luma, size, {});
  // Across a vertical edge the tangent is vertical.
  for (int y = 5; y < 35; ++y) {
    const std::size_t i = static_cast<std::size_t>(y) * size.width + 20;
    EXPECT_NEAR(std::fabs(run.etf[2 * i + 1]), 1.0, 1e-4);
  }
}

}  // namespace
}  // namespace pastel::test
