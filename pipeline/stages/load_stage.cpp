#include "pipeline/stages/load_stage.hpp"

#include <boost/compute/types/fundamental.hpp>

#include "pipeline/stages/stage_util.hpp"

namespace pastel {

namespace {
const ProgramKey kLoadProgram{"load.cl", ""};
}  // namespace

namespace scratch = buffers::scratch;

std::vector<BufferSpec> LoadStage::specs(const Blackboard&) const {
  return {scratch::kSource.spec(image_->samples.size()), buffers::kRgb.spec(image_->size),
          buffers::kLuma.spec(image_->size)};
}

std::vector<ProgramKey> LoadStage::programs() const { return {kLoadProgram}; }

void LoadStage::run(StageContext& context) {
  upload(context, scratch::kSource, image_->samples);
  auto kernel = context.kernel(kLoadProgram, "decode_image");
  kernel.set_args(context.buffer(scratch::kSource), image_->channels, image_->bytes_per_sample, image_->size.width,
                  image_->size.height, compute::float4_(paper_color_[0], paper_color_[1], paper_color_[2], 1.0f),
                  context.buffer(buffers::kRgb), context.buffer(buffers::kLuma));
  context.launch(kernel, static_cast<std::size_t>(image_->size.width), static_cast<std::size_t>(image_->size.height));
}

}  // namespace pastel
