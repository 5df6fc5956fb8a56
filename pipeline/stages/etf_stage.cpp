#include "pipeline/stages/etf_stage.hpp"

#include "pipeline/stages/stage_util.hpp"


namespace pastel {

std::vector<BufferSpec> EtfStage::specs(const Blackboard&) const {
  return {image_buffer("gradient", size_, sizeof(float) * 2, View::Flow),
          image_buffer("magnitude", size_, sizeof(float), View::Gray),
          image_buffer("etf", size_, sizeof(float) * 2, View::Flow),
          image_buffer("etf-scratch", size_, sizeof(float) * 2),
          image_buffer("etf-blurred", size_, sizeof(float)),
          {"etf-row-max", (static_cast<std::size_t>(size_.height) + 1) * sizeof(float)},
          image_buffer("etf-decay", size_, sizeof(float))};
}

ParameterList EtfStage::parameters() const {
  return {{"radius", std::to_string(options_.radius)},
          {"iterations", std::to_string(options_.iterations)},
          {"eta", std::to_string(options_.eta)}};
}

void EtfStage::run(StageContext& context) {
  const auto w = static_cast<std::size_t>(size_.width);
  const auto h = static_cast<std::size_t>(size_.height);
  auto& blurred = context.buffer("etf-blurred");
  auto& scratch = context.buffer("etf-scratch");
  auto& etf = context.buffer("etf");
  auto& magnitude = context.buffer("magnitude");
  auto& row_max = context.buffer("etf-row-max");
  // The blur's row pass needs a float scratch image; the float2 scratch has room for it.
  gaussian_blur(context, context.buffer("luma"), scratch, blurred, size_, options_.blur_sigma, "float");

  auto sobel = context.kernel("gradient.cl", "sobel");
  sobel.set_args(blurred, size_.width, size_.height, context.buffer("gradient"), magnitude);
  context.launch(sobel, w, h);
  auto rows = context.kernel("gradient.cl", "row_maximum");
  rows.set_args(magnitude, size_.width, row_max);
  context.launch(rows, h);
  auto overall = context.kernel("gradient.cl", "maximum_of");
  overall.set_args(row_max, size_.height);
  context.launch(overall, 1);

  const auto count = static_cast<int>(size_.pixels());
  auto initialize = context.kernel("etf.cl", "etf_initialize");
  // With an odd number of iterations the first lands in "etf-scratch", so the last lands in "etf".
  compute::buffer* current = options_.iterations % 2 == 0 ? &etf : &scratch;
  compute::buffer* next = options_.iterations % 2 == 0 ? &scratch : &etf;
  auto& decay = context.buffer("etf-decay");
  initialize.set_args(context.buffer("gradient"), magnitude, row_max, size_.height, count, options_.eta, *current, decay);
  context.launch(initialize, size_.pixels());
  auto iterate = context.kernel("etf.cl", "etf_iterate");
  for (int i = 0; i < options_.iterations; ++i) {
    iterate.set_args(*current, decay, size_.width, size_.height, options_.radius, *next);
    context.launch(iterate, w, h);
    std::swap(current, next);
  }
}

}  // namespace pastel
