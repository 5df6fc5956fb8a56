// Colored pencil: Kubelka-Munk against closed forms, the K/S inversion, the duotone mapping, the device
// pair search against a brute-force oracle, and the GIMP palette reader.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "host/error.hpp"
#include "pipeline/color_summary.hpp"
#include "pipeline/kubelka_munk.hpp"
#include "pipeline/palette.hpp"
#include "pipeline/stages/colored_pencil_stage.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

TEST(KubelkaMunk, LayersObeyTheClosedForms) {
  Fresh fresh;
  for (int trial = 0; trial < 200; ++trial) {
    const float k = fresh.uniform(0.01f, 5.0f), s = fresh.uniform(0.05f, 5.0f), d = fresh.uniform(0.0f, 3.0f);
    float r = 0, t = 0;
    km::pastel_km_layer(k, s, d, &r, &t);
    ASSERT_GE(r, 0.0f);
    ASSERT_GE(t, 0.0f);
    ASSERT_LE(r + t, 1.0f + 1e-5f) << "energy";
    // d -> 0: nothing reflected, everything through.
    km::pastel_km_layer(k, s, 0.0f, &r, &t);
    ASSERT_NEAR(r, 0.0f, 1e-6);
    ASSERT_NEAR(t, 1.0f, 1e-6);
    // d -> infinity (bSd = 30): R -> a - b, T -> 0.
    const double a = (s + k) / s, b = std::sqrt(a * a - 1);
    km::pastel_km_layer(k, s, static_cast<float>(30.0 / (b * s)), &r, &t);
    ASSERT_NEAR(r, a - b, 1e-4);
    ASSERT_NEAR(t, 0.0f, 1e-4);
  }
}

TEST(KubelkaMunk, TwoLayersComposeAsTheFormula) {
  Fresh fresh;
  for (int trial = 0; trial < 100; ++trial) {
    const float r1 = fresh.uniform(0, 0.6f), t1 = fresh.uniform(0, 1 - r1), r2 = fresh.uniform(0, 0.6f), t2 = fresh.uniform(0, 1 - r2);
    float r = 0, t = 0;
    km::pastel_km_composite(r1, t1, r2, t2, &r, &t);
    EXPECT_NEAR(r, r1 + t1 * t1 * r2 / (1 - r1 * r2), 1e-6);
    EXPECT_NEAR(t, t1 * t2 / (1 - r1 * r2), 1e-6);
    EXPECT_LE(r + t, 1.0f + 1e-5f);
  }
}

TEST(KubelkaMunk, CoefficientsReproduceTheLooksTheyCameFrom) {
  Fresh fresh;
  for (int trial = 0; trial < 200; ++trial) {
    // Inside the inversion's domain: reflectances above PASTEL_KM_MIN_REFLECTANCE, and transparency at least
    // 0.15 (over black at most 85% of over white); nearer 1 the arccoth loses float precision.
    const float white = fresh.uniform(0.05f, 0.95f);
    const float black = std::max(2.0f * PASTEL_KM_MIN_REFLECTANCE, white * fresh.uniform(0.05f, 0.85f));
    float k = 0, s = 0;
    km::pastel_km_coefficients(white, black, &k, &s);
    float r = 0, t = 0;
    km::pastel_km_layer(k, s, 1.0f, &r, &t);
    float over_white = 0, over_black = 0, unused = 0;
    km::pastel_km_composite(r, t, 1.0f, 0.0f, &over_white, &unused);
    km::pastel_km_composite(r, t, 0.0f, 0.0f, &over_black, &unused);
    ASSERT_NEAR(over_white, white, 2e-3) << "white " << white << " black " << black;
    ASSERT_NEAR(over_black, black, 2e-3) << "white " << white << " black " << black;
  }
}

km::pastel_vec3 srgb(const Pencil& pencil) { return km::pastel_vec3_make(pencil.srgb[0], pencil.srgb[1], pencil.srgb[2]); }

TEST(Duotone, MappingInvertsInsideTheGamut) {
  Fresh fresh;
  const auto& palette = find_palette("artist-24").pencils;
  int same_densities = 0;
  const int trials = 200;
  for (int trial = 0; trial < trials; ++trial) {
    const int first = fresh.integer(0, 23);
    int second = fresh.integer(0, 22);
    second += second >= first;
    const auto g = km::pastel_pair_gamut(srgb(palette[first]), srgb(palette[second]), fresh.uniform(0.1f, 0.9f));
    const float a1 = fresh.uniform(0.02f, 0.98f), a2 = fresh.uniform(0.02f, 0.98f);
    const auto c = km::pastel_neugebauer(g, a1, a2);
    float b1 = -1, b2 = -1;
    const auto ranges = km::pastel_gamut_ranges(g);
    km::pastel_map_to_gamut(g, ranges, ranges, c, &b1, &b2);
    // Back to a colour: the same point of the gamut (the densities themselves where the surface is not folded).
    const auto back = km::pastel_neugebauer(g, b1, b2);
    ASSERT_NEAR(back.y, c.y, 1e-4) << palette[first].name << " + " << palette[second].name;
    ASSERT_NEAR(km::pastel_dot(back, g.separation), km::pastel_dot(c, g.separation), 1e-4);
    same_densities += std::fabs(b1 - a1) < 1e-3f && std::fabs(b2 - a2) < 1e-3f;
  }
  // Only a folded surface has a second solution; for almost every pair the densities come back.
  EXPECT_GE(same_densities, trials * 9 / 10);
}

