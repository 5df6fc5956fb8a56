// The public interface, as a program built against the installed library sees it: this suite includes
// nothing but pastel/pastel.hpp (and OpenCV, to read the command line's pictures back).
#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <pastel/pastel.hpp>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {

std::string test_device() {
  const char* device = std::getenv("PASTEL_TEST_DEVICE");
  return device ? device : "";
}

pastel::Renderer& shared_renderer() {
  static pastel::Renderer renderer(test_device());
  return renderer;
}

// A photo with something to draw: a gradient, a disc and stripes, 8-bit RGB, seeded noise over it.
std::vector<unsigned char> photo_bytes(int width, int height, std::uint32_t seed) {
  std::mt19937 random(seed);
  std::uniform_int_distribution<int> noise(-12, 12);
  std::vector<unsigned char> rgb(static_cast<std::size_t>(width) * height * 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double u = static_cast<double>(x) / width, v = static_cast<double>(y) / height;
      const bool disc = std::hypot(u - 0.35, v - 0.5) < 0.22;
      const bool stripe = u > 0.6 && static_cast<int>(v * 8) % 2 == 0;
      const double base[3] = {disc ? 200 : 60 + 120 * u, stripe ? 40 : 90 + 100 * v, disc ? 50.0 : 150.0};
      for (int c = 0; c < 3; ++c)
        rgb[(static_cast<std::size_t>(y) * width + x) * 3 + c] =
            static_cast<unsigned char>(std::clamp(static_cast<int>(base[c]) + noise(random), 0, 255));
    }
  }
  return rgb;
}

pastel::ImageView view_of(const std::vector<unsigned char>& rgb, int width, int height) {
  return {rgb.data(), width, height, 3, pastel::SampleType::UInt8, 0};
}

double mean_difference(const pastel::Image& a, const pastel::Image& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.bytes.size(); ++i) sum += std::abs(static_cast<int>(a.bytes[i]) - b.bytes[i]);
  return sum / static_cast<double>(a.bytes.size());
}

struct Seeded : ::testing::Test {
  std::uint32_t seed = std::random_device{}();
  void SetUp() override { RecordProperty("seed", std::to_string(seed)); }
};

using Renderer = Seeded;

TEST_F(Renderer, DrawsEveryStyleAtThePhotosSize) {
  SCOPED_TRACE("seed " + std::to_string(seed));
  const int width = 72 + static_cast<int>(seed % 17), height = 50 + static_cast<int>(seed / 17 % 13);
  const auto rgb = photo_bytes(width, height, seed);
  for (const auto& style : pastel::available_styles()) {
    SCOPED_TRACE(style);
    pastel::Options options;
    options.style = style;
    const pastel::Image drawing = shared_renderer().render(view_of(rgb, width, height), options);
    EXPECT_EQ(drawing.width, width);
    EXPECT_EQ(drawing.height, height);
    EXPECT_EQ(drawing.channels, 3);
    EXPECT_EQ(drawing.type, pastel::SampleType::UInt8);
    ASSERT_EQ(drawing.bytes.size(), static_cast<std::size_t>(width) * height * 3);
    const auto [lo, hi] = std::minmax_element(drawing.bytes.begin(), drawing.bytes.end());
    EXPECT_GT(*hi - *lo, 40) << "a drawing with next to no contrast";
  }
  EXPECT_EQ(pastel::available_styles().size(), 5u);
}

