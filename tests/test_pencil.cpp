// The pencil styles' stages against oracles and closed forms, the orientation rules, tone reproduction.
#include <cmath>
#include <map>

#include "pipeline/rng.hpp"
#include "pipeline/stages/composite_stage.hpp"
#include "pipeline/stages/pencil_stage.hpp"
#include "pipeline/styles.hpp"
#include "tests/oracles.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

struct NoiseRun {
  std::vector<float> noise;
};

std::vector<float> run_noise(const std::vector<float>& luma, const std::vector<std::uint32_t>& labels,
                             const std::vector<float>& region_color, ImageSize size, PencilNoiseOptions options,
                             std::uint32_t seed) {
  Graph graph;
  graph.emplace<HostBuffers>().add("luma", luma).add("labels", labels).add("region-color", region_color);
  graph.emplace<PencilNoiseStage>(size, options, seed);
  auto executor = run_all(graph);
  return read<float>(executor, "pencil-noise");
}

TEST(PencilNoise, MatchesTheFormulaPixelByPixel) {
  Fresh fresh;
  const ImageSize size{41, 29};
  const std::uint32_t regions = 6;
  std::vector<float> luma = fresh.floats(size.pixels()), region_color(4 * regions);
  std::vector<std::uint32_t> labels(size.pixels());
  for (auto& l : labels) l = static_cast<std::uint32_t>(fresh.integer(0, regions - 1));
  for (std::uint32_t r = 0; r < regions; ++r) region_color[4 * r + 3] = fresh.uniform();
  PencilNoiseOptions options;
  options.lambda1 = fresh.uniform();
  options.lambda2 = fresh.uniform();
  options.max2 = 200.0f;
  options.min2 = 30.0f;  // min1 stays "the region mean"
  for (const auto rule : {NoiseRule::Region, NoiseRule::Classic}) {
    options.rule = rule;
    const auto noise = run_noise(luma, labels, region_color, size, options, fresh.seed());
    for (std::size_t i = 0; i < size.pixels(); ++i) {
      const float intensity = 255.0f * luma[i];
      const float p = rng::pastel_uniform(fresh.seed(), PASTEL_STREAM_PENCIL_NOISE, static_cast<std::uint32_t>(i));
      float want;
      if (rule == NoiseRule::Classic) {
        want = p < intensity / 255.0f ? 1.0f : 0.0f;
      } else {
        const float mean = 255.0f * region_color[4 * labels[i] + 3];
        const float dark = 1.0f - intensity / 255.0f;
        const bool lower = intensity <= mean;
        const float threshold = (lower ? options.lambda1 : options.lambda2) * dark * dark;
        want = (p > threshold ? (lower ? 255.0f : 200.0f) : (lower ? mean : 30.0f)) / 255.0f;
      }
      ASSERT_NEAR(noise[i], want, 1e-6) << i;
    }
  }
}

TEST(PencilNoise, WhiteFractionPerRegionMatchesTheProbability) {
  // Monte Carlo: in each region half the pixels sit below the region mean and half above; the share of
  // white pixels must be 1 - λ_j (1 - I/255)^2 for each half, within six binomial standard errors: with
  // eight tallies at four, a correct kernel failed about once in two thousand runs (a white share near 1
  // has a heavier tail than the normal); at six it is about once in ten million.
  Fresh fresh;
  const ImageSize size{400, 400};
  const std::uint32_t regions = 4;
  std::vector<float> luma(size.pixels()), region_color(4 * regions);
  std::vector<std::uint32_t> labels(size.pixels());
  std::vector<std::array<float, 2>> levels(regions);
  for (std::uint32_t r = 0; r < regions; ++r) {
    const float low = fresh.uniform(0.05f, 0.45f), high = fresh.uniform(0.55f, 0.95f);
    levels[r] = {low, high};
    region_color[4 * r + 3] = 0.5f * (low + high);
  }
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    labels[i] = static_cast<std::uint32_t>(i % regions);
    luma[i] = levels[labels[i]][(i / regions) % 2];
  }
  PencilNoiseOptions options;
  options.min1 = options.min2 = 0.0f;  // so white is unambiguous
  const auto noise = run_noise(luma, labels, region_color, size, options, fresh.seed());
  std::map<std::pair<std::uint32_t, int>, std::pair<double, double>> tally;  // (white, total)
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    auto& t = tally[{labels[i], static_cast<int>((i / regions) % 2)}];
    t.first += noise[i] == 1.0f;
    t.second += 1;
  }
  for (const auto& [key, t] : tally) {
    const double intensity = levels[key.first][key.second];
    const double lambda = key.second == 0 ? options.lambda1 : options.lambda2;
    const double p_white = 1.0 - lambda * (1.0 - intensity) * (1.0 - intensity);
    EXPECT_NEAR(t.first / t.second, p_white, 6.0 * std::sqrt(p_white * (1 - p_white) / t.second) + 1e-9);
  }
}

