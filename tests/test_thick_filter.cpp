// The thick filter (eq. 4): the exact method against a double-precision oracle, its limits and the paper's
// Fig. 13; the fast method against its own oracle, and against the exact method on random inputs and the
// sample photo for every preset, measured against the exact filter's own rounding.
#include <algorithm>
#include <cmath>
#include <string>

#include "host/error.hpp"
#include "pipeline/bilateral_levels.hpp"
#include "pipeline/filter_accuracy.hpp"
#include "pipeline/presets.hpp"
#include "pipeline/stages/thick_filter_stage.hpp"
#include "pipeline/stroke_table.hpp"
#include "tests/oracles.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

struct FilterInputs {
  ImageSize size;
  std::vector<float> noise, luma, direction;
  int planes;
};

FilterInputs random_inputs(Fresh& fresh, ImageSize size, int planes) {
  FilterInputs in{size, {}, fresh.floats(size.pixels()), {}, planes};
  for (std::size_t i = 0; i < size.pixels() * planes; ++i) {
    const float d = fresh.uniform() < 0.3f ? 0.0f : fresh.uniform();
    in.noise.insert(in.noise.end(), {d * fresh.uniform(), d * fresh.uniform(), d * fresh.uniform(), d});
  }
  // A smoothly turning direction field, as ETF gives.
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const float a = 0.15f * x + 0.1f * y;
      in.direction.insert(in.direction.end(), {std::cos(a), std::sin(a)});
    }
  return in;
}

// A random stroke for the oracle tests: S up to 9, T up to 3, τ up to 50 degrees (a thin line when `thin`).
StrokeParams random_stroke(Fresh& fresh, bool thin) {
  StrokeParams stroke;
  stroke.along = fresh.integer(0, 9);
  stroke.across = thin ? 0 : fresh.integer(0, 3);
  stroke.spread_degrees = thin ? 0.0f : fresh.uniform(0.0f, 50.0f);
  return stroke;
}

std::vector<float> run_filter(const FilterInputs& in, const StrokeParams& stroke, const ThickFilterOptions& options) {
  Graph graph;
  graph.emplace<HostBuffers>()
      .add("noise", in.noise)
      .add("luma", in.luma)
      .add("direction", in.direction)
      .add("param-labels", std::vector<unsigned char>(in.size.pixels(), 0))
      .add("strokes", stroke_rows({stroke}))
      .add("labels", std::vector<std::uint32_t>(in.size.pixels(), 0));
  graph.emplace<ThickFilterStage>(in.size, in.planes, options, stroke_rows({stroke}));
  auto executor = run_all(graph);
  return read<float>(executor, "filtered");
}

TEST(ThickFilter, MatchesTheOracleOnRandomInputs) {
  Fresh fresh;
  for (int trial = 0; trial < 4; ++trial) {
    const ImageSize size{fresh.integer(1, 37), fresh.integer(1, 23)};
    const int planes = fresh.integer(1, 3);
    const auto in = random_inputs(fresh, size, planes);
    const StrokeParams stroke = random_stroke(fresh, trial == 0);
    ThickFilterOptions options;
    options.method = FilterMethod::Exact;
    options.intensity_sigma = fresh.uniform(0.05f, 1.0f);
    const auto got = run_filter(in, stroke, options);
    const auto want = oracle::thick_filter(in.noise, planes, in.luma, in.direction, size,
                                           {stroke.along, stroke.across, stroke.spread_degrees * M_PI / 180.0},
                                           options.angle_step_degrees * M_PI / 180.0, options.angle_sigma_ratio,
                                           options.intensity_sigma);
    // Nearest sampling: a float position within 1e-6 of a half pixel may round the other way than the
    // double one, moving one sample of hundreds in all four values of a pixel's plane; everything else
    // agrees to float precision. Such ties fall along a curve of pixels (seen: a diagonal of 4 pixels in
    // a 9x12 image, in every plane), so the pixels that differ are held to 1% of those compared or one
    // image side's length a plane, whichever is more.
    std::size_t close = 0, counted = 0;
    for (std::size_t p = 0; p < want.size() / 4; ++p) {
      if (want[4 * p + 3] < 1e-3) continue;  // colour of (almost) empty pixels is undefined
      ++counted;
      bool agrees = true;
      for (std::size_t i = 4 * p; i < 4 * p + 4; ++i) {
        agrees &= std::fabs(got[i] - want[i]) < 1e-4;
        ASSERT_NEAR(got[i], want[i], 0.05) << "value " << i;
      }
      close += agrees;
    }
    const auto ties = static_cast<std::size_t>(planes * std::max(size.width, size.height));
    EXPECT_GE(close + std::max(ties, counted / 100), counted) << "trial " << trial;
  }
}

