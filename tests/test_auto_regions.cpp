// The automatic region map: its kernels against plain C++ readings, the merge's partition properties, the
// stroke rule's monotonicity, and the whole analysis on synthetic photos and on every device.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <queue>
#include <set>

#include "pipeline/auto_regions.hpp"
#include "pipeline/region_merge.hpp"
#include "pipeline/stages/reduce_stage.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

std::vector<float> random_rgba(Fresh& fresh, std::size_t pixels) {
  auto rgba = fresh.floats(4 * pixels);
  for (std::size_t i = 0; i < pixels; ++i) rgba[4 * i + 3] = 1.0f;
  return rgba;
}

TEST(AutoRegionKernels, DownscaleAveragesEachBox) {
  Fresh fresh;
  const ImageSize size{37, 23};
  const int factor = 4;
  const auto rgba = random_rgba(fresh, size.pixels());
  Graph graph;
  graph.emplace<HostBuffers>().add("rgb", rgba);
  const auto& stage = graph.emplace<ReduceStage>(size, factor, buffers::kAnalysisRgb);
  const ImageSize small = stage.small_size();
  ASSERT_EQ(small.width, 10);
  ASSERT_EQ(small.height, 6);
  auto executor = run_all(graph);
  const auto got = read<float>(executor, "analysis-rgb");
  for (int v = 0; v < small.height; ++v) {
    for (int u = 0; u < small.width; ++u) {
      for (int c = 0; c < 4; ++c) {
        double sum = 0.0;
        int n = 0;
        for (int y = v * factor; y < std::min(size.height, (v + 1) * factor); ++y)
          for (int x = u * factor; x < std::min(size.width, (u + 1) * factor); ++x, ++n)
            sum += rgba[4 * (static_cast<std::size_t>(y) * size.width + x) + c];
        ASSERT_NEAR(got[4 * (static_cast<std::size_t>(v) * small.width + u) + c], sum / n, 1e-5) << u << "," << v;
      }
    }
  }
}

// CIE L*a*b* (D65) of an sRGB colour, in double precision.
std::array<double, 3> srgb_to_lab(const float* rgb) {
  double linear[3];
  for (int c = 0; c < 3; ++c) {
    const double v = rgb[c];
    linear[c] = v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
  }
  const double xyz[3] = {(0.412453 * linear[0] + 0.357580 * linear[1] + 0.180423 * linear[2]) / 0.950456,
                         0.212671 * linear[0] + 0.715160 * linear[1] + 0.072169 * linear[2],
                         (0.019334 * linear[0] + 0.119193 * linear[1] + 0.950227 * linear[2]) / 1.088754};
  double f[3];
  for (int c = 0; c < 3; ++c) f[c] = xyz[c] > 0.008856 ? std::cbrt(xyz[c]) : 7.787 * xyz[c] + 16.0 / 116.0;
  return {116.0 * f[1] - 16.0, 500.0 * (f[0] - f[1]), 200.0 * (f[1] - f[2])};
}