std::vector<float> run_lic(const std::vector<float>& noise, const std::vector<float>& field, ImageSize size,
                           LicOptions options, const std::vector<float>& only_where = {}) {
  Graph graph;
  auto& inputs = graph.emplace<HostBuffers>();
  inputs.add("pencil-noise", noise).add("direction", field).add("labels", std::vector<std::uint32_t>(size.pixels(), 0));
  if (only_where.empty()) {
    graph.emplace<LicStage>(size, options);
  } else {
    inputs.add("detail-mask", only_where);
    graph.emplace<LicStage>(size, options, buffers::kPencilNoise, buffers::kDirection, buffers::kLic,
                            buffers::kDetailMask);
  }
  auto executor = run_all(graph);
  return read<float>(executor, "lic");
}

std::vector<float> curved_field(Fresh& fresh, ImageSize size) {
  std::vector<float> field;
  const float a = fresh.uniform(0.02f, 0.2f), b = fresh.uniform(0.02f, 0.2f);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const float angle = a * x + b * y;  // streamlines that curve
      field.insert(field.end(), {std::cos(angle), std::sin(angle)});
    }
  return field;
}

TEST(Lic, MatchesTheOracleOnCurvedFields) {
  Fresh fresh;
  // One pixel wide, a cell's corners are the same pixels; from two wide, its right corners are loaded with its left.
  for (ImageSize size : {ImageSize{1, 1}, ImageSize{1, 9}, ImageSize{2, 6}, ImageSize{3, 7}, ImageSize{45, 37}}) {
    const auto noise = fresh.floats(size.pixels());
    const auto field = curved_field(fresh, size);
    LicOptions options;
    options.steps = fresh.integer(1, 20);
    options.step = fresh.uniform(0.5f, 1.5f);
    const auto got = run_lic(noise, field, size, options);
    const auto want = oracle::line_integral_convolution(noise, field, size, options.steps, options.step);
    // Float positions drift from the double ones by ~1e-6 px per step; where a streamline grazes the
    // border one may take a sample the other stops before.
    std::size_t close = 0;
    for (std::size_t i = 0; i < want.size(); ++i) close += std::fabs(got[i] - want[i]) < 1e-4;
    EXPECT_GE(close, want.size() * 99 / 100);
  }
}

// A mask that is 0 in most places, in runs that cover whole groups of 8 and runs that do not: every pixel the
// mask keeps gets what the LIC everywhere gives it, bit for bit, and the others that or 0.
TEST(Lic, OnlyWhereKeepsEveryPixelTheMaskKeeps) {
  Fresh fresh;
  const ImageSize size{45, 37};
  const auto noise = fresh.floats(size.pixels());
  const auto field = curved_field(fresh, size);
  std::vector<float> mask(size.pixels(), 0.0f);
  for (std::size_t i = 0; i < size.pixels();) {
    const auto run = static_cast<std::size_t>(fresh.integer(1, 30));
    const bool kept = fresh.uniform() < 0.3f;
    for (std::size_t j = i; j < std::min(i + run, size.pixels()); ++j)
      mask[j] = kept ? fresh.uniform(0.01f, 1.0f) : 0.0f;
    i += run;
  }
  LicOptions options;
  options.steps = fresh.integer(3, 12);
  const auto everywhere = run_lic(noise, field, size, options);
  const auto masked = run_lic(noise, field, size, options, mask);
  std::size_t skipped = 0;
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    if (mask[i] != 0.0f) {
      ASSERT_EQ(masked[i], everywhere[i]) << "pixel " << i;
    } else {
      ASSERT_TRUE(masked[i] == everywhere[i] || masked[i] == 0.0f) << "pixel " << i;
      skipped += masked[i] == 0.0f && everywhere[i] != 0.0f;
    }
  }
  EXPECT_GT(skipped, size.pixels() / 4);
}

