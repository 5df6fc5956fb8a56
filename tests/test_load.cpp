// Decoding 8/16-bit and float, gray/RGB/RGBA samples into RGBA and luminance, against the oracle.
#include <cstring>

#include "pipeline/stages/load_stage.hpp"
#include "tests/oracles.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

struct Format {
  int channels;
  int bytes;
};

class LoadTest : public ::testing::TestWithParam<Format> {};

TEST_P(LoadTest, MatchesOracleOnRandomImagesOfOddSizes) {
  Fresh fresh;
  const auto format = GetParam();
  const double max = format.bytes == 1 ? 255.0 : format.bytes == 2 ? 65535.0 : 1.0;
  for (ImageSize size : {ImageSize{1, 1}, ImageSize{7, 3}, ImageSize{33, 17}}) {
    auto image = std::make_shared<RawImage>();
    image->size = size;
    image->channels = format.channels;
    image->bytes_per_sample = format.bytes;
    const std::size_t n = size.pixels() * format.channels;
    std::vector<double> samples(n);
    image->samples.resize(n * format.bytes);
    for (std::size_t i = 0; i < n; ++i) {
      if (format.bytes == 1) {
        const auto v = static_cast<std::uint8_t>(fresh.integer(0, 255));
        image->samples[i] = v;
        samples[i] = v;
      } else if (format.bytes == 2) {
        const auto v = static_cast<std::uint16_t>(fresh.integer(0, 65535));
        std::memcpy(&image->samples[2 * i], &v, 2);
        samples[i] = v;
      } else {
        const float v = fresh.uniform(-0.2f, 1.2f);  // out-of-range floats must clamp
        std::memcpy(&image->samples[4 * i], &v, 4);
        samples[i] = v;
      }
    }
    const std::array<float, 3> paper{0.9f, 0.8f, 0.7f};
    Graph graph;
    graph.emplace<LoadStage>(image, paper);
    auto executor = run_all(graph);
    const auto rgb = read<float>(executor, "rgb");
    const auto luma = read<float>(executor, "luma");
    std::vector<double> want_rgb, want_luma;
    oracle::decode(samples, format.channels, max, size, {0.9, 0.8, 0.7}, want_rgb, want_luma);
    // Single-precision scaling of a 16-bit sample is exact to about 1e-7; 1e-5 leaves room for any device.
    for (std::size_t i = 0; i < rgb.size(); ++i) ASSERT_NEAR(rgb[i], want_rgb[i], 1e-5) << "sample " << i;
    for (std::size_t i = 0; i < luma.size(); ++i) ASSERT_NEAR(luma[i], want_luma[i], 1e-5) << "pixel " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, LoadTest,
                         ::testing::Values(Format{1, 1}, Format{3, 1}, Format{4, 1}, Format{1, 2}, Format{3, 2},
                                           Format{4, 2}, Format{3, 4}, Format{4, 4}),
                         [](const ::testing::TestParamInfo<Format>& format_info) {
                           return std::to_string(format_info.param.channels) + "ch" + std::to_string(8 * format_info.param.bytes) + "bit";
                         });

}  // namespace
}  // namespace pastel::test