TEST(AutoRegionKernels, PixelFeaturesFollowTheirDefinitions) {
  Fresh fresh;
  const ImageSize size{41, 29};
  const auto rgba = random_rgba(fresh, size.pixels());
  const auto gradient = fresh.floats(2 * size.pixels(), -0.4f, 0.4f);
  Graph graph;
  graph.emplace<HostBuffers>().add("rgb", rgba).add("gradient", gradient);
  graph.emplace<PixelFeaturesStage>(size);
  auto executor = run_all(graph);
  const auto got = read<float>(executor, "pixel-features");
  cv::Mat rgb(size.height, size.width, CV_32FC3), lab;
  for (std::size_t i = 0; i < size.pixels(); ++i)
    for (int c = 0; c < 3; ++c) rgb.ptr<float>()[3 * i + c] = rgba[4 * i + c];
  cv::cvtColor(rgb, lab, cv::COLOR_RGB2Lab);  // OpenCV's float conversion: sRGB gamma, D65
  int skin_pixels = 0;
  double opencv_difference = 0.0;
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    const float* f = &got[8 * i];
    double norm = 0.0;
    const auto want = srgb_to_lab(&rgba[4 * i]);
    for (int c = 0; c < 3; ++c) {
      ASSERT_NEAR(f[c], want[c], 2e-3) << "pixel " << i << " channel " << c;
      // OpenCV interpolates the conversion from tables: the same conversion within its error, which over a
      // million random colours reaches 0.61 in a* (mean 0.075).
      ASSERT_NEAR(f[c], lab.ptr<float>()[3 * i + c], 1.0) << "pixel " << i << " channel " << c;
      opencv_difference += std::fabs(f[c] - lab.ptr<float>()[3 * i + c]);
      norm += f[c] * f[c];
    }
    ASSERT_NEAR(f[3], norm, 1e-4 * norm + 1e-3);
    const double gx = gradient[2 * i], gy = gradient[2 * i + 1];
    const double energy = gx * gx + gy * gy;
    ASSERT_NEAR(f[4], energy, 1e-6);
    const double threshold = kFeatureEdgeThreshold * kFeatureEdgeThreshold;
    if (std::fabs(energy - threshold) > 1e-5) {
      ASSERT_EQ(f[5], energy > threshold ? 1.0f : 0.0f);
    }
    // Chai & Ngan's box, on 8-bit YCbCr.
    const double r = 255 * rgba[4 * i], g = 255 * rgba[4 * i + 1], b = 255 * rgba[4 * i + 2];
    const double y = 0.299 * r + 0.587 * g + 0.114 * b;
    const double cr = 0.713 * (r - y) + 128, cb = 0.564 * (b - y) + 128;
    const auto inside = [](double v, double lo, double hi, double margin) {
      return v >= lo + margin && v <= hi - margin;
    };
    const bool skin = inside(cr, 133, 173, 0) && inside(cb, 77, 127, 0) && y > 40;
    const bool clear = !inside(cr, 133, 173, -1e-3) || inside(cr, 133, 173, 1e-3);
    const bool clear_cb = !inside(cb, 77, 127, -1e-3) || inside(cb, 77, 127, 1e-3);
    if (clear && clear_cb && std::fabs(y - 40) > 1e-3) {
      ASSERT_EQ(f[6], skin ? 1.0f : 0.0f) << "pixel " << i;
    }
    skin_pixels += f[6] > 0.5f;
  }
  EXPECT_GT(skin_pixels, 0) << "random colours include some skin tones";
  EXPECT_LT(opencv_difference / (3.0 * size.pixels()), 0.15);
}

TEST(AutoRegionKernels, UpsamplingTakesTheNearestColourAmongTheFourAround) {
  Fresh fresh;
  const ImageSize size{53, 38};
  const int factor = 3;
  const ImageSize small{(size.width + factor - 1) / factor, (size.height + factor - 1) / factor};
  const std::uint32_t regions = 7;
  auto map = std::make_shared<CoarseRegionMap>();
  map->small = small;
  map->factor = factor;
  for (std::size_t i = 0; i < small.pixels(); ++i)
    map->labels.push_back(static_cast<std::uint32_t>(fresh.integer(0, regions - 1)));
  map->colors = random_rgba(fresh, regions);
  for (std::uint32_t r = 0; r < regions; ++r) map->rows.push_back(static_cast<unsigned char>(fresh.integer(1, 200)));
  const auto rgba = random_rgba(fresh, size.pixels());
  Graph graph;
  graph.emplace<HostBuffers>().add("rgb", rgba);
  graph.emplace<AutoParamLabelsStage>(size, std::vector<StrokeRow>(201), map);
  auto executor = run_all(graph);
  const auto got = read<unsigned char>(executor, "param-labels");
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const float u = (x + 0.5f) / factor - 0.5f, v = (y + 0.5f) / factor - 0.5f;
      const int u0 = std::clamp(static_cast<int>(std::floor(u)), 0, small.width - 1);
      const int v0 = std::clamp(static_cast<int>(std::floor(v)), 0, small.height - 1);
      const int u1 = std::min(u0 + 1, small.width - 1), v1 = std::min(v0 + 1, small.height - 1);
      const std::size_t i = static_cast<std::size_t>(y) * size.width + x;
      std::uint32_t best = 0;
      double best_distance = 1e30;
      for (const auto& [cu, cv] : {std::pair{u0, v0}, std::pair{u1, v0}, std::pair{u0, v1}, std::pair{u1, v1}}) {
        const auto label = map->labels[static_cast<std::size_t>(cv) * small.width + cu];
        double distance = 0.0;
        for (int c = 0; c < 3; ++c) distance += std::pow(rgba[4 * i + c] - map->colors[4 * label + c], 2);
        if (distance < best_distance - 1e-9) {
          best_distance = distance;
          best = label;
        }
      }
      ASSERT_EQ(got[i], map->rows[best]) << x << "," << y;
    }
  }
}

