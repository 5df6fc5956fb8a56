// The progressive Poisson-disk dart sequence and dart selection by rank.
#include <cmath>
#include <set>

#include "pipeline/dart_set.hpp"
#include "pipeline/rng.hpp"
#include "pipeline/stages/noise_stage.hpp"
#include "pipeline/stages/darts_stage.hpp"
#include "pipeline/stages/stroke_stage.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

double torus_distance(const Point& a, const Point& b, double tile) {
  double dx = std::fabs(a[0] - b[0]), dy = std::fabs(a[1] - b[1]);
  dx = std::min(dx, tile - dx);
  dy = std::min(dy, tile - dy);
  return std::hypot(dx, dy);
}

double min_distance(const std::vector<Point>& points, std::size_t prefix, double tile) {
  double best = tile;
  for (std::size_t i = 0; i < prefix; ++i)
    for (std::size_t j = i + 1; j < prefix; ++j) best = std::min(best, torus_distance(points[i], points[j], tile));
  return best;
}

TEST(Darts, EveryPrefixKeepsAMinimumDistanceProportionalToSqrtAreaOverK) {
  Fresh fresh;
  const double tile = 256.0;
  const int count = 2048;
  const auto sequence = progressive_poisson_sequence(count, static_cast<float>(tile), fresh.seed());
  ASSERT_EQ(sequence.size(), static_cast<std::size_t>(count));
  // Uniform random points would have a minimum distance near sqrt(area) / k, far below this bound; a
  // maximal Poisson-disk set reaches about 0.75 sqrt(area / k). Prefixes between powers of two inherit
  // at least the next power's spacing, hence 0.5 everywhere.
  for (std::size_t k = 2; k <= static_cast<std::size_t>(count); k = k < 64 ? k + 1 : k + k / 3) {
    const double spacing = std::sqrt(tile * tile / static_cast<double>(k));
    EXPECT_GE(min_distance(sequence, k, tile), 0.5 * spacing) << "prefix " << k;
  }
}