// Both methods normalize by their own weights: a constant field comes back unchanged (the fast one to its
// half-precision storage, relative error 5e-4).
TEST(ThickFilter, AConstantFieldStaysConstant) {
  Fresh fresh;
  const ImageSize size{30, 20};
  auto in = random_inputs(fresh, size, 2);
  const float d = fresh.uniform(0.1f, 1.0f), r = fresh.uniform();
  for (std::size_t i = 0; i < in.noise.size(); i += 4) {
    in.noise[i] = d * r;
    in.noise[i + 1] = d * r;
    in.noise[i + 2] = d * r;
    in.noise[i + 3] = d;
  }
  StrokeParams stroke;
  stroke.along = 7;
  stroke.across = 2;
  stroke.spread_degrees = 30;
  for (const auto method : {FilterMethod::Exact, FilterMethod::Fast}) {
    ThickFilterOptions options;
    options.method = method;
    const float tolerance = method == FilterMethod::Exact ? 1e-5f : 1e-3f;
    const auto got = run_filter(in, stroke, options);
    for (std::size_t i = 0; i < got.size(); i += 4) {
      ASSERT_NEAR(got[i], r, tolerance);
      ASSERT_NEAR(got[i + 3], d, tolerance);
    }
  }
}

TEST(ThickFilter, SharpBoundariesNeverMixRegions) {
  Fresh fresh;
  const ImageSize size{24, 16};
  auto in = random_inputs(fresh, size, 1);
  std::vector<std::uint32_t> labels(size.pixels());
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      labels[y * size.width + x] = x < 12 ? 0 : 1;
      const float v = x < 12 ? 0.2f : 0.9f;
      for (int c = 0; c < 4; ++c) in.noise[4 * (y * size.width + x) + c] = c == 3 ? 1.0f : v;
    }
  StrokeParams stroke;
  stroke.along = 8;
  stroke.across = 3;
  stroke.spread_degrees = 40;
  ThickFilterOptions options;
  options.sharp_boundaries = true;
  Graph graph;
  graph.emplace<HostBuffers>()
      .add("noise", in.noise).add("luma", in.luma).add("direction", in.direction)
      .add("param-labels", std::vector<unsigned char>(size.pixels(), 0)).add("strokes", stroke_rows({stroke}))
      .add("labels", labels);
  graph.emplace<ThickFilterStage>(size, 1, options, stroke_rows({stroke}));
  auto executor = run_all(graph);
  const auto got = read<float>(executor, "filtered");
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) ASSERT_NEAR(got[4 * (y * size.width + x)], x < 12 ? 0.2f : 0.9f, 1e-5);
}

