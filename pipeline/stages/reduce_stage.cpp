#include "pipeline/stages/reduce_stage.hpp"

#include "pipeline/stages/stage_util.hpp"

namespace pastel {

ImageSize ReduceStage::reduced(ImageSize size, int factor) {
  return {(size.width + factor - 1) / factor, (size.height + factor - 1) / factor};
}

std::vector<BufferSpec> ReduceStage::specs(const Blackboard&) const { return {output_.spec(small_size())}; }

std::vector<ProgramKey> ReduceStage::programs() const { return {blur_program()}; }

void ReduceStage::run(StageContext& context) {
  const ImageSize small = small_size();
  auto kernel = context.kernel(blur_program(), "reduce_box");
  // A work-item per channel of a reduced pixel (float4 pixels).
  kernel.set_args(context.buffer(input_), size_.width, size_.height, 4, factor_, small.width, small.height,
                  context.buffer(output_));
  context.launch(kernel, 4 * static_cast<std::size_t>(small.width), static_cast<std::size_t>(small.height), 16, 4);
}

}  // namespace pastel