TEST(Darts, TheSameSeedGivesTheSameSequenceAndAnotherSeedAnother) {
  Fresh fresh;
  const auto a = progressive_poisson_sequence(300, 256.0f, fresh.seed());
  const auto b = progressive_poisson_sequence(300, 256.0f, fresh.seed());
  const auto c = progressive_poisson_sequence(300, 256.0f, fresh.seed() + 1);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

// Every count takes the first points of one sequence per (tile, seed): a new count builds nothing.
TEST(Darts, EveryCountIsAPrefixOfOneSequence) {
  Fresh fresh;
  const std::uint32_t seed = fresh.seed();
  const int counts[2] = {fresh.integer(100, 2000), fresh.integer(2001, 9000)};
  const auto positions_by_rank = [](const DartSet& set) {
    std::vector<Point> points(set.positions.size());
    for (std::size_t i = 0; i < set.positions.size(); ++i) points[set.ranks[i]] = set.positions[i];
    return points;
  };
  const auto shorter = positions_by_rank(dart_set(counts[0], 256, 16, seed));
  const auto longer = positions_by_rank(dart_set(counts[1], 256, 32, seed));
  ASSERT_EQ(shorter.size(), static_cast<std::size_t>(counts[0]));
  EXPECT_TRUE(std::equal(shorter.begin(), shorter.end(), longer.begin()));
  EXPECT_THROW(dart_set(256 * 256 + 1, 256, 16, seed), std::logic_error);
}

TEST(Darts, LayoutIsSortedByCellThenRank) {
  Fresh fresh;
  const auto& set = dart_set(900, 256, 32, fresh.seed());
  const int side = 256 / 32;
  ASSERT_EQ(set.cell_first.size(), static_cast<std::size_t>(side * side + 1));
  EXPECT_EQ(set.cell_first.back(), 900u);
  std::set<std::uint32_t> ranks(set.ranks.begin(), set.ranks.end());
  EXPECT_EQ(ranks.size(), 900u);
  for (int c = 0; c < side * side; ++c) {
    for (auto i = set.cell_first[c]; i < set.cell_first[c + 1]; ++i) {
      const auto& p = set.positions[i];
      ASSERT_EQ(static_cast<int>(p[1]) / 32 * side + static_cast<int>(p[0]) / 32, c);
      if (i > set.cell_first[c]) {
        ASSERT_LT(set.ranks[i - 1], set.ranks[i]);
      }
    }
  }
}

struct Selection {
  std::vector<std::uint32_t> ids;
  std::vector<std::uint32_t> ranges;
  DartGrid grid;
  std::uint32_t seed;
};

Selection select(ImageSize size, const std::vector<StrokeParams>& strokes, const std::vector<unsigned char>& map,
                 std::uint32_t seed) {
  const auto rows = stroke_rows(strokes);
  Selection selection{{}, {}, dart_grid(size.width, size.height, dart_layout(rows)), seed};
  Graph graph;
  graph.emplace<StrokeParametersStage>(size, rows, std::make_shared<const std::vector<unsigned char>>(map));
  graph.emplace<DartsStage>(size, selection.grid, seed);
  auto executor = run_all(graph);
  const auto count = executor.board().get(board::kDartCount);
  selection.ids = read<std::uint32_t>(executor, "dart-ids");
  selection.ids.resize(count);
  selection.ranges = read<std::uint32_t>(executor, "cell-ranges");
  return selection;
}

TEST(Darts, KeepsExactlyTheDartsWhoseRankIsUnderTheirRegionsDensity) {
  Fresh fresh;
  const ImageSize size{300, 270};  // two tiles by two, the last ones cut off
  std::vector<StrokeParams> strokes(2);
  strokes[0].length = 10; strokes[0].width = 2; strokes[0].density = 1.0f;
  strokes[1].length = 5; strokes[1].width = 3; strokes[1].density = 3.0f;
  std::vector<unsigned char> map(size.pixels());
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) map[y * size.width + x] = x < 120 ? 0 : 1;
  const auto selection = select(size, strokes, map, fresh.seed());
  const auto& layout = selection.grid.layout;
  const auto& set = dart_set(layout.per_tile, layout.tile, layout.cell, fresh.seed());
  const auto rows = stroke_rows(strokes);

  std::vector<std::uint32_t> want;
  std::size_t per_region[2] = {0, 0};
  for (std::size_t id = 0; id < selection.grid.candidates(); ++id) {
    const auto tile = id / layout.per_tile;
    const auto j = id % layout.per_tile;
    const double x = static_cast<double>(tile % selection.grid.tiles_x) * layout.tile + set.positions[j][0];
    const double y = static_cast<double>(tile / selection.grid.tiles_x) * layout.tile + set.positions[j][1];
    if (x >= size.width || y >= size.height) continue;
    const int region = map[static_cast<int>(y) * size.width + static_cast<int>(x)];
    if (set.ranks[j] < rows[region].values[6] * layout.tile * layout.tile) {
      want.push_back(static_cast<std::uint32_t>(id));
      per_region[region]++;
    }
  }
  EXPECT_EQ(selection.ids, want) << "kept darts, in candidate order";
  // Coverage: darts x rectangle area ≈ density x region area.
  EXPECT_NEAR(per_region[0] * 20.0 / (120.0 * size.height), 1.0, 0.1);
  EXPECT_NEAR(per_region[1] * 15.0 / (180.0 * size.height), 3.0, 0.3);
}

TEST(Darts, CellRangesPartitionTheKeptDartsByCell) {
  Fresh fresh;
  const ImageSize size{200, 130};
  std::vector<StrokeParams> strokes(1);
  strokes[0].length = 20; strokes[0].width = 4;
  const auto selection = select(size, strokes, std::vector<unsigned char>(size.pixels(), 0), fresh.seed());
  const auto& layout = selection.grid.layout;
  const auto& set = dart_set(layout.per_tile, layout.tile, layout.cell, fresh.seed());
  std::vector<int> owner(selection.ids.size(), -1);
  for (int cy = 0; cy < selection.grid.cells_y; ++cy)
    for (int cx = 0; cx < selection.grid.cells_x; ++cx) {
      const int cell = cy * selection.grid.cells_x + cx;
      for (auto k = selection.ranges[2 * cell]; k < selection.ranges[2 * cell + 1]; ++k) {
        ASSERT_LT(k, selection.ids.size());
        ASSERT_EQ(owner[k], -1) << "dart in two cells";
        owner[k] = cell;
        const auto id = selection.ids[k];
        const auto tile = id / layout.per_tile;
        const auto& p = set.positions[id % layout.per_tile];
        const int x = static_cast<int>(tile % selection.grid.tiles_x) * layout.tile + static_cast<int>(p[0]);
        const int y = static_cast<int>(tile / selection.grid.tiles_x) * layout.tile + static_cast<int>(p[1]);
        ASSERT_EQ(x / layout.cell, cx);
        ASSERT_EQ(y / layout.cell, cy);
      }
    }
  for (int o : owner) ASSERT_NE(o, -1) << "dart in no cell";
}

}  // namespace
}  // namespace pastel::test