// The 4-connected components of a label map, numbered in raster order.
std::vector<std::uint32_t> components(const std::vector<std::uint32_t>& labels, ImageSize size) {
  constexpr std::uint32_t kUnset = ~0u;
  std::vector<std::uint32_t> out(size.pixels(), kUnset);
  std::uint32_t next = 0;
  for (std::size_t start = 0; start < size.pixels(); ++start) {
    if (out[start] != kUnset) continue;
    std::queue<std::size_t> queue;
    queue.push(start);
    out[start] = next;
    while (!queue.empty()) {
      const auto i = queue.front();
      queue.pop();
      const int x = static_cast<int>(i % size.width), y = static_cast<int>(i / size.width);
      for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
        const int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= size.width || ny >= size.height) continue;
        const std::size_t j = static_cast<std::size_t>(ny) * size.width + nx;
        if (out[j] == kUnset && labels[j] == labels[i]) {
          out[j] = next;
          queue.push(j);
        }
      }
    }
    ++next;
  }
  return out;
}

// Connected regions: the components of Voronoi cells around random seeds.
std::vector<std::uint32_t> voronoi(Fresh& fresh, ImageSize size, int cells) {
  std::vector<std::pair<int, int>> seeds;
  for (int c = 0; c < cells; ++c)
    seeds.emplace_back(fresh.integer(0, size.width - 1), fresh.integer(0, size.height - 1));
  std::vector<std::uint32_t> labels(size.pixels());
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      int best = 0;
      for (int c = 1; c < cells; ++c) {
        const auto d = [&](int k) { return std::hypot(x - seeds[k].first, y - seeds[k].second); };
        if (d(c) < d(best)) best = c;
      }
      labels[static_cast<std::size_t>(y) * size.width + x] = static_cast<std::uint32_t>(best);
    }
  return components(labels, size);
}

bool connected(const std::vector<std::uint32_t>& merged_labels, ImageSize size, std::uint32_t region) {
  const auto parts = components(merged_labels, size);
  std::uint32_t part = ~0u;
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    if (merged_labels[i] != region) continue;
    if (part == ~0u) part = parts[i];
    if (parts[i] != part) return false;
  }
  return true;
}

TEST(RegionMerge, GivesConnectedRegionsNumberedInRasterOrder) {
  Fresh fresh;
  const ImageSize size{90, 70};
  const auto labels = voronoi(fresh, size, 60);
  std::vector<RegionDescriptor> regions(*std::max_element(labels.begin(), labels.end()) + 1);
  for (auto& r : regions) r.mean = {fresh.uniform(0, 100), fresh.uniform(-50, 50), fresh.uniform(0, 30)};
  for (const auto label : labels) regions[label].pixels += 1.0;
  for (const std::uint32_t target : {1u, 7u, 20u}) {
    std::uint32_t count = 0;
    const auto merged = merge_regions(labels, size, regions, target, &count);
    ASSERT_EQ(count, target);
    std::uint32_t again_count = 0;
    EXPECT_EQ(merge_regions(labels, size, regions, target, &again_count), merged) << "deterministic";
    std::vector<std::uint32_t> merged_labels(size.pixels());
    std::uint32_t next = 0;
    for (std::size_t i = 0; i < size.pixels(); ++i) {
      merged_labels[i] = merged[labels[i]];
      ASSERT_LE(merged_labels[i], next) << "ids appear in raster order";
      if (merged_labels[i] == next) ++next;
    }
    ASSERT_EQ(next, count);
    for (std::uint32_t r = 0; r < count; ++r) EXPECT_TRUE(connected(merged_labels, size, r)) << "region " << r;
  }
}

