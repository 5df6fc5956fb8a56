// The whole pastel style: determinism, every input format, tiny images, per-region presets.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iterator>
#include <set>
#include <tuple>

#include "host/error.hpp"
#include "pipeline/styles.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

std::shared_ptr<RawImage> synthetic_photo(Fresh& fresh, ImageSize size, int channels, int bytes) {
  auto image = std::make_shared<RawImage>();
  image->size = size;
  image->channels = channels;
  image->bytes_per_sample = bytes;
  image->samples.resize(size.pixels() * channels * bytes);
  const double max = bytes == 1 ? 255 : 65535;
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      for (int c = 0; c < channels; ++c) {
        // A red disc (channel 2: samples are BGR) on a gradient, plus noise: edges, flat parts, texture.
        const double disc = std::hypot(x - size.width / 2.0, y - size.height / 2.0) < size.height / 3.0 ? 0.6 : 0.0;
        double v = std::clamp(0.2 + 0.3 * x / size.width + disc * (c == 2) + 0.05 * fresh.uniform(), 0.0, 1.0);
        if (c == 3) v = 1.0;
        const std::size_t at = (static_cast<std::size_t>(y) * size.width + x) * channels + c;
        if (bytes == 1) {
          image->samples[at] = static_cast<unsigned char>(std::lround(v * max));
        } else {
          const auto s = static_cast<std::uint16_t>(std::lround(v * max));
          std::memcpy(&image->samples[2 * at], &s, 2);
        }
      }
  return image;
}

StyleOptions small_options() {
  StyleOptions options;
  options.region_strokes = {find_preset("building").stroke};
  options.region_strokes[0].along = 8;  // keep the test fast
  return options;
}

// Out-of-range options are refused in the library's own words, the field as StyleOptions spells it (the
// command line maps these to its flags).
TEST(PastelStyle, ValidationNamesTheFieldsOfStyleOptions) {
  Fresh fresh;
  const std::vector<std::pair<std::string, std::function<void(StyleOptions&)>>> cases{
      {"layers", [&](StyleOptions& o) { o.layers = fresh.integer(9, 100); }},
      {"etf.radius", [&](StyleOptions& o) { o.etf.radius = fresh.integer(21, 99); }},
      {"segment.sigma", [&](StyleOptions& o) { o.segment.sigma = fresh.uniform(10.5f, 50.0f); }},
      {"filter.intensity_bins", [&](StyleOptions& o) { o.filter.intensity_bins = fresh.integer(17, 64); }},
      {"pencil.noise.lambda2", [&](StyleOptions& o) { o.pencil.noise.lambda2 = fresh.uniform(1.5f, 9.0f); }},
      {"pencil.lic.steps", [&](StyleOptions& o) { o.pencil.lic.steps = fresh.integer(201, 999); }},
      {"colored.lic.steps", [&](StyleOptions& o) { o.colored.lic.steps = -fresh.integer(1, 9); }},
      {"colored.search.hue_prior", [&](StyleOptions& o) { o.colored.search.hue_prior = fresh.uniform(4.5f, 9.0f); }},
      {"stroke.length", [&](StyleOptions& o) { o.region_strokes[0].length = fresh.uniform(401.0f, 900.0f); }},
      {"stroke.across", [&](StyleOptions& o) { o.region_strokes[0].across = fresh.integer(51, 99); }},
      {"stroke.density", [&](StyleOptions& o) { o.region_strokes[0].density = fresh.uniform(0.0f, 0.009f); }}};
  for (const auto& [field, spoil] : cases) {
    StyleOptions options;
    spoil(options);
    try {
      validate(options, ImageSize{64, 48});
      ADD_FAILURE() << field << " accepted";
    } catch (const Error& error) {
      EXPECT_EQ(std::string(error.what()).rfind(field + " must be", 0), 0u) << error.what();
    }
  }
}

// The files in PoCL's kernel cache (POCL_CACHE_DIR, where the suite gives this test one of its own): PoCL
// compiles a kernel for each work-group size it is launched with, into a folder of its own there.
std::set<std::string> pocl_cache_entries() {
  std::set<std::string> entries;
  const char* folder = std::getenv("POCL_CACHE_DIR");
  std::error_code error;
  if (!folder) return entries;
  for (auto it = std::filesystem::recursive_directory_iterator(folder, error);
       !error && it != std::filesystem::recursive_directory_iterator(); it.increment(error)) {
    const auto name = it->path().filename().string();
    if (name != "last_accessed" && name.rfind("tempfile_", 0) != 0) entries.insert(it->path().string());
  }
  return entries;
}