TEST(Cielab, CubeRootHasFloatPrecision) {
  Fresh fresh;
  for (int trial = 0; trial < 100000; ++trial) {
    // CIELAB takes it from 0.0089 up; XYZ over its white reaches about 1.1, and a little more out of gamut.
    const float t = std::exp2(fresh.uniform(-7.0f, 10.0f));
    const double exact = std::cbrt(static_cast<double>(t));
    ASSERT_NEAR(km::pastel_cube_root(t) / exact, 1.0, 2e-7) << "t " << t;
  }
}

TEST(Cielab, MatchesPublishedValues) {
  const auto lab = [](float r, float g, float b) { return km::pastel_xyz_to_lab(km::pastel_srgb_to_xyz(km::pastel_vec3_make(r, g, b))); };
  const auto white = lab(1, 1, 1);
  EXPECT_NEAR(white.x, 100.0f, 1e-3);
  EXPECT_NEAR(white.y, 0.0f, 1e-3);
  EXPECT_NEAR(white.z, 0.0f, 1e-3);
  const auto red = lab(1, 0, 0);  // sRGB red under D65: L 53.24, a 80.09, b 67.20
  EXPECT_NEAR(red.x, 53.24f, 0.05);
  EXPECT_NEAR(red.y, 80.09f, 0.1);
  EXPECT_NEAR(red.z, 67.20f, 0.1);
  // Pair 1 of Sharma, Wu & Dalal's CIEDE2000 test data, whose CIE94 difference they list as 1.3950.
  const auto e94 = std::sqrt(km::pastel_delta_e94_squared(km::pastel_vec3_make(50.0f, 2.6772f, -79.7751f),
                                                         km::pastel_vec3_make(50.0f, 0.0f, -82.7485f)));
  EXPECT_NEAR(e94, 1.3950f, 1e-3);
}

TEST(Cielab, HueMismatchHasItsClosedForms) {
  Fresh fresh;
  for (int trial = 0; trial < 100; ++trial) {
    const float angle = fresh.uniform(-3.14159f, 3.14159f), c_region = fresh.uniform(8.0f, 80.0f), c_pencil = fresh.uniform(0.0f, 80.0f);
    const auto at = [](float chroma, float a) { return km::pastel_vec3_make(50.0f, chroma * std::cos(a), chroma * std::sin(a)); };
    const auto region = at(c_region, angle);
    EXPECT_NEAR(km::pastel_hue_mismatch(region, at(c_pencil, angle)), 0.0f, 1e-3) << "same hue";
    EXPECT_NEAR(km::pastel_hue_mismatch(region, at(c_pencil, angle + 3.14159265f)), c_pencil, 1e-3) << "opposite hue";
    EXPECT_NEAR(km::pastel_hue_mismatch(region, at(c_pencil, angle + 1.5707963f)), c_pencil / 2, 1e-3) << "square";
    EXPECT_NEAR(km::pastel_hue_mismatch(region, at(0.0f, angle)), 0.0f, 1e-4) << "neutral pencil";
    EXPECT_NEAR(km::pastel_hue_mismatch(at(0.0f, angle), at(c_pencil, fresh.uniform(-3.0f, 3.0f))), c_pencil, 1e-3) << "grey region";
  }
}

TEST(ColorSummary, KeepsTheDistributionInAFewWeightedColoursOfTheRegion) {
  Fresh fresh;
  for (int trial = 0; trial < 20; ++trial) {
    // Two broad groups of colours and a highlight of three samples.
    std::vector<km::pastel_vec3> xyz;
    const auto colour = [&](float r, float g, float b, float spread) {
      return km::pastel_srgb_to_xyz(km::pastel_vec3_make(std::clamp(r + fresh.uniform(-spread, spread), 0.0f, 1.0f),
                                                         std::clamp(g + fresh.uniform(-spread, spread), 0.0f, 1.0f),
                                                         std::clamp(b + fresh.uniform(-spread, spread), 0.0f, 1.0f)));
    };
    for (int i = 0; i < 125; ++i) xyz.push_back(i % 2 ? colour(0.7f, 0.4f, 0.1f, 0.1f) : colour(0.3f, 0.2f, 0.1f, 0.1f));
    for (int i = 0; i < 3; ++i) xyz.insert(xyz.begin() + fresh.integer(0, static_cast<int>(xyz.size())), colour(0.97f, 0.97f, 0.95f, 0.01f));
    const auto summary = summarize_colors(xyz, 12);
    ASSERT_LE(summary.size(), 12u);
    ASSERT_GE(summary.size(), 3u);
    float total = 0;
    bool highlight = false;
    for (const auto& c : summary) {
      total += c.weight;
      EXPECT_GT(c.weight, 0.0f);
      // A colour the region has, and its CIELAB.
      EXPECT_TRUE(std::any_of(xyz.begin(), xyz.end(), [&](const km::pastel_vec3& x) { return x.x == c.xyz.x && x.y == c.xyz.y && x.z == c.xyz.z; }));
      const auto lab = km::pastel_xyz_to_lab(c.xyz);
      EXPECT_EQ(lab.x, c.lab.x);
      highlight |= c.lab.x > 95.0f;
    }
    EXPECT_EQ(total, static_cast<float>(xyz.size()));
    EXPECT_TRUE(highlight) << "the highlight has no colour of its own";
    // The same samples, the same summary; no more samples than colours: each its own.
    const auto again = summarize_colors(xyz, 12);
    ASSERT_EQ(again.size(), summary.size());
    for (std::size_t k = 0; k < summary.size(); ++k) EXPECT_EQ(again[k].weight, summary[k].weight);
    const std::vector<km::pastel_vec3> few(xyz.begin(), xyz.begin() + 5);
    const auto own = summarize_colors(few, 12);
    ASSERT_EQ(own.size(), 5u);
    for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(own[k].xyz.y, few[k].y);
  }
}

