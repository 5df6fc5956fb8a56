// Colored pencil: Kubelka-Munk against closed forms, the K/S inversion, the duotone mapping, the device
// pair search against a brute-force oracle, and the GIMP palette reader.
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "host/error.hpp"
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

// The search, brute force in plain loops over the same samples.
PencilPair oracle_search(const std::vector<km::pastel_vec3>& samples, const Palette& palette,
                         const std::vector<float>& transparencies) {
  PencilPair best;
  double best_error = std::numeric_limits<double>::infinity();
  const int n = static_cast<int>(palette.pencils.size());
  for (int first = 0; first < n; ++first)
    for (int second = 0; second < n; ++second)
      for (std::size_t t = 0; t < transparencies.size(); ++t) {
        if (first == second) continue;
        const auto g = km::pastel_pair_gamut(srgb(palette.pencils[first]), srgb(palette.pencils[second]), transparencies[t]);
        const auto ranges = km::pastel_gamut_ranges(g);
        double error = 0;
        for (const auto& c : samples) {
          float a1, a2;
          km::pastel_map_to_gamut(g, ranges, ranges, c, &a1, &a2);
          const auto d = km::pastel_sub(km::pastel_neugebauer(g, a1, a2), c);
          error += km::pastel_dot(d, d);
        }
        if (error < best_error) {
          best_error = error;
          best.bottom = first;
          best.top = second;
          best.transparency = transparencies[t];
        }
      }
  return best;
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
  ColorSearchOptions options;
  options.transparencies = transparencies;
  options.samples_per_region = 100000;  // every pixel, so the oracle sees the same samples
  Graph graph;
  graph.emplace<HostBuffers>().add("rgb", rgb).add("labels", labels).put("region_count", static_cast<std::uint32_t>(regions))
      .put("labels", std::shared_ptr<const std::vector<std::uint32_t>>(std::make_shared<std::vector<std::uint32_t>>(labels)));
  graph.emplace<ColorSearchStage>(size, palette, options);
  auto executor = run_all(graph);
  const auto& pairs = *executor.board().get<std::shared_ptr<const std::vector<PencilPair>>>("pencil_pairs");
  for (int r = 0; r < regions; ++r) {
    const auto& got = pairs[r];
    const int first = got.swapped ? got.top : got.bottom, second = got.swapped ? got.bottom : got.top;
    const auto want = oracle_search(painted[r], palette, transparencies);
    EXPECT_EQ(first, want.bottom) << "region " << r;
    EXPECT_EQ(second, want.top) << "region " << r;
    EXPECT_EQ(got.transparency, want.transparency) << "region " << r;
    // The painted pair reproduces its region up to the test's 4-digit XYZ-to-sRGB matrix (about 1e-7 per
    // sample), so it is the optimum; a wrong pair costs orders of magnitude more.
    EXPECT_LT(got.error / painted[r].size(), 1e-6) << "region " << r;
    EXPECT_TRUE((first == truth[r][0] && second == truth[r][1]) || (first == truth[r][1] && second == truth[r][0]))
        << "region " << r << ": got " << palette.pencils[first].name << " + " << palette.pencils[second].name
        << ", painted with " << palette.pencils[truth[r][0]].name << " + " << palette.pencils[truth[r][1]].name;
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
  graph.emplace<HostBuffers>().add("rgb", rgb).add("labels", labels).put("region_count", std::uint32_t{2})
      .put("labels", std::shared_ptr<const std::vector<std::uint32_t>>(std::make_shared<std::vector<std::uint32_t>>(labels)));
  graph.emplace<ColorSearchStage>(size, palette, options);
  auto executor = run_all(graph);
  const auto& pairs = *executor.board().get<std::shared_ptr<const std::vector<PencilPair>>>("pencil_pairs");
  const std::set<int> chosen{pairs[1].bottom, pairs[1].top};
  EXPECT_EQ(chosen, (std::set<int>{0, 4}));
}

}  // namespace
}  // namespace pastel::test
