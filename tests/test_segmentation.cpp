// Felzenszwalb-Huttenlocher on the device (blur, edge keys, radix sort) plus the host union-find equals the
// sequential oracle exactly under the documented tie rule: edges ordered by (quantized weight, edge id).
#include <algorithm>
#include <cmath>
#include <set>

#include "pipeline/region_statistics.hpp"
#include "pipeline/stages/segment_stage.hpp"
#include "pipeline/styles.hpp"
#include "tests/oracles.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

// Blocks of random 8-bit colours plus 8-bit noise: many exactly tied edge weights, as in real photos.
std::vector<float> blocky_rgba(Fresh& fresh, ImageSize size, int block) {
  std::vector<float> rgba(4 * size.pixels(), 1.0f);
  std::vector<std::array<int, 3>> colours(static_cast<std::size_t>((size.width / block + 1) * (size.height / block + 1)));
  for (auto& c : colours) c = {fresh.integer(0, 255), fresh.integer(0, 255), fresh.integer(0, 255)};
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const auto& c = colours[static_cast<std::size_t>((y / block) * (size.width / block + 1) + x / block)];
      for (int k = 0; k < 3; ++k) {
        const int v = std::clamp(c[k] + fresh.integer(-6, 6), 0, 255);
        rgba[4 * (static_cast<std::size_t>(y) * size.width + x) + k] = static_cast<float>(v) / 255.0f;
      }
    }
  return rgba;
}

struct SegmentRun {
  std::vector<float> blurred;
  std::vector<std::uint32_t> keys, sorted_keys, sorted_ids, labels;
  std::vector<unsigned char> boundaries;
  std::uint32_t regions = 0;
  std::shared_ptr<const RegionTable> table;
};

SegmentRun run_segmentation(const std::vector<float>& rgba, ImageSize size, const SegmentOptions& options) {
  Graph graph;
  std::vector<float> luma(size.pixels(), 0.5f), gradient(2 * size.pixels(), 0.0f);
  graph.emplace<HostBuffers>().add("rgb", rgba).add("luma", luma).add("gradient", gradient);
  graph.emplace<SegmentBlurStage>(size, options);
  graph.emplace<SegmentEdgesStage>(size, options);
  graph.emplace<SegmentSortStage>(size);
  graph.emplace<SegmentUnionFindStage>(size, options);
  graph.emplace<SegmentRegionsStage>(size, options);
  auto executor = run_all(graph);
  SegmentRun run;
  run.blurred = read<float>(executor, "segment-blurred");
  run.keys = read<std::uint32_t>(executor, "edge-keys");
  run.sorted_keys = read<std::uint32_t>(executor, "sorted-keys");
  run.sorted_ids = read<std::uint32_t>(executor, "sorted-ids");
  run.labels = read<std::uint32_t>(executor, "labels");
  run.boundaries = read<unsigned char>(executor, "boundaries");
  run.regions = executor.board().get(board::kRegionCount);
  run.table = executor.board().get(board::kRegions);
  return run;
}

TEST(Segmentation, BlurMatchesScipyStyleOracle) {
  Fresh fresh;
  const ImageSize size{23, 9};
  const auto rgba = blocky_rgba(fresh, size, 4);
  SegmentOptions options;
  options.sigma = fresh.uniform(0.5f, 2.0f);
  const auto run = run_segmentation(rgba, size, options);
  const auto want = oracle::gaussian_blur(std::vector<double>(rgba.begin(), rgba.end()), size, 4, options.sigma);
  for (std::size_t i = 0; i < want.size(); ++i) ASSERT_NEAR(run.blurred[i], want[i], 1e-5) << i;
}

TEST(Segmentation, EqualsTheSequentialOracleExactly) {
  Fresh fresh;
  for (ImageSize size : {ImageSize{1, 1}, ImageSize{2, 1}, ImageSize{1, 5}, ImageSize{17, 13}, ImageSize{96, 71}}) {
    SegmentOptions options;
    options.k = fresh.uniform(50.0f, 800.0f);
    options.min_size = fresh.integer(1, 40);
    const auto rgba = blocky_rgba(fresh, size, fresh.integer(3, 12));
    const auto run = run_segmentation(rgba, size, options);
    const auto want = oracle::felzenszwalb(run.blurred, size, options.k, options.min_size, options.key_scale);
    ASSERT_EQ(run.keys, want.keys) << "edge keys, " << size.width << "x" << size.height;
    ASSERT_EQ(run.sorted_ids, want.order) << "sort order";
    std::vector<std::uint32_t> want_sorted_keys;
    for (auto e : want.order) want_sorted_keys.push_back(want.keys[e]);
    ASSERT_EQ(run.sorted_keys, want_sorted_keys);
    EXPECT_EQ(run.regions, want.regions);
    EXPECT_EQ(run.labels, want.labels) << "labels (compact, raster order of first pixel)";
  }
}

