#include "pipeline/auto_regions.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>

#include "host/error.hpp"
#include "pipeline/dart_set.hpp"
#include "pipeline/region_merge.hpp"
#include "pipeline/stages/etf_stage.hpp"
#include "pipeline/stages/load_stage.hpp"
#include "pipeline/stages/reduce_stage.hpp"
#include "pipeline/styles.hpp"

namespace pastel {

namespace {

double clamp01(double value) { return std::clamp(value, 0.0, 1.0); }
double lerp(double a, double b, double t) { return a + (b - a) * t; }
float quantize(double value, double step) { return static_cast<float>(std::round(value / step) * step); }

// Per-pixel feature sums of one region (pixel_features' lanes, plus position and colour).
struct FeatureSums {
  double pixels = 0.0;
  std::array<double, 3> lab{}, rgb{};
  double lab_squared = 0.0, energy = 0.0, edges = 0.0, skin = 0.0, x = 0.0, y = 0.0;
  std::array<double, 2> doubled_direction{};
  void add(const FeatureSums& other) {
    pixels += other.pixels;
    for (int c = 0; c < 3; ++c) {
      lab[c] += other.lab[c];
      rgb[c] += other.rgb[c];
    }
    lab_squared += other.lab_squared;
    energy += other.energy;
    edges += other.edges;
    skin += other.skin;
    x += other.x;
    y += other.y;
    doubled_direction[0] += other.doubled_direction[0];
    doubled_direction[1] += other.doubled_direction[1];
  }
};

// The weight merging gives a region's share of edge pixels against its CIELAB mean: regions of one colour,
// one fully textured and one flat, are as far apart as two flat ones 60 units of ΔE apart.
constexpr double kMergeDetailWeight = 60.0;

// Region contrast saliency (Cheng et al., Global contrast based salient region detection, CVPR 2011): a
// region's CIELAB distance to every other, weighted by the other's area and by their spatial nearness.
// fineness() adds a mild centre prior.
void set_saliency(std::vector<RegionFeatures>& regions) {
  constexpr double kSpatialSigma = 0.3;  // in image diagonals
  std::vector<double> contrast(regions.size(), 0.0);
  double largest = 0.0;
  for (std::size_t r = 0; r < regions.size(); ++r) {
    for (std::size_t k = 0; k < regions.size(); ++k) {
      if (k == r) continue;
      double colour = 0.0, space = 0.0;
      for (int c = 0; c < 3; ++c) colour += std::pow(regions[r].mean_lab[c] - regions[k].mean_lab[c], 2);
      for (int c = 0; c < 2; ++c) space += std::pow(regions[r].centroid[c] - regions[k].centroid[c], 2);
      contrast[r] += regions[k].area * std::sqrt(colour) * std::exp(-space / (2.0 * kSpatialSigma * kSpatialSigma));
    }
    largest = std::max(largest, contrast[r]);
  }
  for (std::size_t r = 0; r < regions.size(); ++r) {
    regions[r].saliency = largest > 0.0 ? contrast[r] / largest : 0.0;
  }
}

RegionFeatures features_of(const FeatureSums& s, double image_pixels, std::array<double, 2> center, double diagonal) {
  RegionFeatures f;
  const double n = std::max(1.0, s.pixels);
  f.area = s.pixels / image_pixels;
  f.edge_density = s.edges / n;
  f.gradient_rms = std::sqrt(s.energy / n);
  double mean_squared = 0.0;
  for (int c = 0; c < 3; ++c) {
    f.mean_lab[c] = s.lab[c] / n;
    f.mean_rgb[c] = static_cast<float>(s.rgb[c] / n);
    mean_squared += f.mean_lab[c] * f.mean_lab[c];
  }
  f.color_deviation = std::sqrt(std::max(0.0, s.lab_squared / n - mean_squared));
  f.coherence = std::hypot(s.doubled_direction[0], s.doubled_direction[1]) / n;
  f.skin = s.skin / n;
  f.centroid = {(s.x / n - center[0]) / diagonal, (s.y / n - center[1]) / diagonal};
  return f;
}

// Runs `graph`, keeping its buffer `name`, and reads `count` floats of it.
std::vector<float> run_and_read(Executor& executor, Graph& graph, const std::string& name,
                                std::size_t count, RunReport& report) {
  graph.keep(name);
  report = executor.run(graph);
  return executor.read<float>(name, count);
}

}  // namespace

double region_detail(const RegionFeatures& f) {
  // Edges at the stroke scale carry most of it; a many-coloured region without strong edges some.
  return clamp01(0.8 * f.edge_density / 0.15 + 0.2 * f.color_deviation / 20.0);
}

double fineness(const RegionFeatures& f) {
  const double detail = region_detail(f);
  const double central = 1.0 - std::min(1.0, 2.0 * std::hypot(f.centroid[0], f.centroid[1]));
  const double salient = clamp01(f.saliency * (0.7 + 0.3 * central));
  // A large region is background more often than subject: past 15% of the picture it is drawn coarser.
  const double large = clamp01((f.area - 0.15) / 0.35);
  return clamp01((detail * (0.55 + 0.45 * salient) + 0.2 * salient) * (1.0 - 0.4 * large));
}

StrokeParams auto_stroke(const RegionFeatures& f) {
  const double phi = fineness(f);
  StrokeParams s;
  // Two filter extents only: each distinct (S, T) is a pass of the thick filter over the whole picture.
  const bool smeared = phi < 0.3;
  s.along = smeared ? 40 : 10;
  s.across = smeared ? 4 : 1;
  if (f.skin > 0.5 && region_detail(f) < 0.6) {
    // Faces and hands: the fine smearing of the paper's skin row.
    s.length = 3.0f;
    s.width = 1.5f;
    s.along = 40;
    s.across = 4;
    s.spread_degrees = 35.0f;
    s.density = 2.5f;
    return s;
  }
  // Piecewise linear from smooth (background-like) through textured (leaves-like) to fine.
  const double t = phi < 0.5 ? phi / 0.5 : (phi - 0.5) / 0.5;
  const double length = phi < 0.5 ? lerp(24.0, 12.0, t) : lerp(12.0, 4.0, t);
  const double width = phi < 0.5 ? 4.0 : lerp(4.0, 2.0, t);
  const double spread = phi < 0.5 ? lerp(25.0, 35.0, t) : lerp(35.0, 20.0, t);
  // Strokes follow a coherent flow (fur, hair, grain) further.
  s.length = std::max(1.0f, quantize(length * (0.85 + 0.5 * f.coherence), 0.5));
  s.width = quantize(width, 0.5);
  s.spread_degrees = quantize(spread, 1.0);
  s.density = quantize(smeared ? 3.0 : 2.5, 0.1);
  return s;
}

std::vector<StrokeParams> stroke_table(const AutoRegions& regions) {
  std::size_t largest = 0;
  for (std::size_t r = 0; r < regions.features.size(); ++r) {
    if (regions.features[r].area > regions.features[largest].area) largest = r;
  }
  std::vector<StrokeParams> table{regions.strokes.empty() ? StrokeParams{} : regions.strokes[largest]};
  table.insert(table.end(), regions.strokes.begin(), regions.strokes.end());
  return table;
}

namespace {
// The photo reduced by `factor` on the device ("analysis-rgb"); returns the reduced size.
ImageSize build_reduction(Graph& graph, std::shared_ptr<const RawImage> image, int factor,
                          const AutoRegionOptions& options) {
  const ImageSize size = image->size;
  graph.emplace<LoadStage>(std::move(image), options.paper_color);
  return graph.emplace<ReduceStage>(size, factor, buffers::kAnalysisRgb).small_size();
}

// The reduced photo's segmentation and per-pixel features ("pixel-features").
void build_analysis(Graph& graph, std::shared_ptr<const RawImage> small_image, const AutoRegionOptions& options) {
  const ImageSize small = small_image->size;
  graph.emplace<LoadStage>(std::move(small_image), options.paper_color);
  EtfOptions sobel;
  sobel.iterations = 0;
  add_segmentation(graph, small, options.segment, [&] { graph.emplace<EtfStage>(small, sobel); });
  graph.emplace<PixelFeaturesStage>(small);
}

// The analysis's two graphs, the reduction's and the analysis's, on a stand-in photo: what they run.
std::array<Graph, 2> stand_in_analysis() {
  const auto stand_in = stand_in_photo({64, 64});
  std::array<Graph, 2> graphs;
  build_reduction(graphs[0], stand_in, 1, AutoRegionOptions{});
  build_analysis(graphs[1], stand_in, AutoRegionOptions{});
  return graphs;
}
}  // namespace

std::vector<std::string> analysis_stage_names() {
  std::vector<std::string> names;
  for (const auto& graph : stand_in_analysis()) {
    for (const auto& stage : graph.stages()) names.push_back(kAnalysisStagePrefix + stage->name());
  }
  return names;
}

std::vector<ProgramKey> analysis_programs() {
  std::vector<ProgramKey> programs;
  for (const auto& graph : stand_in_analysis()) add_programs(programs, graph.programs());
  return programs;
}

AutoRegions analyse_regions(const Placement& placement, std::shared_ptr<const RawImage> image, const AutoRegionOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  AutoRegions result;
  const ImageSize size = image->size;
  const int factor = std::max(
      1, static_cast<int>(std::lround(static_cast<double>(std::max(size.width, size.height)) / options.analysis_side)));

  // The reduced photo, decoded on the device.
  Graph reduce;
  const ImageSize small = build_reduction(reduce, image, factor, options);
  const Placement analysis_placement = placement.with_stage_prefix(kAnalysisStagePrefix);
  Executor reducer(analysis_placement);
  RunReport reduce_report;
  const auto small_rgba = run_and_read(reducer, reduce, buffers::kAnalysisRgb, 4 * small.pixels(), reduce_report);
  auto small_image = std::make_shared<RawImage>();
  small_image->size = small;
  small_image->channels = 3;
  small_image->bytes_per_sample = sizeof(float);
  small_image->samples.resize(3 * sizeof(float) * small.pixels());
  for (std::size_t i = 0; i < small.pixels(); ++i) {
    const float bgr[3] = {small_rgba[4 * i + 2], small_rgba[4 * i + 1], small_rgba[4 * i]};
    std::memcpy(small_image->samples.data() + 3 * sizeof(float) * i, bgr, sizeof(bgr));
  }

  // Segmentation and per-pixel features of the reduced photo.
  Graph analyse;
  build_analysis(analyse, small_image, options);
  Executor analyser(analysis_placement);
  RunReport analyse_report;
  const auto features = run_and_read(analyser, analyse, buffers::kPixelFeatures, 8 * small.pixels(), analyse_report);
  const auto& labels = *analyser.board().get(board::kLabels);
  const auto& table = *analyser.board().get(board::kRegions);

  std::vector<FeatureSums> fine(table.regions.size());
  for (int y = 0; y < small.height; ++y) {
    for (int x = 0; x < small.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * small.width + x;
      const float* f = &features[8 * i];
      auto& s = fine[labels[i]];
      s.pixels += 1.0;
      for (int c = 0; c < 3; ++c) {
        s.lab[c] += f[c];
        s.rgb[c] += small_rgba[4 * i + c];
      }
      s.lab_squared += f[3];
      s.energy += f[4];
      s.edges += f[5];
      s.skin += f[6];
      s.x += x + 0.5;
      s.y += y + 0.5;
    }
  }
  std::vector<RegionDescriptor> descriptors(fine.size());
  for (std::size_t r = 0; r < fine.size(); ++r) {
    // The region's stroke direction, as a doubled angle of length sqrt(1 - spread) (regions.hpp).
    const auto& region = table.regions[r];
    const double strength = std::sqrt(std::max(0.0f, 1.0f - region.spread)) * fine[r].pixels;
    const double dx = region.direction[0], dy = region.direction[1];
    fine[r].doubled_direction = {strength * (dx * dx - dy * dy), strength * 2.0 * dx * dy};
    const double n = std::max(1.0, fine[r].pixels);
    descriptors[r] = {
        fine[r].pixels,
        {fine[r].lab[0] / n, fine[r].lab[1] / n, fine[r].lab[2] / n, kMergeDetailWeight * fine[r].edges / n}};
  }
  std::uint32_t coarse_count = 0;
  const auto coarse_of = merge_regions(labels, small, descriptors, options.regions, &coarse_count);
  if (coarse_count > 255) throw Error("the automatic region map has more than 255 regions");
  std::vector<FeatureSums> coarse(coarse_count);
  for (std::size_t r = 0; r < fine.size(); ++r) coarse[coarse_of[r]].add(fine[r]);

  const double diagonal = std::hypot(small.width, small.height);
  const std::array<double, 2> center{0.5 * small.width, 0.5 * small.height};
  for (const auto& sums : coarse) {
    result.features.push_back(features_of(sums, static_cast<double>(small.pixels()), center, diagonal));
  }
  set_saliency(result.features);
  auto map = std::make_shared<CoarseRegionMap>();
  map->small = small;
  map->factor = factor;
  map->labels.resize(small.pixels());
  for (std::size_t i = 0; i < small.pixels(); ++i) map->labels[i] = coarse_of[labels[i]];
  for (std::uint32_t r = 0; r < coarse_count; ++r) {
    const auto& f = result.features[r];
    map->colors.insert(map->colors.end(), {f.mean_rgb[0], f.mean_rgb[1], f.mean_rgb[2], 1.0f});
    map->rows.push_back(static_cast<unsigned char>(r + 1));
    result.strokes.push_back(auto_stroke(f));
  }
  result.map = map;
  for (const auto* report : {&reduce_report, &analyse_report}) {
    result.stages.insert(result.stages.end(), report->stages.begin(), report->stages.end());
  }
  result.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return result;
}

AutoRegions use_automatic_strokes(const Placement& placement, std::shared_ptr<const RawImage> image, StyleOptions& options) {
  start_dart_sequence(kDartTile, options.seed);
  AutoRegionOptions auto_options;
  auto_options.paper_color = options.composite.paper_color;
  auto analysis = analyse_regions(placement, std::move(image), auto_options);
  options.region_strokes = stroke_table(analysis);
  options.auto_map = analysis.map;
  options.region_map.reset();
  options.detail.strength = kAutoDetailStrength;
  return analysis;
}

}  // namespace pastel