// Fig. 13: the 5x5 max - min of a thick-filtered stroke patch sits near zero; a thin filter's does not.
TEST(ThickFilter, PaperFigure13ThickSmearsFarSmootherThanThin) {
  Fresh fresh;
  const ImageSize size{96, 96};
  FilterInputs in{size, {}, std::vector<float>(size.pixels(), 0.5f), {}, 1};
  // Bold-noise-like input: horizontal runs of random length and tone, with gaps.
  in.noise.assign(4 * size.pixels(), 0.0f);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width;) {
      const int run = fresh.integer(4, 30);
      const float tone = fresh.uniform(0.2f, 0.9f);
      const bool filled = fresh.uniform() < 0.6f;
      for (int k = 0; k < run && x < size.width; ++k, ++x) {
        if (!filled) continue;
        for (int c = 0; c < 3; ++c) in.noise[4 * (y * size.width + x) + c] = tone;
        in.noise[4 * (y * size.width + x) + 3] = 1.0f;
      }
    }
  }
  in.direction.assign(2 * size.pixels(), 0.0f);
  for (std::size_t i = 0; i < size.pixels(); ++i) in.direction[2 * i] = 1.0f;
  const auto spread_of = [&](const std::vector<float>& filtered) {
    // The rendered tone over white paper, in 0..255, then the mean 5x5 max - min over the inner patch.
    std::vector<double> tone(size.pixels());
    for (std::size_t i = 0; i < size.pixels(); ++i) {
      const double d = filtered[4 * i + 3];
      tone[i] = 255.0 * (d * filtered[4 * i] + (1 - d) * (1 - d));
    }
    double sum = 0;
    int count = 0;
    for (int y = 20; y < size.height - 20; ++y)
      for (int x = 20; x < size.width - 20; ++x) {
        double lo = 1e9, hi = -1e9;
        for (int dy = -2; dy <= 2; ++dy)
          for (int dx = -2; dx <= 2; ++dx) {
            lo = std::min(lo, tone[(y + dy) * size.width + x + dx]);
            hi = std::max(hi, tone[(y + dy) * size.width + x + dx]);
          }
        sum += hi - lo;
        ++count;
      }
    return sum / count;
  };
  StrokeParams thin;
  thin.along = 15;
  thin.across = 0;
  thin.spread_degrees = 0;
  StrokeParams thick = thin;
  thick.across = 8;
  thick.spread_degrees = 35;
  const double thin_spread = spread_of(run_filter(in, thin, {}));
  const double thick_spread = spread_of(run_filter(in, thick, {}));
  EXPECT_LT(thick_spread, 0.4 * thin_spread) << "thick " << thick_spread << " thin " << thin_spread;
}

TEST(FastThickFilter, MatchesItsOracleOnRandomInputs) {
  Fresh fresh;
  for (int trial = 0; trial < 6; ++trial) {
    const ImageSize size{fresh.integer(1, 37), fresh.integer(1, 29)};
    const int planes = fresh.integer(1, 3);
    const auto in = random_inputs(fresh, size, planes);
    const StrokeParams stroke = random_stroke(fresh, trial == 0);
    ThickFilterOptions options;
    options.orientations = fresh.integer(4, 32);
    options.intensity_bins = fresh.integer(2, 8);
    const double finest = finest_resolved_sigma(options.intensity_bins, kMaxRangeWeightError);
    options.intensity_sigma = fresh.uniform(static_cast<float>(std::max(0.1, finest)), 1.0f);
    const auto got = run_filter(in, stroke, options);
    const auto want = oracle::fast_thick_filter(
        in.noise, planes, in.luma, in.direction, size, {stroke.along, stroke.across, stroke.spread_degrees * M_PI / 180.0},
        options.angle_step_degrees * M_PI / 180.0, options.angle_sigma_ratio, options.intensity_sigma,
        options.orientations, fit_bilateral_levels(options.intensity_sigma, options.intensity_bins));
    // Sums are stored as halves (relative error 5e-4 each time one is stored); colour is a ratio of two such
    // sums, so only where the density is not tiny, and relative as well (one seed in many gave 0.38%).
    for (std::size_t i = 0; i < want.size(); ++i) {
      const bool colour = i % 4 != 3;
      if (colour && want[i / 4 * 4 + 3] < 0.05) continue;
      ASSERT_NEAR(got[i], want[i], 2e-3 + (colour ? 5e-3 * std::fabs(want[i]) : 0.0)) << "trial " << trial << " value " << i;
    }
  }
}

// Bands of 8 rows (with their halo) give what one band gives: the boxes see the same samples. A band starts
// its running sums at its own first row, so a stored half can round the other way: up to one half-precision
// step (2^-11 of a value at most 1).
TEST(FastThickFilter, BandsOfRowsMatchTheWholeImage) {
  Fresh fresh;
  const ImageSize size{fresh.integer(20, 50), fresh.integer(60, 90)};
  const auto in = random_inputs(fresh, size, 2);
  StrokeParams stroke = random_stroke(fresh, false);
  stroke.along = fresh.integer(3, 9);
  ThickFilterOptions banded;
  banded.band_bytes = 1;
  const auto whole = run_filter(in, stroke, {});
  const auto bands = run_filter(in, stroke, banded);
  for (std::size_t i = 0; i < whole.size(); ++i) {
    if (i % 4 != 3 && whole[i / 4 * 4 + 3] < 0.05f) continue;
    ASSERT_NEAR(bands[i], whole[i], 5e-4) << "value " << i;
  }
}

