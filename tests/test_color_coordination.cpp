// Stochastic colour coordination (pastel paper eqs. 2-3) and the layer assignment by saturation.
#include <cmath>

#include "pipeline/stages/noise_stage.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

struct Coordinated {
  std::vector<float> colours;  // (r, g, b, layer) per dart
};

// Every dart samples the same colour `c`.
Coordinated coordinate(const std::array<float, 3>& c, std::size_t darts, ColorCoordination options, int layers,
                       std::uint32_t seed) {
  const ImageSize size{static_cast<int>(darts), 1};
  std::vector<std::uint32_t> ids(darts);
  std::vector<float> shape(4 * darts), rgb(4 * darts);
  for (std::size_t k = 0; k < darts; ++k) {
    ids[k] = static_cast<std::uint32_t>(k);
    shape[4 * k] = static_cast<float>(k) + 0.5f;
    shape[4 * k + 1] = 0.5f;
    for (int ch = 0; ch < 3; ++ch) rgb[4 * k + ch] = c[ch];
  }
  Graph graph;
  graph.emplace<HostBuffers>().add("dart-ids", ids).add("dart-shape", shape).add("rgb", rgb).put(board::kDartCount, static_cast<std::uint32_t>(darts));
  graph.emplace<ColorCoordinationStage>(size, layers, options, seed);
  auto executor = run_all(graph);
  return {read<float>(executor, "dart-color")};
}

TEST(ColorCoordination, LighterVariantHasExpectation2cMinusCSquared) {
  Fresh fresh;
  const std::array<float, 3> c{fresh.uniform(0.05f, 0.95f), fresh.uniform(0.05f, 0.95f), fresh.uniform(0.05f, 0.95f)};
  const std::size_t n = 40000;
  const auto result = coordinate(c, n, {1.0f, false, true}, 2, fresh.seed());
  double sum[3] = {0, 0, 0};
  for (std::size_t k = 0; k < n; ++k) {
    for (int ch = 0; ch < 3; ++ch) {
      const float v = result.colours[4 * k + ch];
      // Eq. 3: every channel is either kept or raised to 1.
      ASSERT_TRUE(v == c[ch] || v == 1.0f);
      sum[ch] += v;
    }
    // One γ for all channels: if a channel is raised, every larger channel is raised too.
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (c[a] < c[b] && result.colours[4 * k + a] == 1.0f && c[a] != 1.0f) {
          ASSERT_EQ(result.colours[4 * k + b], 1.0f);
        }
  }
  for (int ch = 0; ch < 3; ++ch) {
    const double want = 2.0 * c[ch] - c[ch] * c[ch];
    // Four standard errors of a [0,1] variable over n darts.
    EXPECT_NEAR(sum[ch] / n, want, 4.0 * 0.5 / std::sqrt(static_cast<double>(n))) << "channel " << ch;
  }
}

TEST(ColorCoordination, DarkerVariantHasExpectationCSquared) {
  Fresh fresh;
  const std::array<float, 3> c{fresh.uniform(0.05f, 0.95f), fresh.uniform(0.05f, 0.95f), fresh.uniform(0.05f, 0.95f)};
  const std::size_t n = 40000;
  const auto result = coordinate(c, n, {1.0f, true, true}, 2, fresh.seed());
  for (int ch = 0; ch < 3; ++ch) {
    double sum = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const float v = result.colours[4 * k + ch];
      ASSERT_TRUE(v == c[ch] || v == 0.0f);
      sum += v;
    }
    EXPECT_NEAR(sum / n, c[ch] * c[ch], 4.0 * 0.5 / std::sqrt(static_cast<double>(n)));
  }
}

TEST(ColorCoordination, StrengthIsTheShareOfCoordinatedDarts) {
  Fresh fresh;
  const float strength = fresh.uniform(0.2f, 0.8f);
  const std::array<float, 3> c{0.6f, 0.6f, 0.6f};
  const std::size_t n = 40000;
  const auto result = coordinate(c, n, {strength, false, true}, 1, fresh.seed());
  double sum = 0;
  for (std::size_t k = 0; k < n; ++k) sum += result.colours[4 * k];
  const double want = strength * (2 * 0.6 - 0.36) + (1 - strength) * 0.6;
  EXPECT_NEAR(sum / n, want, 4.0 * 0.5 / std::sqrt(static_cast<double>(n)));
}

TEST(ColorCoordination, LayerFollowsSaturationWithTheChosenOrder) {
  Fresh fresh;
  const std::size_t n = 2000;
  for (bool on_top : {true, false}) {
    for (const auto& c : {std::array<float, 3>{0.9f, 0.1f, 0.1f}, std::array<float, 3>{0.5f, 0.45f, 0.4f}}) {
      const int layers = 3;
      const auto result = coordinate(c, n, {fresh.uniform(), false, on_top}, layers, fresh.seed());
      for (std::size_t k = 0; k < n; ++k) {
        const float* v = &result.colours[4 * k];
        const float hi = std::max({v[0], v[1], v[2]}), lo = std::min({v[0], v[1], v[2]});
        const float saturation = hi > 0 ? (hi - lo) / hi : 0;
        int band = std::min(static_cast<int>(saturation * layers), layers - 1);
        if (!on_top) band = layers - 1 - band;
        ASSERT_EQ(static_cast<int>(v[3]), band);
      }
    }
  }
}

TEST(ColorCoordination, SameSeedSameColoursOtherSeedOthers) {
  Fresh fresh;
  const std::array<float, 3> c{0.3f, 0.5f, 0.7f};
  const auto a = coordinate(c, 500, {}, 2, fresh.seed());
  const auto b = coordinate(c, 500, {}, 2, fresh.seed());
  const auto other = coordinate(c, 500, {}, 2, fresh.seed() ^ 0x5a5a5a5au);
  EXPECT_EQ(a.colours, b.colours);
  EXPECT_NE(a.colours, other.colours);
}

}  // namespace
}  // namespace pastel::test