TEST(Lic, ConstantFieldIsABoxFilterAlongIt) {
  Fresh fresh;
  const ImageSize size{37, 23};
  const auto noise = fresh.floats(size.pixels());
  const int steps = fresh.integer(1, 12);
  for (const bool horizontal : {true, false}) {
    std::vector<float> field;
    for (std::size_t i = 0; i < size.pixels(); ++i) field.insert(field.end(), {horizontal ? 1.0f : 0.0f, horizontal ? 0.0f : -1.0f});
    const auto got = run_lic(noise, field, size, {steps, 1.0f, false});
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) {
        double sum = 0;
        int count = 0;
        for (int k = -steps; k <= steps; ++k) {
          const int xx = horizontal ? x + k : x, yy = horizontal ? y : y + k;
          if (xx < 0 || yy < 0 || xx >= size.width || yy >= size.height) continue;
          sum += noise[yy * size.width + xx];
          ++count;
        }
        ASSERT_NEAR(got[y * size.width + x], sum / count, 1e-5) << x << "," << y;
      }
  }
  // A diagonal field: the box average of bilinear samples at x + k (cos, sin).
  std::vector<float> diagonal;
  const float angle = fresh.uniform(0.1f, 1.4f);
  for (std::size_t i = 0; i < size.pixels(); ++i) diagonal.insert(diagonal.end(), {std::cos(angle), std::sin(angle)});
  const auto got = run_lic(noise, diagonal, size, {steps, 1.0f, false});
  const auto want = oracle::line_integral_convolution(noise, diagonal, size, steps, 1.0);
  for (std::size_t i = 0; i < want.size(); ++i) ASSERT_NEAR(got[i], want[i], 1e-4);
}

TEST(Lic, SharpBoundariesKeepStreamlinesInsideTheirRegion) {
  const ImageSize size{30, 20};
  std::vector<float> noise(size.pixels()), field;
  std::vector<std::uint32_t> labels(size.pixels());
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    const bool left = i % size.width < 15;
    labels[i] = left ? 0 : 1;
    noise[i] = left ? 0.0f : 1.0f;
    field.insert(field.end(), {0.8f, 0.6f});  // streamlines that run across the boundary
  }
  Graph graph;
  graph.emplace<HostBuffers>().add("pencil-noise", noise).add("direction", field).add("labels", labels);
  graph.emplace<LicStage>(size, LicOptions{10, 1.0f, true});
  auto executor = run_all(graph);
  const auto lic = read<float>(executor, "lic");
  for (std::size_t i = 0; i < size.pixels(); ++i) ASSERT_EQ(lic[i], noise[i]) << i;
}