// The search, brute force in plain loops over the same weighted colours: every ordered pair and transparency
// scored by its weighted mean error plus the hue prior; the first minimum wins.
// One candidate's score, in plain loops: its weighted mean error over the colours plus the hue prior.
double oracle_score(const std::vector<WeightedColor>& colors, const Palette& palette, const ColorSearchOptions& options,
                    int first, int second, float transparency) {
  km::pastel_vec3 mean = km::pastel_vec3_make(0, 0, 0);
  double total_weight = 0;
  for (const auto& c : colors) total_weight += c.weight;
  for (const auto& c : colors) mean = km::pastel_add(mean, km::pastel_scale(c.lab, static_cast<float>(c.weight / total_weight)));
  const auto mismatch = [&](int c) {
    return km::pastel_hue_mismatch(mean, km::pastel_xyz_to_lab(km::pastel_srgb_to_xyz(srgb(palette.pencils[c]))));
  };
  const auto g = km::pastel_pair_gamut(srgb(palette.pencils[first]), srgb(palette.pencils[second]), transparency);
  const auto lab = km::pastel_gamut_lab(g);
  const auto ranges = km::pastel_gamut_ranges(g);
  double error = 0;
  for (const auto& c : colors) {
    float a1, a2;
    km::pastel_map_to_gamut(g, ranges, ranges, c.xyz, &a1, &a2);
    error += c.weight * km::pastel_lowpass_error(g, lab, a1, a2, c.lab, options.variance_weight);
  }
  return error / total_weight + 0.5 * options.hue_prior * (mismatch(first) + mismatch(second));
}

PencilPair oracle_search(const std::vector<WeightedColor>& colors, const Palette& palette, const ColorSearchOptions& options) {
  PencilPair best;
  double best_score = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(palette.pencils.size());
  for (int first = 0; first < n; ++first)
    for (int second = 0; second < n; ++second)
      for (float transparency : options.transparencies) {
        if (first == second) continue;
        const double score = oracle_score(colors, palette, options, first, second, transparency);
        if (score < best_score) {
          best_score = score;
          best.bottom = first;
          best.top = second;
          best.transparency = transparency;
          best.error = static_cast<float>(score);
        }
      }
  return best;
}

// Runs the search stage alone on an image and its labels, keeping its buffers.
Executor run_search(const ImageSize& size, const std::vector<float>& rgb, const std::vector<std::uint32_t>& labels,
                    int regions, const Palette& palette, const ColorSearchOptions& options) {
  Graph graph;
  graph.emplace<HostBuffers>().add("rgb", rgb).add("labels", labels).put(board::kRegionCount, static_cast<std::uint32_t>(regions))
      .put(board::kLabels, HostLabels(std::make_shared<std::vector<std::uint32_t>>(labels)));
  graph.emplace<ColorSearchStage>(size, palette, options);
  return run_all(graph);
}

std::vector<PencilPair> search(const ImageSize& size, const std::vector<float>& rgb,
                               const std::vector<std::uint32_t>& labels, int regions, const Palette& palette,
                               const ColorSearchOptions& options) {
  return *run_search(size, rgb, labels, regions, palette, options).board().get(board::kPencilPairs);
}

km::pastel_vec3 xyz_of_pixel(const std::vector<float>& rgb, std::size_t i) {
  return km::pastel_srgb_to_xyz(km::pastel_vec3_make(rgb[4 * i], rgb[4 * i + 1], rgb[4 * i + 2]));
}