// What a render declares it will build (render_programs: a start with empty caches builds it ahead in a
// second process) is what it asks the program cache for, in every style and with the options that change a
// program: the detail pass and the lines, the exact filter, sharp boundaries, the thickness mixing; the
// colour search's too, whose palette width (the photo decides it) is an argument, not a define.
TEST(PastelStyle, DeclaresTheProgramsItBuilds) {
  Fresh fresh;
  const auto photo = synthetic_photo(fresh, {fresh.integer(120, 160), fresh.integer(90, 120)}, 3, 1);
  std::vector<std::tuple<std::string, Style, std::function<void(StyleOptions&)>>> cases;
  for (const auto& def : style_registry()) cases.emplace_back(def.name, def.style, [](StyleOptions&) {});
  cases.emplace_back("pastel, detail and lines", Style::Pastel, [](StyleOptions& o) {
    o.detail.strength = 0.5f;
    o.lines.strength = 0.5f;
  });
  cases.emplace_back("charcoal, exact filter", Style::Charcoal,
                     [](StyleOptions& o) { o.filter.method = FilterMethod::Exact; });
  cases.emplace_back("pastel, sharp boundaries", Style::Pastel,
                     [](StyleOptions& o) { o.filter.sharp_boundaries = true; });
  cases.emplace_back("colored pencil, sharp boundaries and thickness", Style::ColoredPencil, [](StyleOptions& o) {
    o.colored.sharp_boundaries = true;
    o.colored.composite.density_is_thickness = true;
  });
  for (const auto& [name, style, change] : cases) {
    SCOPED_TRACE(name);
    StyleOptions options = small_options();
    options.seed = fresh.seed();
    change(options);
    Runtime alone(runtime().device());
    render(alone, style, photo, options);
    const auto& asked = alone.programs().requested();
    const auto listed = render_programs(style, photo, options);
    EXPECT_EQ(program_names(listed), program_names(asked));
    EXPECT_EQ(listed.size(), program_names(listed).size()) << "a program listed twice";
  }
}

// A photo of a size the process has not drawn compiles nothing: every style at three sizes, after the first
// of them neither the program cache nor the driver (PoCL's cache folder, where the suite names one) builds
// anything more. One size is under 65536 pixels, where PoCL would compile a kernel apart ("smallgrid" in its
// cache) had its ranges not been padded past that.
TEST(PastelStyle, ANewImageSizeCompilesNothing) {
  Fresh fresh;
  const ImageSize sizes[3] = {{fresh.integer(290, 320), fresh.integer(230, 250)},
                              {fresh.integer(60, 90), fresh.integer(44, 64)},
                              {fresh.integer(361, 400), fresh.integer(271, 300)}};
  const bool watching_pocl = std::getenv("POCL_CACHE_DIR") != nullptr;
  for (const auto& def : style_registry()) {
    SCOPED_TRACE(def.name);
    StyleOptions options = small_options();
    options.seed = fresh.seed();
    render(runtime(), def.style, synthetic_photo(fresh, sizes[0], 3, 1), options);
    const std::size_t builds = runtime().programs().builds();
    const auto compiled = pocl_cache_entries();
    EXPECT_EQ(!compiled.empty(), watching_pocl);
    for (int k = 1; k < 3; ++k) {
      render(runtime(), def.style, synthetic_photo(fresh, sizes[k], 3, 1), options);
      EXPECT_EQ(runtime().programs().builds(), builds) << sizes[k].width << "x" << sizes[k].height;
      const auto now = pocl_cache_entries();
      std::vector<std::string> added;
      std::set_difference(now.begin(), now.end(), compiled.begin(), compiled.end(), std::back_inserter(added));
      EXPECT_TRUE(added.empty()) << sizes[k].width << "x" << sizes[k].height << ": PoCL compiled "
                                 << (added.empty() ? "" : added.front());
    }
  }
}

TEST(PastelStyle, SameSeedSameImageOtherSeedOtherImage) {
  Fresh fresh;
  const auto image = synthetic_photo(fresh, {96, 64}, 3, 1);
  auto options = small_options();
  options.seed = fresh.seed();
  const auto a = render(runtime(), Style::Pastel, image, options).picture;
  const auto b = render(runtime(), Style::Pastel, image, options).picture;
  options.seed ^= 0x1234567u;
  const auto c = render(runtime(), Style::Pastel, image, options).picture;
  EXPECT_EQ(a.data, b.data);
  EXPECT_NE(a.data, c.data);
}