// Sharp boundaries stop a streamline on the marching-squares contour of the label map: on random regions
// (blobs of a coarse random grid, so boundaries have steps and corners) and curved fields, as the oracle.
TEST(Lic, SharpBoundariesFollowTheSubPixelContourAsTheOracle) {
  Fresh fresh;
  const ImageSize size{53, 41};
  std::vector<std::uint32_t> labels(size.pixels());
  std::vector<float> field;
  const auto noise = fresh.floats(size.pixels());
  std::vector<std::uint32_t> coarse(8 * 8);
  for (auto& c : coarse) c = static_cast<std::uint32_t>(fresh.integer(0, 3));
  const float a = fresh.uniform(0.02f, 0.2f), b = fresh.uniform(0.02f, 0.2f);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      labels[static_cast<std::size_t>(y) * size.width + x] = coarse[(y * 8 / size.height) * 8 + x * 8 / size.width];
      field.insert(field.end(), {std::cos(a * x + b * y), std::sin(a * x + b * y)});
    }
  Graph graph;
  graph.emplace<HostBuffers>().add("pencil-noise", noise).add("direction", field).add("labels", labels);
  const LicOptions options{fresh.integer(4, 15), fresh.uniform(0.5f, 1.5f), true};
  graph.emplace<LicStage>(size, options);
  auto executor = run_all(graph);
  const auto got = read<float>(executor, "lic");
  const auto want = oracle::line_integral_convolution(noise, field, size, options.steps, options.step, &labels);
  // Where a streamline grazes the contour, float and double may take one sample more or less.
  std::size_t close = 0;
  for (std::size_t i = 0; i < want.size(); ++i) close += std::fabs(got[i] - want[i]) < 1e-4;
  EXPECT_GE(close, want.size() * 98 / 100);
}

TEST(PencilLayer, OutlinesAndGraphiteFollowTheirFormulas) {
  Fresh fresh;
  const ImageSize size{23, 17};
  std::vector<unsigned char> boundary(size.pixels());
  for (auto& b : boundary) b = fresh.uniform() < 0.2f ? 1 : 0;
  const auto lic = fresh.floats(size.pixels());
  const float strength = fresh.uniform();
  Graph graph;
  graph.emplace<HostBuffers>().add("boundaries", boundary).add("lic", lic);
  graph.emplace<OutlinesStage>(size, strength);
  graph.emplace<PencilLayerStage>(size, std::array<float, 3>{0.1f, 0.2f, 0.3f});
  auto executor = run_all(graph);
  const auto outline = read<float>(executor, "outlines");
  const auto layer = read<float>(executor, "pencil-layer");
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      double sum = 0, total = 0;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          if (x + dx < 0 || y + dy < 0 || x + dx >= size.width || y + dy >= size.height) continue;
          const double binomial[5] = {1, 4, 6, 4, 1};
          const double w = binomial[dx + 2] * binomial[dy + 2];
          sum += w * boundary[(y + dy) * size.width + x + dx];
          total += w;
        }
      const std::size_t i = static_cast<std::size_t>(y) * size.width + x;
      const double t = std::clamp((sum / total - 0.2) / 0.3, 0.0, 1.0);
      const double want_outline = strength * t * t * (3 - 2 * t);
      ASSERT_NEAR(outline[i], want_outline, 1e-6);
      ASSERT_NEAR(layer[4 * i + 3], 1.0 - lic[i] * (1.0 - want_outline), 1e-6);
      ASSERT_NEAR(layer[4 * i + 1], 0.2f, 1e-7);
    }
}

TEST(Paper, PigmentCatchesOnThePeaksInProportionToTheDeviation) {
  Fresh fresh;
  const ImageSize size{19, 13};
  const auto paper = fresh.floats(size.pixels());
  std::vector<float> layer;
  for (std::size_t i = 0; i < size.pixels(); ++i) layer.insert(layer.end(), {0.0f, 0.0f, 0.0f, fresh.uniform(0.1f, 0.7f)});
  CompositeOptions options;
  options.mode = Compositing::Alpha;
  options.paper_color = {1, 1, 1};
  options.paper_texture = 0;
  options.grain = fresh.uniform(0.1f, 0.5f);
  Graph graph;
  graph.emplace<HostBuffers>().add("filtered", layer).add("paper", paper);
  graph.emplace<CompositeStage>(size, 1, options);
  auto executor = run_all(graph);
  const auto picture = read<float>(executor, "picture");
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    const double density = std::clamp(static_cast<double>(layer[4 * i + 3]) * (1 + options.grain * (2.0 * paper[i] - 1)), 0.0, 1.0);
    ASSERT_NEAR(picture[4 * i], 1.0 - density, 1e-6);
  }
}