TEST(ColorSearch, FindsThePairARegionWasPaintedWithAndAgreesWithBruteForce) {
  Fresh fresh;
  const Palette palette = find_palette("basic-12");
  const std::vector<float> transparencies{0.3f, 0.6f};
  const ImageSize size{48, 32};
  const int regions = 3;
  // Each region's pixels are colours of one pair's gamut at random densities, the gamut's corners included.
  std::vector<std::array<int, 3>> truth;
  std::vector<float> rgb(4 * size.pixels(), 1.0f);
  std::vector<std::uint32_t> labels(size.pixels());
  std::vector<std::vector<km::pastel_vec3>> painted(regions);
  // Pairs whose gamut surface folds map some colours back to another point; paint only from pairs whose
  // colours all come back, so the painted pair is the unique exact fit.
  const auto round_trips = [&](int first, int second, int t) {
    const auto g = km::pastel_pair_gamut(srgb(palette.pencils[first]), srgb(palette.pencils[second]), transparencies[t]);
    const auto ranges = km::pastel_gamut_ranges(g);
    for (float a1 = 0; a1 <= 1.0f; a1 += 0.125f)
      for (float a2 = 0; a2 <= 1.0f; a2 += 0.125f) {
        const auto c = km::pastel_neugebauer(g, a1, a2);
        float b1, b2;
        km::pastel_map_to_gamut(g, ranges, ranges, c, &b1, &b2);
        const auto d = km::pastel_sub(km::pastel_neugebauer(g, b1, b2), c);
        if (km::pastel_dot(d, d) > 1e-10f) return false;
      }
    return true;
  };
  while (static_cast<int>(truth.size()) < regions) {
    const int first = fresh.integer(0, 11);
    int second = fresh.integer(0, 10);
    second += second >= first;
    const int t = fresh.integer(0, 1);
    if (round_trips(first, second, t)) truth.push_back({first, second, t});
  }
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    const int r = static_cast<int>((i % size.width) / 16);
    labels[i] = static_cast<std::uint32_t>(r);
    const auto& [first, second, t] = truth[r];
    const auto g = km::pastel_pair_gamut(srgb(palette.pencils[first]), srgb(palette.pencils[second]), transparencies[t]);
    const std::size_t k = painted[r].size();
    const float a1 = k < 4 ? static_cast<float>(k & 1) : fresh.uniform(), a2 = k < 4 ? static_cast<float>(k >> 1) : fresh.uniform();
    const auto xyz = km::pastel_neugebauer(g, a1, a2);
    // XYZ back to sRGB for the input image.
    const double lr = 3.2406 * xyz.x - 1.5372 * xyz.y - 0.4986 * xyz.z, lg = -0.9689 * xyz.x + 1.8758 * xyz.y + 0.0415 * xyz.z,
                 lb = 0.0557 * xyz.x - 0.2040 * xyz.y + 1.0570 * xyz.z;
    rgb[4 * i] = km::pastel_linear_to_srgb(static_cast<float>(lr));
    rgb[4 * i + 1] = km::pastel_linear_to_srgb(static_cast<float>(lg));
    rgb[4 * i + 2] = km::pastel_linear_to_srgb(static_cast<float>(lb));
    painted[r].push_back(km::pastel_srgb_to_xyz(km::pastel_vec3_make(rgb[4 * i], rgb[4 * i + 1], rgb[4 * i + 2])));
  }
  // Every pixel a colour of its own, so the oracle sees what the device does; colour error alone.
  ColorSearchOptions options;
  options.transparencies = transparencies;
  options.samples_per_region = options.colors_per_region = 100000;
  options.hue_prior = 0.0f;
  options.variance_weight = 0.0f;
  const auto pairs = search(size, rgb, labels, regions, palette, options);
  for (int r = 0; r < regions; ++r) {
    const auto& got = pairs[r];
    const int first = got.swapped ? got.top : got.bottom, second = got.swapped ? got.bottom : got.top;
    std::vector<WeightedColor> colors;
    for (const auto& xyz : painted[r]) colors.push_back({xyz, km::pastel_xyz_to_lab(xyz), 1.0f});
    const auto want = oracle_search(colors, palette, options);
    EXPECT_EQ(first, want.bottom) << "region " << r;
    EXPECT_EQ(second, want.top) << "region " << r;
    EXPECT_EQ(got.transparency, want.transparency) << "region " << r;
    // The painted pair reproduces its region up to the test's 4-digit XYZ-to-sRGB matrix, hundredths of a CIE94
    // unit; a wrong pair costs whole units.
    EXPECT_LT(got.error, 0.1f) << "region " << r;
    EXPECT_TRUE((first == truth[r][0] && second == truth[r][1]) || (first == truth[r][1] && second == truth[r][0]))
        << "region " << r << ": got " << palette.pencils[first].name << " + " << palette.pencils[second].name
        << ", painted with " << palette.pencils[truth[r][0]].name << " + " << palette.pencils[truth[r][1]].name;
  }
}

// Regions of photo-like colours: a base colour, shaded darker and lighter, with noise.
struct PhotoRegions {
  ImageSize size{64, 48};
  int regions = 0;
  std::vector<float> rgb;
  std::vector<std::uint32_t> labels;
};

PhotoRegions photo_regions(Fresh& fresh, const std::vector<std::array<float, 3>>& bases) {
  PhotoRegions out;
  out.regions = static_cast<int>(bases.size());
  out.rgb.assign(4 * out.size.pixels(), 1.0f);
  out.labels.resize(out.size.pixels());
  for (std::size_t i = 0; i < out.size.pixels(); ++i) {
    const std::size_t x = i % out.size.width, y = i / out.size.width;
    const auto r = static_cast<std::uint32_t>(std::min(bases.size() - 1, x * bases.size() / out.size.width));
    out.labels[i] = r;
    const float shade = 0.6f + 0.6f * static_cast<float>(y) / static_cast<float>(out.size.height);
    for (int c = 0; c < 3; ++c) out.rgb[4 * i + c] = std::clamp(bases[r][c] * shade + fresh.uniform(-0.04f, 0.04f), 0.0f, 1.0f);
  }
  return out;
}

PhotoRegions random_photo_regions(Fresh& fresh, int count) {
  std::vector<std::array<float, 3>> bases;
  for (int r = 0; r < count; ++r) bases.push_back({fresh.uniform(), fresh.uniform(), fresh.uniform()});
  return photo_regions(fresh, bases);
}

