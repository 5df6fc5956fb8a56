#include "pipeline/filter_accuracy.hpp"

#include <algorithm>
#include <cmath>

namespace pastel {

namespace {

struct FilterRun {
  std::vector<float> premultiplied;  // per pixel and layer: d·c, d
  std::vector<float> picture;
  double filter_ms = 0.0;
};

FilterRun run_with(Runtime& runtime, const std::shared_ptr<const RawImage>& image, StyleOptions options,
                   FilterMethod method, float sample_offset = 0.0f) {
  options.filter.method = method;
  options.filter.sample_offset = sample_offset;
  Executor executor(runtime);
  executor.keep_everything(true);
  const Rendering rendering = render(runtime, Style::Pastel, image, options, &executor);
  FilterRun run;
  run.picture = rendering.picture.data;
  for (const auto& stage : rendering.report.stages) {
    if (stage.name == "thick-filter") run.filter_ms = stage.ms();
  }
  const std::size_t pixels = image->size.pixels();
  const auto layers = static_cast<std::size_t>(options.layers);
  const auto planes = executor.read<float>(buffers::kFiltered, pixels * layers * 4);
  // Planar layers of (C, D) to interleaved (D·C, D), so an empty pixel's undefined C counts for nothing.
  run.premultiplied.resize(planes.size());
  for (std::size_t l = 0; l < layers; ++l) {
    for (std::size_t i = 0; i < pixels; ++i) {
      const float* in = &planes[(l * pixels + i) * 4];
      float* out = &run.premultiplied[(i * layers + l) * 4];
      for (int c = 0; c < 3; ++c) out[c] = in[c] * in[3];
      out[3] = in[3];
    }
  }
  return run;
}

}  // namespace

std::vector<ChannelError> channel_errors(const std::vector<float>& got, const std::vector<float>& want, int channels) {
  const auto count = static_cast<std::size_t>(channels);
  const std::size_t pixels = want.size() / count;
  std::vector<ChannelError> errors(count);
  std::vector<double> differences(pixels);
  for (std::size_t c = 0; c < count; ++c) {
    double sum = 0.0;
    for (std::size_t i = 0; i < pixels; ++i) {
      differences[i] = 255.0 * std::abs(static_cast<double>(got[i * count + c]) - want[i * count + c]);
      sum += differences[i];
    }
    const auto rank = static_cast<std::ptrdiff_t>(static_cast<double>(pixels - 1) * 0.99);
    std::nth_element(differences.begin(), differences.begin() + rank, differences.end());
    errors[c] = {pixels ? sum / static_cast<double>(pixels) : 0.0, pixels ? differences[static_cast<std::size_t>(rank)] : 0.0};
  }
  return errors;
}

FilterAccuracy compare_filters(Runtime& runtime, std::shared_ptr<const RawImage> image, StyleOptions options,
                               bool with_floor) {
  const FilterRun exact = run_with(runtime, image, options, FilterMethod::Exact);
  const FilterRun fast = run_with(runtime, image, options, FilterMethod::Fast);
  FilterAccuracy accuracy;
  accuracy.filtered = channel_errors(fast.premultiplied, exact.premultiplied, 4 * options.layers);
  accuracy.picture = channel_errors(fast.picture, exact.picture, 3);
  accuracy.exact_ms = exact.filter_ms;
  accuracy.fast_ms = fast.filter_ms;
  if (with_floor) {
    const FilterRun shifted = run_with(runtime, image, options, FilterMethod::Exact, 1.0f / 3.0f);
    accuracy.floor_filtered = channel_errors(shifted.premultiplied, exact.premultiplied, 4 * options.layers);
    accuracy.floor_picture = channel_errors(shifted.picture, exact.picture, 3);
  }
  return accuracy;
}

}  // namespace pastel