std::shared_ptr<RawImage> gray_image(ImageSize size, const std::function<double(int, int)>& value) {
  auto image = std::make_shared<RawImage>();
  image->size = size;
  image->channels = 1;
  image->bytes_per_sample = 1;
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) image->samples.push_back(static_cast<unsigned char>(std::lround(255 * value(x, y))));
  return image;
}

TEST(PencilStyle, OrientationRulePicksTheRegionMeanExactlyBelowTheThreshold) {
  Fresh fresh;
  // Stripes at two angles in two halves, plus noise in a third part: coherent and incoherent regions.
  const ImageSize size{120, 80};
  const double a1 = fresh.uniform(0.0f, 3.0f), a2 = a1 + 1.2;
  // Three parts of distinct brightness so the segmentation keeps them apart.
  const auto image = gray_image(size, [&](int x, int y) {
    if (x < 40) return 0.2 + 0.08 * std::sin(0.9 * (x * std::cos(a1) + y * std::sin(a1)));
    if (x < 80) return 0.5 + 0.08 * std::sin(0.9 * (x * std::cos(a2) + y * std::sin(a2)));
    return static_cast<double>(fresh.uniform(0.7f, 1.0f));
  });
  for (const auto style : {Style::Pencil, Style::PencilClassic}) {
    Executor executor(runtime());
    executor.keep_everything(true);
    StyleOptions options;
    options.pencil.flat_threshold = 0.0f;  // Sun & Huang's rule as the paper has it
    render(runtime(), style, image, options, &executor);
    const auto& table = *executor.board().get(board::kRegions);
    const auto labels = read<std::uint32_t>(executor, "labels");
    const auto direction = read<float>(executor, "direction");
    const auto own = read<float>(executor, "etf");
    std::size_t coherent_pixels = 0, incoherent_pixels = 0;
    for (std::size_t i = 0; i < size.pixels(); ++i) {
      const auto& region = table.regions[labels[i]];
      ASSERT_EQ(region.coherent, region.spread <= options.segment.variation_threshold);
      const float dx = direction[2 * i], dy = direction[2 * i + 1];
      if (region.coherent) {
        ++coherent_pixels;
        ASSERT_EQ(dx, region.direction[0]);
        ASSERT_EQ(dy, region.direction[1]);
      } else if (style == Style::Pencil) {
        const bool defined = own[2 * i] != 0.0f || own[2 * i + 1] != 0.0f;
        if (defined) {
          ASSERT_EQ(dx, own[2 * i]);
          ASSERT_EQ(dy, own[2 * i + 1]);
        }
      } else {
        // Classic: the region's own seeded direction, one for the whole incoherent region.
        const float angle = 3.14159265f * rng::pastel_uniform(options.seed, PASTEL_STREAM_REGION_ANGLE, labels[i]);
        ASSERT_NEAR(dx, std::cos(angle), 1e-6f);
        ASSERT_NEAR(dy, std::sin(angle), 1e-6f);
        ++incoherent_pixels;
      }
    }
    EXPECT_GT(coherent_pixels, size.pixels() / 3) << "the striped halves are coherent";
    if (style == Style::PencilClassic) {
      EXPECT_GT(incoherent_pixels, size.pixels() / 6) << "the noise is not";
    }
  }
}

TEST(PencilStyle, FlatPixelsOfTexturedRegionsTakeTheRegionsDirection) {
  Fresh fresh;
  // Noise over a smooth ramp: an incoherent region whose faint parts have no direction worth following.
  const ImageSize size{96, 64};
  const auto image = gray_image(size, [&](int x, int y) {
    return 0.3 + 0.3 * x / size.width + (y < size.height / 2 ? 0.2 * fresh.uniform() : 0.004 * fresh.uniform());
  });
  Executor executor(runtime());
  executor.keep_everything(true);
  StyleOptions options;
  render(runtime(), Style::Pencil, image, options, &executor);
  const auto& table = *executor.board().get(board::kRegions);
  const auto labels = read<std::uint32_t>(executor, "labels");
  const auto direction = read<float>(executor, "direction");
  const auto own = read<float>(executor, "etf");
  const auto magnitude = read<float>(executor, "magnitude");
  std::size_t flat = 0;
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    const auto& region = table.regions[labels[i]];
    const bool defined = own[2 * i] != 0.0f || own[2 * i + 1] != 0.0f;
    const bool use_region = !defined || region.coherent || magnitude[i] < options.pencil.flat_threshold;
    flat += !region.coherent && magnitude[i] < options.pencil.flat_threshold;
    ASSERT_EQ(direction[2 * i], use_region ? region.direction[0] : own[2 * i]) << i;
    ASSERT_EQ(direction[2 * i + 1], use_region ? region.direction[1] : own[2 * i + 1]) << i;
  }
  EXPECT_GT(flat, 0u) << "the faint half has flat pixels in incoherent regions";
}