TEST(ColorSearch, ScoresEveryPairAsTheBruteForceOracle) {
  Fresh fresh;
  const Palette palette = find_palette("artist-24");
  const auto photo = random_photo_regions(fresh, 4);
  // The defaults: the summary, the stroke variance and the hue prior all take part.
  const ColorSearchOptions options;
  const auto pairs = search(photo.size, photo.rgb, photo.labels, photo.regions, palette, options);
  for (int r = 0; r < photo.regions; ++r) {
    // The stage's samples: up to samples_per_region of the region's pixels, evenly spaced in raster order.
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < photo.labels.size(); ++i)
      if (photo.labels[i] == static_cast<std::uint32_t>(r)) members.push_back(i);
    const std::size_t take = std::min<std::size_t>(members.size(), static_cast<std::size_t>(options.samples_per_region));
    std::vector<km::pastel_vec3> samples;
    for (std::size_t k = 0; k < take; ++k) samples.push_back(xyz_of_pixel(photo.rgb, members[k * members.size() / take]));
    const auto want = oracle_search(summarize_colors(samples, options.colors_per_region), palette, options);
    const auto& got = pairs[r];
    const int first = got.swapped ? got.top : got.bottom, second = got.swapped ? got.bottom : got.top;
    // Device and host floats differ by a few ulps; the winner's score must agree to 1e-4 relative either way,
    // and the pair the device chose must be optimal by the oracle's own score to that precision.
    EXPECT_NEAR(got.error, want.error, 1e-4 * want.error) << "region " << r;
    EXPECT_LE(oracle_score(summarize_colors(samples, options.colors_per_region), palette, options, first, second, got.transparency),
              want.error * (1 + 1e-4))
        << "region " << r;
    if (got.error != want.error) continue;
    EXPECT_EQ(first, want.bottom) << "region " << r;
    EXPECT_EQ(second, want.top) << "region " << r;
    EXPECT_EQ(got.transparency, want.transparency) << "region " << r;
  }
}

// A gamut record as the host lays it out for the kernels (append_gamut_record: 11 float4), read back.
struct GamutRecord {
  km::pastel_duotone g;
  km::pastel_ranges source, target;
  km::pastel_duotone_lab lab;
};

GamutRecord gamut_record(const std::vector<float>& table, std::size_t index) {
  const float* r = &table[buffers::kPencilGamuts.bytes_per_entry / sizeof(float) * index];
  const auto vec = [](const float* v) { return km::pastel_vec3_make(v[0], v[1], v[2]); };
  const auto ranges = [](const float* v) { return km::pastel_ranges{v[0], v[1], v[2], v[3]}; };
  return {{vec(r), vec(r + 4), vec(r + 8), vec(r + 12), vec(r + 16)},
          ranges(r + 20),
          ranges(r + 24),
          {vec(r + 28), vec(r + 32), vec(r + 36), vec(r + 40)}};
}

// Every candidate's error as the scalar colour maths gives it, from the samples and gamuts the device read: the
// kernel scores 8 candidates a work-item, so lanes of one item belong to two regions where a region's candidates
// end, and the last launch here (3 candidates) leaves 5 lanes that must store nothing. The buffers hold the last
// launch's candidates and errors first, then the first launch's beyond them.
TEST(ColorSearch, EachLaneScoresItsOwnCandidateAsTheScalarMaths) {
  Fresh fresh;
  const Palette palette = find_palette("artist-24");
  const auto photo = random_photo_regions(fresh, 29);
  ColorSearchOptions options;
  const auto whole = run_search(photo.size, photo.rgb, photo.labels, photo.regions, palette, options);
  const std::uint64_t total = whole.board().get(board::kSearchCandidates);
  ASSERT_GT(total, 64u);
  options.candidates_per_launch = total - 3;
  auto executor = run_search(photo.size, photo.rgb, photo.labels, photo.regions, palette, options);
  const auto samples = read<float>(executor, "pencil-samples");
  const auto gamuts = read<float>(executor, "pencil-pair-gamuts");
  const auto candidates = read<std::uint32_t>(executor, "pencil-candidates");
  const auto errors = read<float>(executor, "pencil-errors");
  ASSERT_EQ(errors.size(), total - 3);
  const std::size_t colors = samples.size() / (8 * static_cast<std::size_t>(photo.regions));
  const auto vec = [](const float* v) { return km::pastel_vec3_make(v[0], v[1], v[2]); };
  std::set<std::uint32_t> regions_seen;
  for (std::size_t i = 0; i < errors.size(); ++i) {
    const std::uint32_t region = candidates[2 * i];
    const GamutRecord record = gamut_record(gamuts, candidates[2 * i + 1]);
    float error = 0.0f, weight = 0.0f;
    for (std::size_t k = 0; k < colors; ++k) {
      const float* sample = &samples[8 * (colors * region + k)];
      float a1, a2;
      km::pastel_map_to_gamut(record.g, record.source, record.target, vec(sample), &a1, &a2);
      error +=
          sample[3] * km::pastel_lowpass_error(record.g, record.lab, a1, a2, vec(sample + 4), options.variance_weight);
      weight += sample[3];
    }
    const float want = weight > 0.0f ? error / weight : 0.0f;
    ASSERT_NEAR(errors[i], want, 1e-5f * std::max(1.0f, want)) << "candidate " << i << " of region " << region;
    regions_seen.insert(region);
  }
  EXPECT_EQ(regions_seen.size(), static_cast<std::size_t>(photo.regions));
}