// A reduced segmentation (the pencil default's) is the sequential oracle's on the box-reduced photo, with k
// and the minimum size divided by the box area, each label carried back to its box's pixels.
TEST(Segmentation, ReducedIsTheOracleOnTheReducedPhotoCarriedBack) {
  Fresh fresh;
  for (int factor : {2, 3}) {
    const ImageSize size{fresh.integer(40, 70), fresh.integer(30, 50)};
    SegmentOptions options;
    options.k = fresh.uniform(200.0f, 800.0f);
    options.min_size = fresh.integer(4, 60);
    options.reduction = factor;
    const auto rgba = blocky_rgba(fresh, size, fresh.integer(6, 12));
    Graph graph;
    std::vector<float> luma(size.pixels(), 0.5f), gradient(2 * size.pixels(), 0.0f);
    graph.emplace<HostBuffers>().add("rgb", rgba).add("luma", luma).add("gradient", gradient);
    add_segmentation(graph, size, options, [] {});
    auto executor = run_all(graph);
    const auto labels = read<std::uint32_t>(executor, "labels");
    const auto blurred = read<float>(executor, "segment-blurred");
    const ImageSize small{(size.width + factor - 1) / factor, (size.height + factor - 1) / factor};
    // The box reduction, then the blur, in plain loops.
    std::vector<double> reduced(4 * small.pixels(), 0.0);
    for (int v = 0; v < small.height; ++v)
      for (int u = 0; u < small.width; ++u) {
        int n = 0;
        for (int y = v * factor; y < std::min(size.height, (v + 1) * factor); ++y)
          for (int x = u * factor; x < std::min(size.width, (u + 1) * factor); ++x, ++n)
            for (int c = 0; c < 4; ++c) reduced[4 * (static_cast<std::size_t>(v) * small.width + u) + c] += rgba[4 * (static_cast<std::size_t>(y) * size.width + x) + c];
        for (int c = 0; c < 4; ++c) reduced[4 * (static_cast<std::size_t>(v) * small.width + u) + c] /= n;
      }
    const auto want_blur = oracle::gaussian_blur(reduced, small, 4, options.sigma);
    ASSERT_EQ(blurred.size(), want_blur.size());
    for (std::size_t i = 0; i < want_blur.size(); ++i) ASSERT_NEAR(blurred[i], want_blur[i], 1e-5) << i;
    const float area = static_cast<float>(factor * factor);
    const auto want = oracle::felzenszwalb(blurred, small, options.k / area,
                                           std::max(1, static_cast<int>(std::lround(static_cast<float>(options.min_size) / area))),
                                           options.key_scale);
    EXPECT_EQ(executor.board().get(board::kRegionCount), want.regions);
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x)
        ASSERT_EQ(labels[static_cast<std::size_t>(y) * size.width + x],
                  want.labels[static_cast<std::size_t>(y / factor) * small.width + x / factor]) << x << "," << y;
  }
}

TEST(Segmentation, LabelsAreCompactAndTheTableAddsUp) {
  Fresh fresh;
  const ImageSize size{61, 47};
  const auto run = run_segmentation(blocky_rgba(fresh, size, 9), size, {});
  std::set<std::uint32_t> seen(run.labels.begin(), run.labels.end());
  ASSERT_EQ(seen.size(), run.regions);
  EXPECT_EQ(*seen.rbegin(), run.regions - 1);
  std::uint32_t total = 0;
  for (std::uint32_t r = 0; r < run.regions; ++r) {
    const auto& region = run.table->regions[r];
    total += region.pixels;
    EXPECT_GE(region.pixels, 50u) << "min_size pass";
  }
  EXPECT_EQ(total, size.pixels());
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const auto& box = run.table->regions[run.labels[y * size.width + x]].bbox;
      ASSERT_TRUE(x >= box[0] && x <= box[2] && y >= box[1] && y <= box[3]);
    }
}