TEST(PencilTone, FollowsThePhotosBlurredToneByOneFactorPerPixel) {
  Fresh fresh;
  const ImageSize size{29, 19};
  const auto n = size.pixels();
  const auto lic = fresh.floats(n), luma = fresh.floats(n);
  PencilToneOptions options;
  options.strength = fresh.uniform(0.2f, 1.0f);
  options.sigma = 0.1f;  // radius 0: the blurs are identities, so each pixel reads its own values
  Graph graph;
  graph.emplace<HostBuffers>().add("lic", lic).add("luma", luma);
  graph.emplace<PencilToneStage>(size, options, 0.09f, 0.94f);
  auto executor = run_all(graph);
  const auto toned = read<float>(executor, "lic-toned");
  for (std::size_t i = 0; i < n; ++i) {
    const double target = std::clamp((luma[i] - 0.09) / (0.94 - 0.09), 0.0, 1.0);
    const double factor = std::clamp(target / std::max<double>(lic[i], 1e-3), 0.0, 1.5);
    const double want = std::clamp(lic[i] * (1.0 + options.strength * (factor - 1.0)), 0.0, 1.0);
    ASSERT_NEAR(toned[i], want, 1e-5) << i;
  }
}

// The tone's σ-8 blurs run on images reduced 4x: against the exact full-size Gaussian (reflected borders, as
// the device's blur), on hatching-like noise over a shaded photo, the toned result stays close.
TEST(PencilTone, ReducedBlursAgreeWithTheFullSizeGaussian) {
  Fresh fresh;
  const ImageSize size{97, 61};
  const auto n = size.pixels();
  std::vector<float> lic(n), luma(n);
  const float tilt = fresh.uniform(0.2f, 0.6f);
  for (std::size_t i = 0; i < n; ++i) {
    const float x = static_cast<float>(i % size.width) / size.width, y = static_cast<float>(i / size.width) / size.height;
    lic[i] = std::clamp(0.7f + 0.25f * fresh.uniform(-1.0f, 1.0f) - 0.2f * y, 0.0f, 1.0f);
    luma[i] = std::clamp(0.15f + tilt * x + 0.3f * y * y + 0.05f * fresh.uniform(-1.0f, 1.0f), 0.0f, 1.0f);
  }
  PencilToneOptions options;
  options.strength = 1.0f;
  options.sigma = 8.0f;
  Graph graph;
  graph.emplace<HostBuffers>().add("lic", lic).add("luma", luma);
  graph.emplace<PencilToneStage>(size, options, 0.09f, 0.94f);
  auto executor = run_all(graph);
  const auto toned = read<float>(executor, "lic-toned");
  const int radius = 32;
  const auto reflect = [](int i, int count) { return i < 0 ? -i - 1 : i >= count ? 2 * count - 1 - i : i; };
  const auto blur = [&](const std::vector<float>& image) {
    std::vector<double> weights(2 * radius + 1), across(n), out(n);
    double total = 0;
    for (int k = -radius; k <= radius; ++k) total += weights[k + radius] = std::exp(-k * k / (2.0 * 64.0));
    for (auto& w : weights) w /= total;
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x)
        for (int k = -radius; k <= radius; ++k) across[y * size.width + x] += weights[k + radius] * image[y * size.width + reflect(x + k, size.width)];
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x)
        for (int k = -radius; k <= radius; ++k) out[y * size.width + x] += weights[k + radius] * across[reflect(y + k, size.height) * size.width + x];
    return out;
  };
  const auto lic_blurred = blur(lic), luma_blurred = blur(luma);
  double worst = 0, worst_border = 0, mean = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double target = std::clamp((luma_blurred[i] - 0.09) / (0.94 - 0.09), 0.0, 1.0);
    const double factor = std::clamp(target / std::max(lic_blurred[i], 1e-3), 0.0, 1.5);
    const double e = std::fabs(toned[i] - std::clamp(lic[i] * factor, 0.0, 1.0));
    const int x = static_cast<int>(i % size.width), y = static_cast<int>(i / size.width);
    const bool border = x < 4 || y < 4 || x >= size.width - 4 || y >= size.height - 4;
    (border ? worst_border : worst) = std::max(border ? worst_border : worst, e);
    mean += e / static_cast<double>(n);
  }
  // Measured over seeds: mean about 0.0023, worst 0.023-0.051 inside (the noise's residue after a sigma-8 blur differs
  // between the two), 0.044 within a box of the border (the last boxes are cut short).
  EXPECT_LT(mean, 0.005);
  EXPECT_LT(worst, 0.08);
  EXPECT_LT(worst_border, 0.12);
}