// Each pixel's two tones as the scalar maths gives them from its region's winning gamut: the kernel takes 8
// pixels a work-item, here of 24 random regions (every item's lanes hold several) on an image whose last item
// is partial (851 pixels).
TEST(PencilDensities, EachLaneMapsItsPixelOntoItsRegionsGamut) {
  Fresh fresh;
  const ImageSize size{37, 23};
  const std::uint32_t regions = 24;
  // A colour of its own per region, with noise, in 8-bit steps as a decoded photo's: the regions win different
  // pairs, in both layer orders.
  std::vector<std::array<float, 3>> bases(regions);
  for (auto& base : bases) base = {fresh.uniform(), fresh.uniform(), fresh.uniform()};
  std::vector<float> rgb(4 * size.pixels(), 1.0f);
  std::vector<std::uint32_t> labels(size.pixels());
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    labels[i] = static_cast<std::uint32_t>(fresh.integer(0, static_cast<int>(regions) - 1));
    for (int c = 0; c < 3; ++c)
      rgb[4 * i + c] =
          std::round(255.0f * std::clamp(bases[labels[i]][c] + fresh.uniform(-0.1f, 0.1f), 0.0f, 1.0f)) / 255.0f;
  }
  Graph graph;
  graph.emplace<HostBuffers>()
      .add("rgb", rgb)
      .add("labels", labels)
      .put(board::kRegionCount, regions)
      .put(board::kLabels, HostLabels(std::make_shared<std::vector<std::uint32_t>>(labels)));
  graph.emplace<ColorSearchStage>(size, find_palette("artist-24"), ColorSearchOptions{});
  graph.emplace<PencilDensitiesStage>(size);
  auto executor = run_all(graph);
  const auto gamuts = read<float>(executor, "pencil-gamuts");
  const auto pairs = read<float>(executor, "pencil-pairs");
  const auto bottom = read<float>(executor, "tone-bottom");
  const auto top = read<float>(executor, "tone-top");
  ASSERT_EQ(bottom.size(), size.pixels());
  int swapped_pixels = 0;
  std::size_t off = 0;  // pixels more than 1e-4 from the oracle
  double worst = 0.0;
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    const GamutRecord record = gamut_record(gamuts, labels[i]);
    float a1, a2;
    km::pastel_map_to_gamut(record.g, record.source, record.target,
                            km::pastel_srgb_to_xyz(km::pastel_vec3_make(rgb[4 * i], rgb[4 * i + 1], rgb[4 * i + 2])),
                            &a1, &a2);
    const bool swapped = pairs[4 * static_cast<std::size_t>(labels[i]) + 3] != 0.0f;
    swapped_pixels += swapped;
    const double miss =
        std::max(std::fabs(bottom[i] - (1.0f - (swapped ? a2 : a1))), std::fabs(top[i] - (1.0f - (swapped ? a1 : a2))));
    worst = std::max(worst, miss);
    off += miss > 1e-4;
  }
  // The device's vector exp2 and log2 in the sRGB curve differ from the host's by ulps, which the mapping's
  // quadratic magnifies near a fold of the gamut (up to 4e-4 on a pixel or two of some seeds, 300 seeds
  // tried); a lane given another pixel's region or place misses on most pixels.
  EXPECT_LE(off, size.pixels() / 100) << "worst " << worst;
  // Both orders of the layers occur.
  EXPECT_GT(swapped_pixels, 0);
  EXPECT_LT(swapped_pixels, static_cast<int>(size.pixels()));
}

// Scored a few regions per launch, the search chooses exactly what it chooses in one launch.
TEST(ColorSearch, ChunksOfRegionsChooseAsOneLaunch) {
  Fresh fresh;
  const Palette palette = find_palette("artist-24");
  const auto photo = random_photo_regions(fresh, 7);
  const ColorSearchOptions whole;
  ColorSearchOptions chunked;
  chunked.candidates_per_launch = 3 * 24 * 24 * 2 - 5;  // two regions per launch, the last launch one
  const auto a = search(photo.size, photo.rgb, photo.labels, photo.regions, palette, whole);
  const auto b = search(photo.size, photo.rgb, photo.labels, photo.regions, palette, chunked);
  for (int r = 0; r < photo.regions; ++r) {
    EXPECT_EQ(a[r].bottom, b[r].bottom) << r;
    EXPECT_EQ(a[r].top, b[r].top) << r;
    EXPECT_EQ(a[r].transparency, b[r].transparency) << r;
    EXPECT_EQ(a[r].error, b[r].error) << r;
  }
}