TEST_F(Renderer, DrawsWhatTheCommandLineDrawsWithTheSameSettings) {
  cv::Mat bgr = cv::imread(PASTEL_EXAMPLES "/coffee.png", cv::IMREAD_COLOR);
  ASSERT_FALSE(bgr.empty());
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  const std::uint32_t picture_seed = seed % 1000;
  const std::string output = ::testing::TempDir() + "pastel-api-cli-" + std::to_string(seed) + ".png";
  const std::string command = std::string(PASTEL_CLI) + " render " PASTEL_EXAMPLES "/coffee.png -o " + output +
                              " --style pencil --outline 0.9 --lic-length 8 --seed " + std::to_string(picture_seed) +
                              (test_device().empty() ? "" : " --device " + test_device());
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  cv::Mat cli = cv::imread(output, cv::IMREAD_COLOR);
  std::remove(output.c_str());
  ASSERT_FALSE(cli.empty());
  cv::cvtColor(cli, cli, cv::COLOR_BGR2RGB);

  pastel::Options options;
  options.style = "pencil";
  options.seed = picture_seed;
  options.settings = {{"outline", "0.9"}, {"lic-length", "8"}};
  const pastel::ImageView photo{rgb.data, rgb.cols, rgb.rows, 3, pastel::SampleType::UInt8, rgb.step[0]};
  const pastel::Image drawing = shared_renderer().render(photo, options);
  ASSERT_EQ(drawing.width, cli.cols);
  ASSERT_EQ(drawing.height, cli.rows);
  EXPECT_EQ(std::memcmp(drawing.bytes.data(), cli.data, drawing.bytes.size()), 0);
}

TEST_F(Renderer, TakesEverySampleTypeLayoutAndAWindowOfALargerImage) {
  const int width = 64, height = 48;
  const auto rgb = photo_bytes(width, height, seed);
  pastel::Options options;
  options.style = "charcoal";
  options.seed = seed;
  const pastel::Image eight = shared_renderer().render(view_of(rgb, width, height), options);

  std::vector<std::uint16_t> sixteen(rgb.size());
  std::vector<float> floats(rgb.size());
  for (std::size_t i = 0; i < rgb.size(); ++i) {
    sixteen[i] = static_cast<std::uint16_t>(rgb[i] * 257);
    floats[i] = static_cast<float>(rgb[i]) / 255.0f;
  }
  const pastel::Image from16 =
      shared_renderer().render({sixteen.data(), width, height, 3, pastel::SampleType::UInt16, 0}, options);
  const pastel::Image from_float =
      shared_renderer().render({floats.data(), width, height, 3, pastel::SampleType::Float32, 0}, options);
  ASSERT_EQ(from16.type, pastel::SampleType::UInt16);
  ASSERT_EQ(from_float.type, pastel::SampleType::Float32);
  // The same photo in another type: the same picture, to a step of 8 bits.
  double worst16 = 0.0, worst_float = 0.0;
  for (std::size_t i = 0; i < eight.bytes.size(); ++i) {
    std::uint16_t v16;
    float vf;
    std::memcpy(&v16, from16.bytes.data() + 2 * i, 2);
    std::memcpy(&vf, from_float.bytes.data() + 4 * i, 4);
    worst16 = std::max(worst16, std::abs(v16 / 65535.0 - eight.bytes[i] / 255.0));
    worst_float = std::max(worst_float, std::abs(static_cast<double>(vf) - eight.bytes[i] / 255.0));
  }
  EXPECT_LE(worst16, 1.0 / 255.0);
  EXPECT_LE(worst_float, 1.0 / 255.0);

  // The photo as the left part of a wider one, rows `stride` bytes apart: the same picture exactly.
  const int wider = width + 1 + static_cast<int>(seed % 9);
  const std::size_t stride = static_cast<std::size_t>(wider) * 3;
  std::vector<unsigned char> large(stride * height, 0);
  for (int y = 0; y < height; ++y)
    std::memcpy(&large[y * stride], &rgb[static_cast<std::size_t>(y) * width * 3], width * 3);
  const pastel::Image window =
      shared_renderer().render({large.data(), width, height, 3, pastel::SampleType::UInt8, stride}, options);
  EXPECT_EQ(window.bytes, eight.bytes);

  // Grey and RGBA photos: RGB pictures of their size.
  std::vector<unsigned char> grey(static_cast<std::size_t>(width) * height),
      rgba(static_cast<std::size_t>(width) * height * 4);
  for (std::size_t i = 0; i < grey.size(); ++i) {
    grey[i] = rgb[3 * i + 1];
    for (int c = 0; c < 3; ++c) rgba[4 * i + c] = rgb[3 * i + c];
    rgba[4 * i + 3] = 255;
  }
  const pastel::Image from_grey =
      shared_renderer().render({grey.data(), width, height, 1, pastel::SampleType::UInt8, 0}, options);
  const pastel::Image from_rgba =
      shared_renderer().render({rgba.data(), width, height, 4, pastel::SampleType::UInt8, 0}, options);
  EXPECT_EQ(from_grey.channels, 3);
  EXPECT_EQ(from_rgba.bytes, eight.bytes);
}