TEST(PencilStyle, ToneRisesWithTheInput) {
  // A smooth horizontal ramp: the low-passed output luminance must rise from left to right.
  const ImageSize size{256, 48};
  const auto image = gray_image(size, [&](int x, int) { return 0.05 + 0.9 * x / (size.width - 1.0); });
  for (const auto style : {Style::Pencil, Style::PencilClassic}) {
    StyleOptions options;
    options.pencil.outline = 0.0f;  // seams between regions are drawn lines, not tone
    const auto picture = render(runtime(), style, image, options).picture;
    std::vector<double> column(size.width, 0.0);
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) {
        const std::size_t i = 3 * (static_cast<std::size_t>(y) * size.width + x);
        column[x] += (0.299 * picture.data[i] + 0.587 * picture.data[i + 1] + 0.114 * picture.data[i + 2]) / size.height;
      }
    // Low pass: the mean of 32-column windows, compared window to window.
    std::vector<double> window;
    for (int x0 = 0; x0 + 32 <= size.width; x0 += 32) {
      double sum = 0;
      for (int x = x0; x < x0 + 32; ++x) sum += column[x];
      window.push_back(sum / 32);
    }
    for (std::size_t k = 1; k < window.size(); ++k) {
      EXPECT_GT(window[k], window[k - 1]) << (style == Style::Pencil ? "pencil" : "pencil-classic") << " window " << k;
    }
  }
}

TEST(CharcoalStyle, DepositsMonochromeDarkerPigmentOnOneLayer) {
  Fresh fresh;
  auto image = std::make_shared<RawImage>();
  image->size = {64, 48};
  image->channels = 3;
  image->bytes_per_sample = 1;
  for (std::size_t i = 0; i < 3 * image->size.pixels(); ++i) image->samples.push_back(static_cast<unsigned char>(fresh.integer(0, 255)));
  Executor executor(runtime());
  executor.keep_everything(true);
  StyleOptions options;
  options.region_strokes = {find_preset("charcoal").stroke};
  render(runtime(), Style::Charcoal, image, options, &executor);
  EXPECT_EQ(executor.spec("noise").planes, 1);
  const auto colours = read<float>(executor, "dart-color");
  const auto count = executor.board().get(board::kDartCount);
  ASSERT_GT(count, 0u);
  for (std::uint32_t k = 0; k < count; ++k) {
    ASSERT_EQ(colours[4 * k], colours[4 * k + 1]);
    ASSERT_EQ(colours[4 * k], colours[4 * k + 2]);
    ASSERT_EQ(colours[4 * k + 3], 0.0f);
  }
}

}  // namespace
}  // namespace pastel::test