// Grey noise (charcoal's): the monochrome filter, one channel for the three, draws the full one's values bit
// for bit, over one or two layers.
TEST(FastThickFilter, MonochromeMatchesTheFullFilterOnGreyNoise) {
  Fresh fresh;
  for (const int planes : {1, 2}) {
    const ImageSize size{fresh.integer(20, 60), fresh.integer(20, 60)};
    auto in = random_inputs(fresh, size, planes);
    for (std::size_t i = 0; i < in.noise.size(); i += 4) in.noise[i + 1] = in.noise[i + 2] = in.noise[i];
    const StrokeParams stroke = random_stroke(fresh, false);
    ThickFilterOptions monochrome;
    monochrome.monochrome = true;
    EXPECT_EQ(run_filter(in, stroke, monochrome), run_filter(in, stroke, {})) << planes << " layers";
  }
}

TEST(FastThickFilter, LevelsFitTheRangeWeight) {
  for (const double sigma : {0.1, 0.2, 0.5}) {
    const auto fit = fit_bilateral_levels(sigma, default_bilateral_levels(sigma));
    double worst = 0;
    for (int a = 0; a <= 100; ++a)
      for (int b = 0; b <= 100; ++b) {
        const double x = a / 100.0, y = b / 100.0;
        const double want = std::exp(-(x - y) * (x - y) / (2 * sigma * sigma));
        worst = std::max(worst, std::abs(approximate_range_weight(fit, sigma, x, y) - want));
      }
    EXPECT_LT(worst, 0.02) << "sigma " << sigma << " with " << fit.levels << " levels";
  }
}

TEST(FastThickFilter, RefusesAnIntensitySigmaItsLevelsCannotResolve) {
  Fresh fresh;
  const ImageSize size{16, 16};
  const auto rows = stroke_rows({random_stroke(fresh, false)});
  for (int trial = 0; trial < 4; ++trial) {
    ThickFilterOptions options;
    options.intensity_bins = trial == 0 ? 16 : fresh.integer(2, 16);
    const double finest = finest_resolved_sigma(options.intensity_bins, kMaxRangeWeightError);
    const auto error_at = [&](double sigma) {
      return worst_range_weight_error(fit_bilateral_levels(sigma, options.intensity_bins), sigma);
    };
    ASSERT_LE(error_at(finest), kMaxRangeWeightError) << options.intensity_bins << " levels";
    ASSERT_GT(error_at(finest / 1.01), kMaxRangeWeightError) << options.intensity_bins << " levels";
    options.intensity_sigma = static_cast<float>(finest * 1.001);
    EXPECT_NO_THROW(ThickFilterStage(size, 1, options, rows)) << options.intensity_bins << " levels";
    options.intensity_sigma = static_cast<float>(finest / 1.02);
    EXPECT_THROW(ThickFilterStage(size, 1, options, rows), Error) << options.intensity_bins << " levels";
    options.method = FilterMethod::Exact;  // samples the weight itself: any σ
    EXPECT_NO_THROW(ThickFilterStage(size, 1, options, rows)) << options.intensity_bins << " levels";
  }
  // At 16 levels a σ of 0.005 left nothing but paper; every default level count resolves its σ.
  ThickFilterOptions fine;
  fine.intensity_sigma = 0.005f;
  EXPECT_THROW(ThickFilterStage(size, 1, fine, rows), Error);
  for (const float sigma : {0.07f, 0.1f, 0.2f, 0.5f, 1.0f, 10.0f}) {
    fine.intensity_sigma = sigma;
    EXPECT_NO_THROW(ThickFilterStage(size, 1, fine, rows)) << "sigma " << sigma;
  }
}

