// Layered rendering: the participating-media closed form of §5.2, alpha blending, the paper.
#include <algorithm>
#include <cmath>

#include "pipeline/rng.hpp"
#include "pipeline/stages/composite_stage.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

std::vector<float> composite(const std::vector<float>& filtered, const std::vector<float>& paper, ImageSize size,
                             int layers, CompositeOptions options) {
  Graph graph;
  graph.emplace<HostBuffers>().add("filtered", filtered).add("paper", paper);
  graph.emplace<CompositeStage>(size, layers, options);
  auto executor = run_all(graph);
  return read<float>(executor, "picture");
}

TEST(Composite, ThreeLayersMatchThePapersClosedForm) {
  Fresh fresh;
  const ImageSize size{17, 11};
  const auto n = size.pixels();
  std::vector<float> filtered = fresh.floats(4 * n * 3), paper = fresh.floats(n);
  for (const auto mode : {Compositing::Media, Compositing::Alpha}) {
    CompositeOptions options;
    options.mode = mode;
    options.paper_color = {0, 0, 0};  // the paper's expansion has no paper term
    options.grain = 0;
    const auto got = composite(filtered, paper, size, 3, options);
    for (std::size_t i = 0; i < n; ++i) {
      const float* l1 = &filtered[4 * i];
      const float* l2 = &filtered[4 * (n + i)];
      const float* l3 = &filtered[4 * (2 * n + i)];
      const double d1 = l1[3], d2 = l2[3], d3 = l3[3];
      for (int c = 0; c < 3; ++c) {
        const double want = mode == Compositing::Media
            ? d3 * l3[c] + std::pow(1 - d3, 2) * d2 * l2[c] + std::pow(1 - d3, 2) * std::pow(1 - d2, 2) * d1 * l1[c]
            : d3 * l3[c] + (1 - d3) * d2 * l2[c] + (1 - d3) * (1 - d2) * d1 * l1[c];
        ASSERT_NEAR(got[4 * i + c], want, 1e-5);
      }
    }
  }
}

TEST(Composite, CharcoalGivesTheLayersToneByCoverageOfThePapersTooth) {
  Fresh fresh;
  const ImageSize size{23, 13};
  const auto n = size.pixels();
  std::vector<float> filtered = fresh.floats(4 * n), paper = fresh.floats(n);
  CompositeOptions options;
  options.charcoal = true;
  options.grain = fresh.uniform(0.0f, 0.5f);
  const auto got = composite(filtered, paper, size, 1, options);
  const double luma[3] = {0.299, 0.587, 0.114}, black[3] = {0.06, 0.06, 0.07};
  for (std::size_t i = 0; i < n; ++i) {
    double bare[3], bare_luma = 0.0, layer_luma = 0.0, black_luma = 0.0;
    for (int c = 0; c < 3; ++c) {
      bare[c] = options.paper_color[c] * (1 - options.paper_texture * (1 - paper[i]));
      bare_luma += luma[c] * bare[c];
      layer_luma += luma[c] * filtered[4 * i + c];
      black_luma += luma[c] * black[c];
    }
    const double density = std::clamp<double>(filtered[4 * i + 3], 0, 1);
    const double tone = density * layer_luma + (1 - density) * bare_luma;
    const double need = std::clamp((bare_luma - tone) / (bare_luma - black_luma), 0.0, 1.0);
    const double pressed = need * std::sqrt(need);
    const double covered = std::clamp(pressed + options.grain * 8 * pressed * (1 - pressed) * (paper[i] - 0.5), 0.0, 1.0);
    for (int c = 0; c < 3; ++c) ASSERT_NEAR(got[4 * i + c], bare[c] + covered * (black[c] - bare[c]), 1e-5) << i;
  }
  // Without grain, a darker layer always gives a darker picture.
  options.grain = 0.0f;
  std::vector<float> ramp(4 * n, 1.0f);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) ramp[4 * i + c] = 1.0f - static_cast<float>(i) / n;
  const std::vector<float> flat(n, 0.5f);
  const auto shades = composite(ramp, flat, size, 1, options);
  for (std::size_t i = 1; i < n; ++i) ASSERT_LE(shades[4 * i], shades[4 * (i - 1)] + 1e-6f) << i;
}