namespace pastel::test {
namespace {

TEST(Darts, ShapesTakeCentreDirectionJitterAndSizeFromTheirRegion) {
  Fresh fresh;
  const ImageSize size{300, 140};
  std::vector<StrokeParams> strokes(2);
  strokes[0].length = 12; strokes[0].width = 3;
  strokes[1].length = 30; strokes[1].width = 5;
  std::vector<unsigned char> map(size.pixels());
  std::vector<float> direction(2 * size.pixels());
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * size.width + x;
      map[i] = y < 70 ? 0 : 1;
      const float a = 0.02f * x - 0.03f * y;
      direction[2 * i] = std::cos(a);
      direction[2 * i + 1] = std::sin(a);
    }
  const auto rows = stroke_rows(strokes);
  const auto grid = dart_grid(size.width, size.height, dart_layout(rows));
  const float jitter = fresh.uniform(0.0f, 0.5f);
  Graph graph;
  graph.emplace<HostBuffers>().add("direction", direction);
  graph.emplace<StrokeParametersStage>(size, rows, std::make_shared<const std::vector<unsigned char>>(map));
  graph.emplace<DartsStage>(size, grid, fresh.seed());
  graph.emplace<DartShapesStage>(size, grid, fresh.seed(), jitter);
  auto executor = run_all(graph);
  const auto count = executor.board().get(board::kDartCount);
  const auto ids = read<std::uint32_t>(executor, "dart-ids");
  const auto shape = read<float>(executor, "dart-shape");
  const auto extent = read<float>(executor, "dart-size");
  const auto& set = dart_set(grid.layout.per_tile, grid.layout.tile, grid.layout.cell, fresh.seed());
  ASSERT_GT(count, 100u);
  for (std::uint32_t k = 0; k < count; ++k) {
    const auto id = ids[k];
    const auto tile = id / grid.layout.per_tile;
    const auto& p = set.positions[id % grid.layout.per_tile];
    // In float, as the kernel adds them: a double sum can land on the other side of a pixel edge.
    const float x = static_cast<float>(tile % grid.tiles_x) * static_cast<float>(grid.layout.tile) + p[0];
    const float y = static_cast<float>(tile / grid.tiles_x) * static_cast<float>(grid.layout.tile) + p[1];
    ASSERT_NEAR(shape[4 * k], x, 1e-4);
    ASSERT_NEAR(shape[4 * k + 1], y, 1e-4);
    const std::size_t pixel = static_cast<std::size_t>(y) * size.width + static_cast<std::size_t>(x);
    const double u1 = rng::pastel_uniform(fresh.seed(), PASTEL_STREAM_DART_ANGLE, 2 * id);
    const double u2 = rng::pastel_uniform(fresh.seed(), PASTEL_STREAM_DART_ANGLE, 2 * id + 1);
    const double angle = std::atan2(direction[2 * pixel + 1], direction[2 * pixel]) +
                         jitter * std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
    ASSERT_NEAR(shape[4 * k + 2], std::cos(angle), 1e-4);
    ASSERT_NEAR(shape[4 * k + 3], std::sin(angle), 1e-4);
    const auto& row = rows[map[pixel]].values;
    ASSERT_EQ(extent[4 * k], 0.5f * row[0]);
    ASSERT_EQ(extent[4 * k + 1], 0.5f * row[1]);
    ASSERT_EQ(extent[4 * k + 2], row[7]);
  }
}

}  // namespace
}  // namespace pastel::test
