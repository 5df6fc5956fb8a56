// The per-pixel stroke direction rule against a direct reading of it.
#include <cmath>

#include "pipeline/rng.hpp"
#include "pipeline/stages/directions_stage.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

TEST(Directions, FollowEachStylesRegionRule) {
  Fresh fresh;
  const ImageSize size{31, 19};
  const std::uint32_t regions = 5;
  std::vector<float> field(2 * size.pixels()), magnitude(size.pixels()), flow(4 * regions);
  std::vector<std::uint32_t> labels(size.pixels());
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    labels[i] = static_cast<std::uint32_t>(fresh.integer(0, regions - 1));
    magnitude[i] = fresh.uniform();
    if (fresh.uniform() < 0.2f) continue;  // some pixels have no direction of their own
    const float a = fresh.uniform(0.0f, 6.2831853f);
    field[2 * i] = std::cos(a);
    field[2 * i + 1] = std::sin(a);
  }
  for (std::uint32_t r = 0; r < regions; ++r) {
    const float a = fresh.uniform(0.0f, 3.14159f);
    flow[4 * r] = std::cos(a);
    flow[4 * r + 1] = std::sin(a);
    flow[4 * r + 2] = fresh.uniform();
    flow[4 * r + 3] = r % 2 == 0 ? 1.0f : 0.0f;
  }
  const float flat = 0.3f;
  const auto seed = static_cast<std::uint32_t>(fresh.integer(1, 1 << 30));
  for (const auto rule : {DirectionRule::Pastel, DirectionRule::Pencil, DirectionRule::Classic}) {
    Graph graph;
    graph.emplace<HostBuffers>()
        .add(buffers::kEtf, field)
        .add("magnitude", magnitude)
        .add("labels", labels)
        .add("region-flow", flow)
        .put(board::kRegionCount, regions);
    graph.emplace<DirectionsStage>(size, rule, buffers::kEtf, flat, seed);
    auto executor = run_all(graph);
    const auto direction = read<float>(executor, "direction");
    for (std::size_t i = 0; i < size.pixels(); ++i) {
      const bool defined = field[2 * i] != 0.0f || field[2 * i + 1] != 0.0f;
      const bool coherent = flow[4 * labels[i] + 3] != 0.0f;
      float want[2];
      if (rule == DirectionRule::Classic) {
        // Mao et al.'s: the region's dominant direction where it has one, else the region's seeded one.
        const float angle = 3.14159265f * rng::pastel_uniform(seed, PASTEL_STREAM_REGION_ANGLE, labels[i]);
        want[0] = coherent ? flow[4 * labels[i]] : std::cos(angle);
        want[1] = coherent ? flow[4 * labels[i] + 1] : std::sin(angle);
      } else {
        const bool use_region = rule == DirectionRule::Pastel ? (!defined || (magnitude[i] < flat && coherent))
                                                              : (!defined || coherent || magnitude[i] < flat);
        want[0] = use_region ? flow[4 * labels[i]] : field[2 * i];
        want[1] = use_region ? flow[4 * labels[i] + 1] : field[2 * i + 1];
      }
      ASSERT_NEAR(direction[2 * i], want[0], 1e-6f) << i;
      ASSERT_NEAR(direction[2 * i + 1], want[1], 1e-6f) << i;
      ASSERT_NEAR(std::hypot(direction[2 * i], direction[2 * i + 1]), 1.0, 1e-6);
    }
  }
}

}  // namespace
}  // namespace pastel::test