TEST_F(Renderer, TheSeedDecidesThePicture) {
  const auto rgb = photo_bytes(80, 60, seed);
  pastel::Options options;
  options.seed = seed;
  const pastel::Image first = shared_renderer().render(view_of(rgb, 80, 60), options);
  const pastel::Image again = shared_renderer().render(view_of(rgb, 80, 60), options);
  options.seed = seed + 1;
  const pastel::Image other = shared_renderer().render(view_of(rgb, 80, 60), options);
  EXPECT_EQ(first.bytes, again.bytes);
  EXPECT_GT(mean_difference(first, other), 1.0);
}

// The programs a profile says the render compiled itself and read from the disk cache.
std::pair<int, int> compiled_and_loaded(const std::string& profile) {
  const auto number_after = [&](const std::string& key) {
    const auto at = profile.find("\"" + key + "\": ");
    return at == std::string::npos ? -1 : std::atoi(profile.c_str() + at + key.size() + 4);
  };
  return {number_after("compiled"), number_after("loaded")};
}

// A cold render (empty caches: this test runs in a process of its own) through the library starts the tool
// beside it to compile on the other core, as `pastel render` does: some programs are the helper's, read back
// from the disk cache. With PASTEL_BUILD_HELPER=off, the render compiles every one itself.
void cold_render(const char* helper, std::uint32_t seed, pastel::Image* picture, std::pair<int, int>* programs) {
  const auto folder = std::filesystem::temp_directory_path() / ("pastel-api-cold-" + std::to_string(::getpid()));
  std::filesystem::remove_all(folder);
  setenv("PASTEL_CACHE_DIR", (folder / "pastel").c_str(), 1);
  setenv("POCL_CACHE_DIR", (folder / "pocl").c_str(), 1);
  setenv("PASTEL_BUILD_HELPER", helper, 1);
  pastel::Renderer renderer(test_device());
  const auto rgb = photo_bytes(64, 48, seed);
  pastel::Options options;
  options.style = "pencil";
  options.seed = seed;
  *picture = renderer.render(view_of(rgb, 64, 48), options);
  *programs = compiled_and_loaded(renderer.last_profile());
  // The same picture as a render that finds every program in the cache.
  EXPECT_EQ(pastel::Renderer(test_device()).render(view_of(rgb, 64, 48), options).bytes, picture->bytes);
  std::filesystem::remove_all(folder);
}

// The cores this process may run on (taskset, a container's cpuset), as the library counts them before it
// starts a helper.
int usable_cores() {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  return ::sched_getaffinity(0, sizeof(allowed), &allowed) == 0 ? CPU_COUNT(&allowed) : 1;
}

TEST_F(Renderer, AColdRenderCompilesBesideTheToolInstalledWithIt) {
  if (usable_cores() < 2) GTEST_SKIP() << "one core this process may run on: the render starts no helper";
  pastel::Image picture;
  std::pair<int, int> programs;
  cold_render("on", seed, &picture, &programs);
  EXPECT_GE(programs.first, 1) << "the render compiles the first programs it needs itself";
  EXPECT_GE(programs.second, 1) << "the helper compiled none of the render's programs";
}

TEST_F(Renderer, AColdRenderWithTheHelperOffCompilesEveryProgramItself) {
  pastel::Image picture;
  std::pair<int, int> programs;
  cold_render("off", seed, &picture, &programs);
  EXPECT_GE(programs.first, 3);
  EXPECT_EQ(programs.second, 0);
}