TEST(PastelStyle, RendersEveryFormatAndTinySizes) {
  Fresh fresh;
  for (ImageSize size : {ImageSize{1, 1}, ImageSize{2, 3}, ImageSize{17, 9}, ImageSize{300, 5}}) {
    for (auto [channels, bytes] : {std::pair{1, 1}, std::pair{3, 1}, std::pair{4, 1}, std::pair{3, 2}, std::pair{4, 2}}) {
      const auto image = synthetic_photo(fresh, size, channels, bytes);
      const auto rendering = render(runtime(), Style::Pastel, image, small_options());
      ASSERT_EQ(rendering.picture.data.size(), 3 * size.pixels());
      for (float v : rendering.picture.data) {
        ASSERT_TRUE(std::isfinite(v));
        ASSERT_GE(v, 0.0f);
        ASSERT_LE(v, 1.0f);
      }
    }
  }
}

TEST(PastelStyle, EveryStyleRendersAtAPowerOfTwoSize) {
  // 512x512 is where PoCL picks work-groups of 4096 for kernels launched without a local size: a kernel with
  // a large private array then overflows the worker thread's stack.
  Fresh fresh;
  const ImageSize size{512, 512};
  const auto image = synthetic_photo(fresh, size, 3, 1);
  for (const auto& def : style_registry()) {
    const Style style = def.style;
    const auto picture = render(runtime(), style, image, small_options()).picture;
    ASSERT_EQ(picture.data.size(), 3 * size.pixels());
    EXPECT_TRUE(std::all_of(picture.data.begin(), picture.data.end(), [](float v) { return v >= 0 && v <= 1; }));
  }
}

// From a quarter megapixel up, pastel, charcoal and the pencils at full-size presets find their regions on
// the photo at half size (the segmentation reduced, its labels carried back); below it at full size, and so
// do such pencils whose outlines are the regions' at any size.
TEST(PastelStyle, SegmentsPhotosFromAQuarterMegapixelAtHalfSize) {
  Fresh fresh;
  const auto halves = [&](Style style, ImageSize size, const StyleOptions& options = {}) {
    Graph graph;
    build_graph(graph, style, synthetic_photo(fresh, size, 3, 1), options);
    bool reduced = false, expanded = false;
    for (const auto& stage : graph.stages()) {
      reduced |= stage->name() == "reduce-segment-rgb";
      expanded |= stage->name() == "segment-expand";
    }
    EXPECT_EQ(reduced, expanded);
    return reduced;
  };
  for (const Style style : {Style::Pastel, Style::Charcoal, Style::PencilClassic}) {
    SCOPED_TRACE(style_name(style));
    EXPECT_TRUE(halves(style, {512, 512}));
    EXPECT_TRUE(halves(style, {1024, 678}));
    EXPECT_FALSE(halves(style, {511, 512}));
    EXPECT_FALSE(halves(style, {600, 400}));
  }
  for (const auto source : {OutlineSource::Regions, OutlineSource::Both}) {
    StyleOptions region_outlines;
    region_outlines.pencil.outline_source = source;
    EXPECT_FALSE(halves(Style::PencilClassic, {1024, 678}, region_outlines));
  }
}

TEST(PastelStyle, PigmentFollowsThePhotograph) {
  // The red disc must come out redder than its surroundings: the colours come from the picture.
  Fresh fresh;
  const ImageSize size{120, 90};
  const auto image = synthetic_photo(fresh, size, 3, 1);
  const auto picture = render(runtime(), Style::Pastel, image, small_options()).picture;
  double inside = 0, outside = 0;
  int n_in = 0, n_out = 0;
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const double r = std::hypot(x - 60.0, y - 45.0);
      const double redness = picture.at(x, y, 0) - picture.at(x, y, 2);
      if (r < 20) inside += redness, ++n_in;
      if (r > 40) outside += redness, ++n_out;
    }
  EXPECT_GT(inside / n_in, outside / n_out + 0.2);
}