TEST(ThickFilter, RefusesExactWorkBeyondItsBoundAndNamesTheTime) {
  ThickFilterOptions exact;
  exact.method = FilterMethod::Exact;
  StrokeParams extreme;
  extreme.along = 200;
  extreme.across = 50;
  extreme.spread_degrees = 90;
  // 13 angles x 401 x 101 samples a pixel: 1.3e11 on 600x400, some twelve minutes on two cores.
  try {
    ThickFilterStage(ImageSize{600, 400}, 1, exact, stroke_rows({extreme}));
    FAIL() << "the extreme exact filter was accepted";
  } catch (const Error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("min on a 2-core CPU"), std::string::npos) << message;
    EXPECT_NE(message.find("--filter fast"), std::string::npos) << message;
  }
  EXPECT_NO_THROW(ThickFilterStage(ImageSize{8, 8}, 1, exact, stroke_rows({extreme})));
  // The heaviest preset, as the benchmarks run it exactly, stays inside the bound.
  EXPECT_NO_THROW(ThickFilterStage(ImageSize{1024, 678}, 3, exact, stroke_rows({find_preset("all-smearing").stroke})));
  exact.sharp_boundaries = true;  // sharp boundaries take the exact filter whatever the method
  exact.method = FilterMethod::Fast;
  EXPECT_THROW(ThickFilterStage(ImageSize{600, 400}, 1, exact, stroke_rows({extreme})), Error);
}

// Mean absolute difference of premultiplied (d c, d), in 1/255 units.
double premultiplied_error(const std::vector<float>& got, const std::vector<float>& want) {
  double sum = 0;
  for (std::size_t i = 0; i < want.size(); i += 4) {
    for (int c = 0; c < 3; ++c) sum += std::abs(got[i + c] * got[i + 3] - want[i + c] * want[i + 3]);
    sum += std::abs(got[i + 3] - want[i + 3]);
  }
  return 255.0 * sum / static_cast<double>(want.size());
}

// Any discretization of eq. 4 is as good as its sampling: the exact filter itself moves by its "floor" when
// its nearest-pixel lattice shifts by a third of a pixel. The fast one must stay within twice that of the
// exact filter, on every preset's S, T and τ.
TEST(FastThickFilter, EveryPresetStaysNearTheExactFilterOnRandomInputs) {
  Fresh fresh;
  const ImageSize size{56, 44};
  const auto in = random_inputs(fresh, size, 1);
  for (const auto& preset : presets()) {
    ThickFilterOptions exact;
    exact.method = FilterMethod::Exact;
    ThickFilterOptions shifted = exact;
    shifted.sample_offset = 1.0f / 3.0f;
    const auto reference = run_filter(in, preset.stroke, exact);
    const double floor = premultiplied_error(run_filter(in, preset.stroke, shifted), reference);
    const double fast = premultiplied_error(run_filter(in, preset.stroke, {}), reference);
    EXPECT_LT(fast, 2.0 * floor) << preset.name << ": fast " << fast << ", floor " << floor;
  }
}

// The sample photo through the whole pastel style, every preset: the picture's mean absolute difference
// per channel under 1/255 and its 99th percentile under 8/255, or both within 10% of the exact filter's own
// floor (thin boxes with 24 directions sit at the floor, a little above or below).
TEST(FastThickFilter, EveryPresetDrawsTheSamplePhotoAsTheExactFilterDoes) {
  const auto image = std::make_shared<RawImage>(sample_photo(128));
  for (const auto& preset : presets()) {
    StyleOptions options;
    options.region_strokes = {preset.stroke};
    const FilterAccuracy accuracy = compare_filters(runtime(), image, options, true);
    for (std::size_t c = 0; c < 3; ++c) {
      EXPECT_LT(accuracy.picture[c].mean, std::max(1.0, 1.1 * accuracy.floor_picture[c].mean))
          << preset.name << " channel " << c;
      EXPECT_LT(accuracy.picture[c].p99, std::max(8.0, 1.1 * accuracy.floor_picture[c].p99))
          << preset.name << " channel " << c;
    }
  }
}

}  // namespace
}  // namespace pastel::test