TEST_F(Renderer, ASecondRenderOfAnotherSizeBuildsNoProgram) {
  pastel::Renderer renderer(test_device());
  EXPECT_EQ(renderer.programs_built(), 0u);
  const auto small = photo_bytes(60, 44, seed);
  renderer.render(view_of(small, 60, 44));
  const std::size_t built = renderer.programs_built();
  EXPECT_GT(built, 0u);
  const int width = 97 + static_cast<int>(seed % 31), height = 71 + static_cast<int>(seed % 23);
  const auto large = photo_bytes(width, height, seed);
  renderer.render(view_of(large, width, height));
  EXPECT_EQ(renderer.programs_built(), built);
  const std::string profile = renderer.last_profile();
  EXPECT_NE(profile.find("\"stages\""), std::string::npos);
  EXPECT_NE(profile.find("thick-filter"), std::string::npos);
  EXPECT_FALSE(renderer.device_name().empty());

  // Moved: the new one draws on, the old one refuses every call in one line.
  pastel::Renderer moved = std::move(renderer);
  EXPECT_EQ(moved.programs_built(), built);
  EXPECT_EQ(moved.render(view_of(small, 60, 44)).width, 60);
  try {
    renderer.render(view_of(small, 60, 44));  // NOLINT(bugprone-use-after-move): what is tested
    ADD_FAILURE() << "a moved-from Renderer rendered";
  } catch (const pastel::Error& error) {
    EXPECT_NE(std::string(error.what()).find("moved from"), std::string::npos) << error.what();
  }
  EXPECT_THROW(renderer.programs_built(), pastel::Error);
  EXPECT_THROW(renderer.check(10, 10), pastel::Error);
}

TEST(RendererErrors, BadArgumentsAreOneLineInvalidArguments) {
  const auto rgb = photo_bytes(40, 30, 7);
  const pastel::ImageView good = view_of(rgb, 40, 30);
  const auto expect_refused = [&](const pastel::ImageView& photo, const pastel::Options& options,
                                  const std::string& says) {
    try {
      shared_renderer().render(photo, options);
      ADD_FAILURE() << "accepted; expected a refusal saying '" << says << "'";
    } catch (const pastel::InvalidArgument& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(says), std::string::npos) << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  };
  pastel::Options options;
  options.style = "watercolour";
  expect_refused(good, options, "watercolour");
  options = {};
  options.settings["no-such-flag"] = "1";
  expect_refused(good, options, "unknown setting 'no-such-flag'");
  options.settings = {{"length", "long"}};
  expect_refused(good, options, "length");
  options.settings = {{"length", "1e9"}};
  expect_refused(good, options, "-l");
  options.settings = {{"darker", "maybe"}};
  expect_refused(good, options, "switch");
  options.settings = {{"style", "pencil"}};
  expect_refused(good, options, "field of Options");
  options.settings = {{"palette", "artist-24"}};  // pastel reads no palette
  expect_refused(good, options, "--palette applies to colored-pencil");
  options = {};
  options.preset = "no-such-preset";
  expect_refused(good, options, "no-such-preset");
  options = {};
  expect_refused({rgb.data(), 0, 30, 3, pastel::SampleType::UInt8, 0}, options, "empty");
  expect_refused({rgb.data(), 40, 30, 2, pastel::SampleType::UInt8, 0}, options, "2 channels");
  expect_refused({nullptr, 40, 30, 3, pastel::SampleType::UInt8, 0}, options, "null");
  expect_refused({rgb.data(), 40, 30, 3, pastel::SampleType::UInt8, 100}, options, "stride");
  std::vector<float> floats(40 * 30 * 3, 0.5f);
  floats[17] = std::numeric_limits<float>::quiet_NaN();
  expect_refused({floats.data(), 40, 30, 3, pastel::SampleType::Float32, 0}, options, "NaN");
  EXPECT_THROW(pastel::Renderer("no-such-device-anywhere"), pastel::InvalidArgument);
  EXPECT_THROW(pastel::Renderer("99999999999999999999"), pastel::InvalidArgument);
  // check() refuses what render() would, without a photo: a size beyond the device, then bad settings.
  EXPECT_THROW(shared_renderer().check(1 << 20, 1 << 20), pastel::InvalidArgument);
  options = {};
  options.settings["tau"] = "-5";
  EXPECT_THROW(shared_renderer().check(40, 30, options), pastel::InvalidArgument);
  EXPECT_NO_THROW(shared_renderer().check(40, 30));
  // Still drawing after every refusal.
  EXPECT_EQ(shared_renderer().render(good).width, 40);
}

