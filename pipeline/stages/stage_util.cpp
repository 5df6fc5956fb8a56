#include "pipeline/stages/stage_util.hpp"

#include <cmath>

namespace pastel {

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

void gaussian_blur(StageContext& context, compute::buffer& source, compute::buffer& scratch, compute::buffer& target,
                   ImageSize size, float sigma, const std::string& pixel_type) {
  const auto weights = gaussian_weights(sigma);
  compute::buffer weight_buffer(context.runtime().context(), weights.size() * sizeof(float));
  context.record(context.queue().enqueue_write_buffer(weight_buffer, 0, weights.size() * sizeof(float), weights.data()));
  const int radius = gaussian_radius(sigma);
  const std::string options = "-DPIXEL=" + pixel_type;
  auto pass = context.kernel("gradient.cl", "blur_pass", options);
  pass.set_args(source, scratch, size.width, size.height, weight_buffer, radius, 0);
  context.launch(pass, static_cast<std::size_t>(size.width), static_cast<std::size_t>(size.height));
  // Arguments are captured at enqueue, so the same kernel object serves the second pass.
  pass.set_args(scratch, target, size.width, size.height, weight_buffer, radius, 1);
  context.launch(pass, static_cast<std::size_t>(size.width), static_cast<std::size_t>(size.height));
}

}  // namespace pastel