TEST(PastelStyle, RegionMapSelectsEachRegionsPreset) {
  Fresh fresh;
  const ImageSize size{80, 60};
  const auto image = synthetic_photo(fresh, size, 3, 1);
  auto options = small_options();
  options.region_strokes.push_back(find_preset("skin").stroke);
  options.region_strokes[1].along = 6;
  auto map = std::make_shared<std::vector<unsigned char>>(size.pixels(), 0);
  for (int y = 0; y < size.height; ++y)
    for (int x = 40; x < size.width; ++x) (*map)[y * size.width + x] = 1;
  options.region_map = map;
  Executor executor(runtime());
  executor.keep_everything(true);
  render(runtime(), Style::Pastel, image, options, &executor);
  EXPECT_EQ(read<unsigned char>(executor, "param-labels"), *map);
  // Tiny skin darts (2 x 1) on the right are many more than building darts (35 x 3) on the left.
  const auto count = executor.board().get(board::kDartCount);
  const auto shapes = read<float>(executor, "dart-shape");
  std::size_t right = 0;
  for (std::uint32_t k = 0; k < count; ++k) right += shapes[4 * k] >= 40.0f;
  EXPECT_GT(right, 10 * (count - right));
}

TEST(PastelStyle, RejectsOutOfRangeOptions) {
  Fresh fresh;
  const auto image = synthetic_photo(fresh, {16, 16}, 3, 1);
  auto options = small_options();
  options.layers = 0;
  EXPECT_THROW(render(runtime(), Style::Pastel, image, options), Error);
  options = small_options();
  options.region_strokes[0].length = 0;
  EXPECT_THROW(render(runtime(), Style::Pastel, image, options), Error);
  options = small_options();
  options.region_map = std::make_shared<std::vector<unsigned char>>(3, 0);
  EXPECT_THROW(render(runtime(), Style::Pastel, image, options), Error);
}

// A stage's share of the up-front estimate.
double stage_seconds(Style style, std::shared_ptr<const RawImage> image, const StyleOptions& options,
                     const std::string& name) {
  Graph graph;
  build_graph(graph, style, std::move(image), options);
  double seconds = 0.0;
  for (const auto& stage : graph.stages())
    if (stage->name() == name) seconds += stage->reference_seconds();
  return seconds;
}

// The up-front estimate the command line announces long renders by: each option that multiplies a stage's
// work raises that stage's share and the whole, and the whole grows with the pixels.
TEST(PastelStyle, EstimatesGrowWithEveryOptionThatSlowsARender) {
  Fresh fresh;
  const auto image = synthetic_photo(fresh, {120, 80}, 3, 1);
  StyleOptions options;
  options.region_strokes = {find_preset("building").stroke};
  const auto base = estimate_render(Style::Pastel, image, options);
  EXPECT_EQ(base.heaviest, "thick-filter");
  const std::vector<std::pair<std::function<void(StyleOptions&)>, std::string>> heavier{
      {[](StyleOptions& o) { o.filter.orientations = 64; }, "thick-filter"},
      {[](StyleOptions& o) { o.filter.intensity_bins = 16; }, "thick-filter"},
      {[](StyleOptions& o) { o.layers = 8; }, "thick-filter"},
      {[](StyleOptions& o) { o.filter.method = FilterMethod::Exact; }, "thick-filter"},
      {[](StyleOptions& o) { o.etf.radius = 20, o.etf.iterations = 10; }, "etf"},
      {[](StyleOptions& o) { o.region_strokes[0].density = 8.0f; }, "darts"},
      {[](StyleOptions& o) { o.region_strokes[0].density = 8.0f; }, "bold-noise"}};
  for (const auto& [change, stage] : heavier) {
    auto heavy = options;
    change(heavy);
    EXPECT_GT(stage_seconds(Style::Pastel, image, heavy, stage), 1.5 * stage_seconds(Style::Pastel, image, options, stage))
        << stage;
    EXPECT_GT(estimate_render(Style::Pastel, image, heavy).seconds, base.seconds) << stage;
  }
  auto pencil = options;
  apply_pencil_preset(default_pencil_preset(Style::Pencil), pencil);
  const auto lic = estimate_render(Style::Pencil, image, pencil);
  pencil.pencil.lic.steps = 200;
  const auto long_lic = estimate_render(Style::Pencil, image, pencil);
  EXPECT_GT(long_lic.seconds, 1.5 * lic.seconds);
  EXPECT_EQ(long_lic.heaviest, "lic");
  // Four times the pixels, about four times the time.
  const auto bigger = estimate_render(Style::Pastel, synthetic_photo(fresh, {240, 160}, 3, 1), options);
  EXPECT_NEAR(bigger.seconds / base.seconds, 4.0, 0.4);
}