// RendererOptions: stages placed on a second device draw the same picture, and a pretended memory limit
// refuses what would not fit; what the options cannot mean is refused in one line.
TEST_F(Renderer, PlacesStagesOnDevicesAndTakesAMemoryLimit) {
  setenv("POCL_DEVICES", "pthread pthread", 1);  // two devices; this test runs in a process of its own
  const int width = 70 + static_cast<int>(seed % 40), height = 50 + static_cast<int>(seed % 30);
  const auto rgb = photo_bytes(width, height, seed);
  pastel::Renderer one(pastel::RendererOptions{"0", {}, 0.0});
  // Pastel's automatic strokes analyse the photo first, in stages of their own.
  const std::pair<const char*, std::vector<std::string>> placed[] = {{"pastel", {"etf=1", "auto-segment-regions=1"}},
                                                                     {"pencil", {"etf=1"}}};
  for (const auto& [style, place] : placed) {
    pastel::Renderer two(pastel::RendererOptions{"0,1", place, 0.0});
    pastel::Options options;
    options.style = style;
    options.seed = seed;
    EXPECT_EQ(one.render(view_of(rgb, width, height), options).bytes,
              two.render(view_of(rgb, width, height), options).bytes)
        << style;
    EXPECT_NE(two.last_profile().find("\"device_index\": 1"), std::string::npos) << style;
    EXPECT_EQ(one.last_profile().find("\"device_index\": 1"), std::string::npos) << style;
  }

  // 64 KiB is far below what a 200x150 photo needs: refused from its size, before a photo exists.
  pastel::Renderer small(pastel::RendererOptions{"0", {}, 1.0 / 16});
  try {
    small.check(200, 150);
    ADD_FAILURE() << "a 200x150 photo passed a 64 KiB device";
  } catch (const pastel::InvalidArgument& error) {
    EXPECT_NE(std::string(error.what()).find("200x150 pixels would need about"), std::string::npos) << error.what();
  }
  EXPECT_NO_THROW(one.check(200, 150));

  const auto refused = [](const pastel::RendererOptions& options, const std::string& says) {
    try {
      pastel::Renderer renderer(options);
      renderer.check(40, 30);
      ADD_FAILURE() << "accepted; expected a refusal saying '" << says << "'";
    } catch (const pastel::InvalidArgument& error) {
      EXPECT_NE(std::string(error.what()).find(says), std::string::npos) << error.what();
      EXPECT_EQ(std::string(error.what()).find('\n'), std::string::npos) << error.what();
    }
  };
  refused({"0", {}, -1.0}, "--device-memory-limit must be in");
  refused({"0", {}, std::numeric_limits<double>::quiet_NaN()}, "--device-memory-limit must be in");
  refused({"0,1", {"etf"}, 0.0}, "--place takes STAGE=DEVICE entries");
  refused({"0,1", {"=1"}, 0.0}, "--place takes STAGE=DEVICE entries");
  refused({"0,1", {"etf=0", "etf=1"}, 0.0}, "--place names stage 'etf' twice");
  refused({"0", {"etf=1"}, 0.0}, "is not one of --device's");
  refused({"0,1", {"etf=9"}, 0.0}, "--place 'etf=9': device index 9 is out of range");
  refused({"0,1", {"no-such-stage=1"}, 0.0}, "style pastel has no stage 'no-such-stage'");
  refused({"0,0", {}, 0.0}, "--device '0,0'");
}

TEST(Listings, NameThePresetsPalettesAndDevices) {
  const auto presets = pastel::available_presets();
  const auto named = [&](const std::string& name) {
    return std::any_of(presets.begin(), presets.end(), [&](const pastel::PresetInfo& p) { return p.name == name; });
  };
  EXPECT_TRUE(named("building"));
  EXPECT_TRUE(named("pencil-drawn"));
  const auto palettes = pastel::available_palettes();
  ASSERT_FALSE(palettes.empty());
  EXPECT_TRUE(std::any_of(palettes.begin(), palettes.end(),
                          [](const pastel::PaletteInfo& p) { return p.name == "artist-24" && p.pencils == 24; }));
  EXPECT_FALSE(pastel::available_devices().empty());
  EXPECT_STREQ(pastel::version(), PASTEL_VERSION_STRING);
}

}  // namespace