// The colored-pencil issue's failure: pairs that average to a region's colour with pencils of another hue
// (purple on an orange, green on a steel grey). With the hue prior every pencil drawn on a region with a hue,
// however faint, is near-neutral or within 60 degrees of it, and a grey region gets near-neutral pencils only.
TEST(ColorSearch, DrawsWithPencilsNearTheHueItSees) {
  Fresh fresh;
  const Palette palette = find_palette("artist-24");
  const std::vector<std::array<float, 3>> bases{{0.95f, 0.55f, 0.10f},   // orange
                                                {0.55f, 0.58f, 0.62f},   // steel grey
                                                {0.80f, 0.12f, 0.10f},   // red paint
                                                {0.35f, 0.55f, 0.20f},   // foliage
                                                {0.50f, 0.50f, 0.50f},   // grey
                                                {0.30f, 0.45f, 0.75f},   // sky
                                                {0.70f, 0.55f, 0.40f}};  // skin, wood
  const auto photo = photo_regions(fresh, bases);
  const auto lab_of = [](std::array<float, 3> c) {
    return km::pastel_xyz_to_lab(km::pastel_srgb_to_xyz(km::pastel_vec3_make(c[0], c[1], c[2])));
  };
  const auto chroma = [](km::pastel_vec3 lab) { return std::hypot(lab.y, lab.z); };
  const auto hue_gap = [](km::pastel_vec3 a, km::pastel_vec3 b) {
    const double d = std::fabs(std::atan2(a.z, a.y) - std::atan2(b.z, b.y)) * 180.0 / M_PI;
    return std::min(d, 360.0 - d);
  };
  const auto strays = [&](const std::vector<PencilPair>& pairs) {
    std::vector<std::string> found;
    for (int r = 0; r < photo.regions; ++r) {
      const auto region = lab_of(bases[r]);
      for (int pencil : {pairs[r].bottom, pairs[r].top}) {
        const auto lab = lab_of(palette.pencils[pencil].srgb);
        const bool neutral = chroma(lab) < 20.0f;
        const bool fits = chroma(region) < 2.0f ? neutral : neutral || hue_gap(region, lab) <= 60.0;
        if (!fits) found.push_back("region " + std::to_string(r) + ": " + palette.pencils[pencil].name);
      }
    }
    return found;
  };
  const ColorSearchOptions options;
  const auto found = strays(search(photo.size, photo.rgb, photo.labels, photo.regions, palette, options));
  EXPECT_TRUE(found.empty()) << found.front();
  // Without the prior the colour error alone picks some of those pairs: the prior is what keeps the hues.
  ColorSearchOptions no_prior = options;
  no_prior.hue_prior = 0.0f;
  EXPECT_FALSE(strays(search(photo.size, photo.rgb, photo.labels, photo.regions, palette, no_prior)).empty());
}

// The composite against a plain oracle: each pixel's primaries (coverage) or pigments (thickness) are the
// binomial 5x5 average of its neighbourhood's regions', then the Neugebauer or Kubelka-Munk formula; inside
// a region that is the region's own pair.
TEST(KmComposite, BlendsNeighbouringRegionsPencilsAndFollowsTheFormulas) {
  Fresh fresh;
  const Palette palette = find_palette("artist-24");
  const ImageSize size{37, 29};
  const auto n = size.pixels();
  std::vector<std::uint32_t> labels(n);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) labels[static_cast<std::size_t>(y) * size.width + x] = (x > 12 + y / 3) + 2 * (y > 15);
  auto pairs = std::make_shared<std::vector<PencilPair>>(4);
  for (auto& pair : *pairs) {
    pair.bottom = fresh.integer(0, 23);
    pair.top = (pair.bottom + fresh.integer(1, 23)) % 24;
    pair.transparency = fresh.uniform(0.2f, 0.8f);
  }
  const auto lic_bottom = fresh.floats(n), lic_top = fresh.floats(n), paper = fresh.floats(n);
  for (const bool thickness : {false, true}) {
    KmCompositeOptions options;
    options.density_is_thickness = thickness;
    Graph graph;
    graph.emplace<HostBuffers>().add("lic-bottom", lic_bottom).add("lic-top", lic_top).add("paper", paper).add("labels", labels)
        .add("pencil-pairs", std::vector<float>(16)).put(board::kRegionCount, std::uint32_t{4}).put(board::kPencilPairs, std::shared_ptr<const std::vector<PencilPair>>(pairs));
    graph.emplace<KmCompositeStage>(size, palette, options);
    auto executor = run_all(graph);
    const auto picture = read<float>(executor, "picture");
    const auto linear = [](const std::array<float, 3>& c) {
      return km::pastel_vec3_make(km::pastel_srgb_to_linear(c[0]), km::pastel_srgb_to_linear(c[1]), km::pastel_srgb_to_linear(c[2]));
    };
    const auto ground = linear(options.paper_color);
    // Per region: the four primaries, then bottom K, S and top K, S.
    std::vector<std::array<km::pastel_vec3, 8>> table;
    for (const auto& pair : *pairs) {
      const auto bottom = km::pastel_km_pigment_from(srgb(palette.pencils[pair.bottom]), pair.transparency);
      const auto top = km::pastel_km_pigment_from(srgb(palette.pencils[pair.top]), pair.transparency);
      table.push_back({ground, km::pastel_km_two_layers(top, 0, bottom, 1, ground), km::pastel_km_two_layers(top, 1, bottom, 0, ground),
                       km::pastel_km_two_layers(top, 1, bottom, 1, ground), bottom.k, bottom.s, top.k, top.s});
    }
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * size.width + x;
        std::array<km::pastel_vec3, 8> mixed{};
        double total = 0;
        const double binomial[5] = {1, 4, 6, 4, 1};
        for (int dy = -2; dy <= 2; ++dy)
          for (int dx = -2; dx <= 2; ++dx) {
            if (x + dx < 0 || y + dy < 0 || x + dx >= size.width || y + dy >= size.height) continue;
            const auto w = static_cast<float>(binomial[dx + 2] * binomial[dy + 2]);
            const auto& entry = table[labels[i + dy * size.width + dx]];
            for (int k = 0; k < 8; ++k) mixed[k] = km::pastel_add(mixed[k], km::pastel_scale(entry[k], w));
            total += w;
          }
        for (auto& m : mixed) m = km::pastel_scale(m, static_cast<float>(1.0 / total));
        const float catch_ = 1.0f + options.grain * (2.0f * paper[i] - 1.0f);
        const float db = std::clamp((1.0f - lic_bottom[i]) * catch_, 0.0f, 1.0f), dt = std::clamp((1.0f - lic_top[i]) * catch_, 0.0f, 1.0f);
        const float shade = 1.0f - options.paper_texture * (1.0f - paper[i]);
        km::pastel_vec3 want;
        if (thickness) {
          const km::pastel_km_pigment bottom{mixed[4], mixed[5]}, top{mixed[6], mixed[7]};
          want = km::pastel_km_two_layers(top, dt, bottom, db, km::pastel_scale(ground, shade));
        } else {
          want = km::pastel_add(km::pastel_add(km::pastel_scale(mixed[0], shade * (1 - db) * (1 - dt)), km::pastel_scale(mixed[1], db * (1 - dt))),
                                km::pastel_add(km::pastel_scale(mixed[2], (1 - db) * dt), km::pastel_scale(mixed[3], db * dt)));
        }
        ASSERT_NEAR(picture[4 * i], km::pastel_linear_to_srgb(want.x), 2e-4) << x << "," << y << (thickness ? " thickness" : "");
        ASSERT_NEAR(picture[4 * i + 1], km::pastel_linear_to_srgb(want.y), 2e-4) << x << "," << y;
        ASSERT_NEAR(picture[4 * i + 2], km::pastel_linear_to_srgb(want.z), 2e-4) << x << "," << y;
      }
  }
}