TEST(RegionMerge, KeepsTwoDifferentHalvesApart) {
  Fresh fresh;
  const ImageSize size{80, 40};
  auto split = voronoi(fresh, size, 40);
  // Cells cut by the middle line become two regions, one in each half.
  for (std::size_t i = 0; i < size.pixels(); ++i)
    split[i] = 2 * split[i] + (static_cast<int>(i % size.width) >= size.width / 2);
  split = components(split, size);
  std::vector<RegionDescriptor> regions(*std::max_element(split.begin(), split.end()) + 1);
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    const bool right = static_cast<int>(i % size.width) >= size.width / 2;
    regions[split[i]].pixels += 1.0;
    if (regions[split[i]].mean.empty())
      regions[split[i]].mean = {right ? 80.0 + fresh.uniform() : 20.0 + fresh.uniform()};
  }
  std::uint32_t count = 0;
  const auto merged = merge_regions(split, size, regions, 2, &count);
  ASSERT_EQ(count, 2u);
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    ASSERT_EQ(merged[split[i]], static_cast<int>(i % size.width) >= size.width / 2 ? 1u : 0u) << i;
  }
}

TEST(AutoStrokes, FinerWithMoreDetailAndSaliency) {
  Fresh fresh;
  for (int trial = 0; trial < 200; ++trial) {
    RegionFeatures f;
    f.area = fresh.uniform(0.0f, 0.8f);
    f.color_deviation = fresh.uniform(0.0f, 30.0f);
    f.coherence = fresh.uniform();
    f.saliency = fresh.uniform();
    f.centroid = {fresh.uniform(-0.4f, 0.4f), fresh.uniform(-0.3f, 0.3f)};
    f.skin = 0.0;
    double previous_fineness = -1.0;
    StrokeParams previous;
    previous.length = 1e9f;
    previous.width = 1e9f;
    previous.along = 1000;
    for (double edges = 0.0; edges <= 0.3; edges += 0.01) {
      f.edge_density = edges;
      const double phi = fineness(f);
      const auto s = auto_stroke(f);
      ASSERT_GE(phi, previous_fineness) << "fineness grows with detail";
      ASSERT_LE(s.length, previous.length + 0.5f) << "within the 0.5 px rounding";
      ASSERT_LE(s.width, previous.width);
      ASSERT_LE(s.along, previous.along);
      EXPECT_NO_THROW(validate(s));
      previous_fineness = phi;
      previous = s;
    }
    RegionFeatures salient = f;
    salient.saliency = std::min(1.0, f.saliency + 0.3);
    EXPECT_GE(fineness(salient), fineness(f));
  }
}

// A square of fine, high-contrast texture in the middle of a flat, smooth background.
std::shared_ptr<RawImage> textured_square(Fresh& fresh, ImageSize size) {
  return painted_photo(size, [&](int x, int y) {
    const bool inside =
        std::abs(x - size.width / 2) < size.height / 5 && std::abs(y - size.height / 2) < size.height / 5;
    const double shade = inside ? (fresh.uniform() < 0.5f ? 0.25 : 0.85) : 0.6 + 0.1 * x / size.width;
    return inside ? std::array<double, 3>{0.2 * shade, 0.5 * shade, shade}
                  : std::array<double, 3>{shade, 0.9 * shade, 0.8 * shade};
  });
}