// The widest fast filter in range: 8 layers at 16 levels are 528 channels a pixel, which a driver-chosen
// work-group of thousands once put on one CPU thread's stack (a crash at 128x128).
TEST(PastelStyle, DrawsTheLargestFastFilterInRange) {
  Fresh fresh;
  for (ImageSize size : {ImageSize{128, 128}, ImageSize{256, 256}}) {
    const auto image = synthetic_photo(fresh, size, 3, 1);
    auto options = small_options();
    options.layers = 8;
    options.filter.intensity_bins = 16;
    options.filter.orientations = 64;
    options.seed = fresh.seed();
    const auto picture = render(runtime(), Style::Pastel, image, options).picture;
    ASSERT_EQ(picture.data.size(), size.pixels() * 3);
    for (const float v : picture.data) ASSERT_TRUE(v >= 0.0f && v <= 1.0f);
  }
}

// Every command a style enqueues is ordered by events, not by the queue: on a queue that runs whatever
// its wait lists allow, in any order, every style draws the same picture, bit for bit, as in order.
TEST(PastelStyle, EveryStyleDrawsTheSamePictureOnAnOutOfOrderQueue) {
  Fresh fresh;
  const auto image = synthetic_photo(fresh, {90, 60}, 3, 1);
  auto options = small_options();
  options.seed = fresh.seed();
  Runtime any_order(runtime().device(), QueueOrder::OutOfOrder);
  for (const auto& def : style_registry()) {
    const Style style = def.style;
    const auto in_order = render(runtime(), style, image, options).picture;
    for (int trial = 0; trial < 2; ++trial) {
      const auto picture = render(any_order, style, image, options).picture;
      ASSERT_EQ(picture.data, in_order.data) << "style " << static_cast<int>(style) << " trial " << trial;
    }
  }
}

// A large buffer's memory is kept from one render for the next (host/device_memory.cpp), as the last one
// left it, where the system would hand out zeroed memory: every style, with the detail pass and the lines,
// draws a photo the same, bit for bit, after drawing another photo of its size in the same process.
TEST(PastelStyle, EveryStyleDrawsTheSamePictureInMemoryAnotherRenderUsed) {
  Fresh fresh;
  const ImageSize size{fresh.integer(500, 560), fresh.integer(400, 440)};  // images of 2 MiB and more
  const auto photo = synthetic_photo(fresh, size, 3, 1);
  const auto other = synthetic_photo(fresh, size, 3, 1);
  auto options = small_options();
  options.seed = fresh.seed();
  options.detail.strength = 0.5f;
  options.lines.strength = 0.5f;
  for (const auto& def : style_registry()) {
    SCOPED_TRACE(def.name);
    const auto first = render(runtime(), def.style, photo, options).picture;
    render(runtime(), def.style, other, options);
    const auto again = render(runtime(), def.style, photo, options).picture;
    ASSERT_EQ(again.data, first.data);
  }
}

}  // namespace
}  // namespace pastel::test

namespace pastel::test {
namespace {

TEST(PastelStyle, EveryDeviceRendersTheSamePicture) {
  // `./bootstrap test` exposes PoCL's "basic" (one thread) and "pthread" devices, so thread count and
  // scheduling differ while the seed is the same.
  const auto devices = list_devices();
  if (devices.size() < 2) GTEST_SKIP() << "only one OpenCL device; run with POCL_DEVICES=\"pthread basic\"";
  Fresh fresh;
  const auto image = synthetic_photo(fresh, {70, 50}, 3, 1);
  auto options = small_options();
  options.seed = fresh.seed();
  Runtime first(devices[0].device);
  const auto reference = render(first, Style::Pastel, image, options).picture;
  for (std::size_t d = 1; d < devices.size(); ++d) {
    Runtime other(devices[d].device);
    const auto picture = render(other, Style::Pastel, image, options).picture;
    // Bit for bit on PoCL; other drivers may round transcendental functions differently in the last place.
    std::size_t close = 0;
    for (std::size_t i = 0; i < picture.data.size(); ++i) close += std::fabs(picture.data[i] - reference.data[i]) < 1e-3f;
    EXPECT_GE(close, picture.data.size() * 999 / 1000) << devices[d].device.name();
  }
}

}  // namespace
}  // namespace pastel::test