TEST(Palettes, BuiltInSetsAreNamedAndLargeEnough) {
  EXPECT_GE(find_palette("artist-24").pencils.size(), 24u);
  EXPECT_THROW(find_palette("no-such-set"), Error);
  for (const auto& palette : builtin_palettes()) {
    for (const auto& pencil : palette.pencils) {
      EXPECT_FALSE(pencil.name.empty());
      for (float c : pencil.srgb) EXPECT_TRUE(c >= 0.0f && c <= 1.0f);
    }
  }
}

TEST(Palettes, ReadsGimpPalettesAndRejectsMalformedOnes) {
  std::istringstream good("GIMP Palette\nName: Garden\nColumns: 4\n# a comment\n255   0   0\tpoppy red\n 0 128 0 leaf\n10 20 30\n");
  const auto palette = parse_gpl(good, "good.gpl");
  EXPECT_EQ(palette.name, "Garden");
  ASSERT_EQ(palette.pencils.size(), 3u);
  EXPECT_EQ(palette.pencils[0].name, "poppy red");
  EXPECT_FLOAT_EQ(palette.pencils[1].srgb[1], 128.0f / 255.0f);
  EXPECT_EQ(palette.pencils[2].name, "colour 3");
  const auto refused = [](const std::string& text, const std::string& reason) {
    std::istringstream in(text);
    try {
      parse_gpl(in, "bad.gpl");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const Error& error) {
      EXPECT_NE(std::string(error.what()).find(reason), std::string::npos) << error.what();
    }
  };
  refused("", "empty");
  refused("JASC-PAL\n0 0 0 black\n", "line 1: expected the header");
  refused("GIMP Palette\n0 0 0 black\nred green blue\n", "line 3: expected 'R G B name'");
  refused("GIMP Palette\n0 0 300 too blue\n1 1 1 x\n", "line 2: components must be in 0..255");
  refused("GIMP Palette\n0 0 0 only one\n", "fewer than two");
  EXPECT_THROW(read_gpl("/no/such/file.gpl"), Error);
}

}  // namespace
}  // namespace pastel::test

namespace pastel::test {
namespace {

TEST(ColorSearch, KeepsTheUsersPairWhereTheRegionMapNamesOne) {
  Fresh fresh;
  const Palette palette = find_palette("artist-24");
  const ImageSize size{40, 20};
  std::vector<float> rgb(4 * size.pixels(), 1.0f);
  std::vector<std::uint32_t> labels(size.pixels());
  auto map = std::make_shared<std::vector<unsigned char>>(size.pixels(), 0);
  for (std::size_t i = 0; i < size.pixels(); ++i) {
    const bool right = i % size.width >= 20;
    labels[i] = right ? 1 : 0;
    (*map)[i] = right ? 1 : 0;
    for (int c = 0; c < 3; ++c) rgb[4 * i + c] = fresh.uniform(0.2f, 0.8f);
  }
  ColorSearchOptions options;
  options.region_map = map;
  options.allowed_by_row = {{}, {4, 0}};  // row 1: scarlet and lemon yellow, whatever the colours
  Graph graph;
  graph.emplace<HostBuffers>().add("rgb", rgb).add("labels", labels).put(board::kRegionCount, std::uint32_t{2})
      .put(board::kLabels, HostLabels(std::make_shared<std::vector<std::uint32_t>>(labels)));
  graph.emplace<ColorSearchStage>(size, palette, options);
  auto executor = run_all(graph);
  const auto& pairs = *executor.board().get(board::kPencilPairs);
  const std::set<int> chosen{pairs[1].bottom, pairs[1].top};
  EXPECT_EQ(chosen, (std::set<int>{0, 4}));
}

}  // namespace
}  // namespace pastel::test