TEST(AutoStrokes, ATexturedSalientSquareGetsFinerStrokesThanItsBackground) {
  Fresh fresh;
  const ImageSize size{240, 160};
  const auto regions = analyse_regions(runtime(), textured_square(fresh, size), AutoRegionOptions{});
  const auto& map = *regions.map;
  const auto at = [&](int x, int y) {
    return map.labels[static_cast<std::size_t>(y / map.factor) * map.small.width + x / map.factor];
  };
  const auto square = at(size.width / 2, size.height / 2), background = at(5, 5);
  ASSERT_NE(square, background);
  EXPECT_GT(regions.features[square].saliency, regions.features[background].saliency);
  EXPECT_GT(regions.features[square].edge_density, regions.features[background].edge_density);
  EXPECT_GT(fineness(regions.features[square]), fineness(regions.features[background]));
  const auto& fine = regions.strokes[square];
  const auto& coarse = regions.strokes[background];
  EXPECT_LT(fine.length, coarse.length);
  EXPECT_LE(fine.width, coarse.width);
  EXPECT_LT(fine.along, coarse.along);
  EXPECT_LE(map.rows.size(), AutoRegionOptions{}.regions);
}

// analysis_programs, which a start with empty caches builds ahead, is what the analysis asks the program
// cache for.
TEST(AutoStrokes, DeclaresTheProgramsItBuilds) {
  Fresh fresh;
  Runtime alone(runtime().device());
  analyse_regions(alone, textured_square(fresh, {fresh.integer(200, 260), fresh.integer(140, 180)}),
                  AutoRegionOptions{});
  EXPECT_EQ(program_names(analysis_programs()), program_names(alone.programs().requested()));
}

TEST(AutoStrokes, SameMapOnEveryDevice) {
  const auto devices = list_devices();
  if (devices.size() < 2) GTEST_SKIP() << "only one OpenCL device; run with POCL_DEVICES=\"pthread basic\"";
  Fresh fresh;
  const auto image = textured_square(fresh, {150, 100});
  Runtime first(devices[0].device);
  const auto reference = analyse_regions(first, image, AutoRegionOptions{});
  for (std::size_t d = 1; d < devices.size(); ++d) {
    Runtime other(devices[d].device);
    const auto regions = analyse_regions(other, image, AutoRegionOptions{});
    EXPECT_EQ(regions.map->labels, reference.map->labels) << devices[d].device.name();
    ASSERT_EQ(regions.strokes.size(), reference.strokes.size());
    for (std::size_t r = 0; r < regions.strokes.size(); ++r) {
      EXPECT_EQ(regions.strokes[r].length, reference.strokes[r].length);
      EXPECT_EQ(regions.strokes[r].along, reference.strokes[r].along);
    }
  }
}

TEST(StrokeScale, FollowsTheDiagonalOutsideTheReferenceBand) {
  EXPECT_DOUBLE_EQ(automatic_stroke_scale({1024, 678}), 1.0);
  EXPECT_DOUBLE_EQ(automatic_stroke_scale({468, 351}), 1.0);
  EXPECT_NEAR(automatic_stroke_scale({4000, 3000}), 5000.0 / kReferenceDiagonalHigh, 1e-12);
  EXPECT_NEAR(automatic_stroke_scale({160, 120}), 200.0 / kReferenceDiagonalLow, 1e-12);
  const StrokeParams building = find_preset("building").stroke;
  const auto twice = scale_stroke(building, 2.0);
  EXPECT_FLOAT_EQ(twice.length, 70.0f);
  EXPECT_FLOAT_EQ(twice.width, 6.0f);
  EXPECT_EQ(twice.along, 62);
  EXPECT_EQ(twice.across, 2);
  EXPECT_EQ(twice.spread_degrees, building.spread_degrees);
  EXPECT_EQ(twice.density, building.density);
  const auto tiny = scale_stroke(building, 0.01);
  EXPECT_NO_THROW(validate(tiny));
  EXPECT_EQ(tiny.across, 1) << "a thick filter keeps a pixel of width";
  EXPECT_NO_THROW(validate(scale_stroke(building, 20.0)));
}

}  // namespace
}  // namespace pastel::test