TEST(Segmentation, BoundariesMarkLabelChanges) {
  Fresh fresh;
  const ImageSize size{40, 30};
  const auto run = run_segmentation(blocky_rgba(fresh, size, 7), size, {});
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const auto l = run.labels[y * size.width + x];
      bool edge = false;
      if (x > 0) edge |= run.labels[y * size.width + x - 1] != l;
      if (x + 1 < size.width) edge |= run.labels[y * size.width + x + 1] != l;
      if (y > 0) edge |= run.labels[(y - 1) * size.width + x] != l;
      if (y + 1 < size.height) edge |= run.labels[(y + 1) * size.width + x] != l;
      ASSERT_EQ(run.boundaries[y * size.width + x] != 0, edge);
    }
}

TEST(Segmentation, FindsPlantedQuadrants) {
  Fresh fresh;
  const ImageSize size{64, 48};
  std::vector<float> rgba(4 * size.pixels(), 1.0f);
  const float colours[4][3] = {{0.9f, 0.1f, 0.1f}, {0.1f, 0.8f, 0.2f}, {0.1f, 0.2f, 0.9f}, {0.9f, 0.9f, 0.2f}};
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const int q = (y >= 24 ? 2 : 0) + (x >= 32 ? 1 : 0);
      for (int c = 0; c < 3; ++c) rgba[4 * (y * size.width + x) + c] = colours[q][c] + fresh.uniform(-0.01f, 0.01f);
    }
  // The blur leaves 1-2 pixel strips of in-between colour along the seams; a min_size above their size
  // folds them into a neighbour, so only the seams may disagree with the planted quadrants.
  SegmentOptions options;
  options.min_size = 200;
  const auto run = run_segmentation(rgba, size, options);
  ASSERT_EQ(run.regions, 4u);
  std::size_t counts[4][4] = {};
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) counts[run.labels[y * size.width + x]][(y >= 24 ? 2 : 0) + (x >= 32 ? 1 : 0)]++;
  std::size_t agree = 0;
  std::set<int> majorities;
  for (auto& row : counts) {
    const auto best = std::max_element(row, row + 4);
    majorities.insert(static_cast<int>(best - row));
    agree += *best;
  }
  EXPECT_EQ(majorities.size(), 4u) << "each region is mostly a different quadrant";
  EXPECT_GE(agree, size.pixels() - 2 * (64 + 48));
}

TEST(RegionDirections, StripesGiveACoherentRegionAlongThem) {
  // Sun & Huang's rule: a region of parallel stripes has low spread and the stripes' direction.
  const ImageSize size{32, 32};
  std::vector<std::uint32_t> labels(size.pixels(), 0);
  std::vector<float> rgb(4 * size.pixels(), 0.5f), luma(size.pixels(), 0.5f), gradient(2 * size.pixels());
  const double angle = 0.6;  // gradient direction; stripes run perpendicular to it
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    const double sign = (i % 3 == 0) ? -1.0 : 1.0;  // both sides of a stripe: opposite gradients
    gradient[2 * i] = static_cast<float>(sign * std::cos(angle));
    gradient[2 * i + 1] = static_cast<float>(sign * std::sin(angle));
  }
  SegmentOptions options;
  const auto table = region_statistics(labels, 1, size, rgb.data(), luma.data(), gradient.data(), options);
  const auto& region = table.regions[0];
  EXPECT_TRUE(region.coherent);
  EXPECT_NEAR(region.spread, 0.0, 1e-6);
  // The stroke direction is the tangent, perpendicular to the gradient (either sign).
  const double dot = region.direction[0] * std::cos(angle) + region.direction[1] * std::sin(angle);
  EXPECT_NEAR(dot, 0.0, 1e-5);
  // Sun & Huang's D_i/m_i of the raw vectors: large here, since the signs alternate.
  EXPECT_GT(region.sobel_variance, 0.5);
}

TEST(RegionDirections, RandomDirectionsAreIncoherent) {
  Fresh fresh;
  const ImageSize size{32, 32};
  std::vector<std::uint32_t> labels(size.pixels(), 0);
  std::vector<float> rgb(4 * size.pixels(), 0.5f), luma(size.pixels(), 0.5f), gradient(2 * size.pixels());
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    const float a = fresh.uniform(0.0f, 6.2831853f);
    gradient[2 * i] = std::cos(a);
    gradient[2 * i + 1] = std::sin(a);
  }
  const auto table = region_statistics(labels, 1, size, rgb.data(), luma.data(), gradient.data(), SegmentOptions{});
  EXPECT_FALSE(table.regions[0].coherent);
  EXPECT_GT(table.regions[0].spread, 0.9);
}

}  // namespace
}  // namespace pastel::test
