// The detail pass: its kernels against plain C++ readings, and what it does to a whole picture.
#include <algorithm>
#include <cmath>

#include "pipeline/rng.hpp"
#include "pipeline/stages/detail_stage.hpp"
#include "pipeline/stages/pencil_stage.hpp"
#include "pipeline/styles.hpp"
#include "tests/support.hpp"

namespace pastel::test {
namespace {

double smoothstep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

TEST(DetailPass, KernelsFollowTheirDefinitions) {
  Fresh fresh;
  const ImageSize size{47, 31};
  const std::size_t n = size.pixels();
  const auto coarse = fresh.floats(4 * n), photo = fresh.floats(4 * n), magnitude = fresh.floats(n, 0.0f, 0.3f);
  const auto streaks = fresh.floats(n, 0.0f, 0.7f), paper = fresh.floats(n);
  DetailOptions options;
  options.strength = fresh.uniform(0.2f, 1.0f);
  options.blur_sigma = 0.1f;  // a radius-0 blur: the mask reads each pixel's own difference
  for (const bool monochrome : {false, true}) {
    options.monochrome = monochrome;
    Graph graph;
    graph.emplace<HostBuffers>()
        .add(buffers::kLayeredPicture, coarse)
        .add("rgb", photo)
        .add("magnitude", magnitude)
        .add("detail-streaks", streaks)
        .add("paper", paper);
    graph.emplace<DetailMaskStage>(size, options, fresh.seed(), buffers::kLayeredPicture);
    graph.emplace<DetailCompositeStage>(size, options, 0.2f, buffers::kLayeredPicture, buffers::kPicture);
    auto executor = run_all(graph);
    const auto mask = read<float>(executor, "detail-mask");
    const auto seeds = read<float>(executor, "detail-seeds");
    const auto picture = read<float>(executor, "picture");
    const float spread = detail_spread(options);
    for (std::size_t i = 0; i < n; ++i) {
      double distance = 0.0;
      for (int c = 0; c < 3; ++c) distance += std::pow(coarse[4 * i + c] - photo[4 * i + c], 2);
      const double want_mask = options.strength *
                               smoothstep(options.threshold, 2 * options.threshold, std::sqrt(distance)) *
                               smoothstep(0.04, 0.15, magnitude[i]);
      ASSERT_NEAR(mask[i], want_mask, 1e-5) << i;
      const bool seed = rng::pastel_uniform(fresh.seed(), PASTEL_STREAM_DETAIL_NOISE, static_cast<std::uint32_t>(i)) <
                        options.seed_share;
      ASSERT_EQ(seeds[i], seed ? 1.0f : 0.0f) << i;
      const double covered =
          std::clamp((static_cast<double>(streaks[i]) - options.seed_share + spread) / (2.0 * spread), 0.0, 1.0);
      const double alpha = std::clamp(want_mask * covered * (1.0 + 0.2 * (2.0 * paper[i] - 1.0)), 0.0, 1.0);
      const double grey = 0.299 * photo[4 * i] + 0.587 * photo[4 * i + 1] + 0.114 * photo[4 * i + 2];
      for (int c = 0; c < 3; ++c) {
        const double color = monochrome ? grey : photo[4 * i + c];
        ASSERT_NEAR(picture[4 * i + c], coarse[4 * i + c] + alpha * (color - coarse[4 * i + c]), 2e-5) << i;
      }
      ASSERT_EQ(picture[4 * i + 3], 1.0f);
    }
  }
}

// A photo with structure: stripes of several widths and colours over a gradient.
std::shared_ptr<RawImage> striped_photo(ImageSize size) {
  return painted_photo(size, [&](int x, int y) {
    const bool stripe = (x / (2 + y / 16)) % 2 == 0;
    std::array<double, 3> bgr{};
    for (int c = 0; c < 3; ++c) bgr[c] = stripe ? 0.15 + 0.2 * c : 0.9 - 0.1 * c * y / size.height;
    return bgr;
  });
}

TEST(DetailPass, BringsThePictureCloserToThePhotoAsItGrows) {
  const ImageSize size{96, 64};
  const auto image = striped_photo(size);
  StyleOptions options;
  options.region_strokes = {find_preset("building").stroke};
  options.region_strokes[0].along = 12;
  double previous = 1e9;
  std::vector<float> coarse;
  for (const float strength : {0.0f, 0.5f, 1.0f}) {
    options.detail.strength = strength;
    const auto picture = render(runtime(), Style::Pastel, image, options).picture;
    if (strength == 0.0f) coarse = picture.data;
    double error = 0.0;
    std::size_t unchanged = 0;
    for (std::size_t i = 0; i < size.pixels(); ++i) {
      for (int c = 0; c < 3; ++c) {
        const double want = image->samples[3 * i + 2 - c] / 255.0;  // samples are BGR
        error += std::fabs(picture.data[3 * i + c] - want);
      }
      unchanged += picture.data[3 * i] == coarse[3 * i];
    }
    EXPECT_LT(error, previous) << "detail " << strength;
    if (strength > 0.0f) {
      EXPECT_GT(unchanged, 0u) << "only where the coarse picture misses the photo";
    }
    previous = error;
  }
}

}  // namespace
}  // namespace pastel::test