TEST(Composite, BarePaperShowsWhereNoPigmentLies) {
  Fresh fresh;
  const ImageSize size{9, 7};
  const auto n = size.pixels();
  std::vector<float> filtered(4 * n * 2, 0.0f), paper = fresh.floats(n);
  CompositeOptions options;
  options.paper_color = {fresh.uniform(), fresh.uniform(), fresh.uniform()};
  options.paper_texture = fresh.uniform(0, 0.5f);
  const auto got = composite(filtered, paper, size, 2, options);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      ASSERT_NEAR(got[4 * i + c], options.paper_color[c] * (1 - options.paper_texture * (1 - paper[i])), 1e-5);
    }
}

// The paper's value noise, written out plainly.
double paper_oracle(std::uint32_t seed, int x, int y) {
  const auto lattice = [&](std::uint32_t octave, int ix, int iy) {
    return static_cast<double>(rng::pastel_uniform(
        seed, PASTEL_STREAM_PAPER,
        rng::pastel_mix(octave * 0x632be5abu ^ static_cast<std::uint32_t>(ix)) ^ (static_cast<std::uint32_t>(iy) * 0x85ebca6bu)));
  };
  const auto noise = [&](std::uint32_t octave, double px, double py, double scale) {
    const double gx = px / scale, gy = py / scale;
    const int ix = static_cast<int>(std::floor(gx)), iy = static_cast<int>(std::floor(gy));
    double fx = gx - ix, fy = gy - iy;
    fx = fx * fx * (3 - 2 * fx);
    fy = fy * fy * (3 - 2 * fy);
    const double top = lattice(octave, ix, iy) * (1 - fx) + lattice(octave, ix + 1, iy) * fx;
    const double bottom = lattice(octave, ix, iy + 1) * (1 - fx) + lattice(octave, ix + 1, iy + 1) * fx;
    return top * (1 - fy) + bottom * fy;
  };
  return 0.6 * noise(1, x * 0.8, y, 2.0) + 0.4 * noise(2, x * 0.7, y, 9.0);
}

TEST(Composite, PaperHeightIsSeededAndCentred) {
  Fresh fresh;
  const auto height = [&](ImageSize size, std::uint32_t seed) {
    Graph graph;
    graph.emplace<PaperStage>(size, seed);
    auto executor = run_all(graph);
    return read<float>(executor, "paper");
  };
  // Widths that end anywhere in the kernel's 8-pixel strips, one narrower than a strip.
  for (const ImageSize narrow : {ImageSize{5, 3}, ImageSize{fresh.integer(9, 23), 4}}) {
    const auto paper = height(narrow, fresh.seed());
    for (int y = 0; y < narrow.height; ++y)
      for (int x = 0; x < narrow.width; ++x)
        ASSERT_NEAR(paper[y * narrow.width + x], paper_oracle(fresh.seed(), x, y), 1e-5) << narrow.width;
  }
  const ImageSize size{fresh.integer(121, 136), 96};
  const auto a = height(size, fresh.seed());
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) ASSERT_NEAR(a[y * size.width + x], paper_oracle(fresh.seed(), x, y), 1e-5);
  EXPECT_EQ(a, height(size, fresh.seed()));
  EXPECT_NE(a, height(size, fresh.seed() + 1));
  double mean = 0;
  for (float v : a) {
    ASSERT_GE(v, 0.0f);
    ASSERT_LE(v, 1.0f);
    mean += v;
  }
  EXPECT_NEAR(mean / a.size(), 0.5, 0.05);
}

}  // namespace
}  // namespace pastel::test
