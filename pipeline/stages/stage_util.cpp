#include "pipeline/stages/stage_util.hpp"

#include <cmath>
#include <cstdio>

namespace pastel {

std::string rounded(double value, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*g", digits, value);
  return text;
}

std::string duration_words(double seconds) {
  return seconds < 90.0 ? rounded(seconds, 2) + " s" : rounded(seconds / 60.0, 2) + " min";
}

int gaussian_radius(float sigma) { return static_cast<int>(4.0f * sigma + 0.5f); }

std::vector<float> gaussian_weights(float sigma) {
  const int radius = gaussian_radius(sigma);
  std::vector<float> weights(static_cast<std::size_t>(2 * radius + 1));
  double sum = 0.0;
  std::vector<double> exact(weights.size());
  for (int k = -radius; k <= radius; ++k) {
    exact[static_cast<std::size_t>(k + radius)] = std::exp(-0.5 * k * k / (static_cast<double>(sigma) * sigma));
    sum += exact[static_cast<std::size_t>(k + radius)];
  }
  for (std::size_t i = 0; i < weights.size(); ++i) weights[i] = static_cast<float>(exact[i] / sum);
  return weights;
}

void exclusive_scan(StageContext& context, compute::buffer& values, compute::buffer& sums, compute::buffer& totals,
                    std::size_t count) {
  const auto blocks = scan_block_count(count);
  const auto n = static_cast<cl_uint>(count);
  const auto block = static_cast<cl_uint>(kScanBlock);
  auto scan_blocks = context.kernel(scan_program(), "scan_blocks");
  scan_blocks.set_args(values, n, block, sums, totals);
  context.launch(scan_blocks, blocks);
  auto scan_totals = context.kernel(scan_program(), "exclusive_scan_serial");
  scan_totals.set_args(totals, static_cast<cl_uint>(blocks));
  context.launch(scan_totals, 1, 0, 1);
  auto add_offsets = context.kernel(scan_program(), "add_block_offsets");
  add_offsets.set_args(sums, n, block, totals);
  context.launch(add_offsets, count);
}

void gaussian_blur(StageContext& context, compute::buffer& source, compute::buffer& scratch, compute::buffer& target,
                   ImageSize size, float sigma, int channels) {
  const auto weights = gaussian_weights(sigma);
  const auto weight_buffer = context.table(weights.data(), weights.size() * sizeof(float));
  const int radius = gaussian_radius(sigma);
  auto pass = context.kernel(blur_program(), "blur_pass");
  // A work-item takes 8 floats of a row.
  const std::size_t strips = (static_cast<std::size_t>(size.width) * static_cast<std::size_t>(channels) + 7) / 8;
  pass.set_args(source, scratch, size.width, size.height, channels, weight_buffer, radius, 0);
  context.launch(pass, strips, static_cast<std::size_t>(size.height), 64, 1);
  // Arguments are captured at enqueue, so the same kernel object serves the second pass.
  pass.set_args(scratch, target, size.width, size.height, channels, weight_buffer, radius, 1);
  context.launch(pass, strips, static_cast<std::size_t>(size.height), 64, 1);
}

}  // namespace pastel
