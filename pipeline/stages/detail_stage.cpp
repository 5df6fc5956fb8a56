#include "pipeline/stages/detail_stage.hpp"

#include <cmath>

#include "pipeline/stages/stage_util.hpp"

namespace pastel {

namespace {
const ProgramKey kDetailProgram{"detail.cl", ""};
}  // namespace

namespace scratch = buffers::scratch;

float detail_spread(const DetailOptions& options) {
  const float p = options.seed_share;
  return std::sqrt(p * (1.0f - p) / static_cast<float>(2 * options.streak_steps + 1));
}

std::vector<BufferSpec> DetailMaskStage::specs(const Blackboard&) const {
  return {buffers::kDetailMask.spec(size_), buffers::kDetailSeeds.spec(size_), scratch::kDetailDifference.spec(size_),
          scratch::kDetailBlurred.spec(size_), scratch::kDetailScratch.spec(size_)};
}

ParameterList DetailMaskStage::parameters() const {
  return {{"strength", std::to_string(options_.strength)},
          {"threshold", std::to_string(options_.threshold)},
          {"sigma", std::to_string(options_.blur_sigma)}};
}

std::vector<ProgramKey> DetailMaskStage::programs() const { return {kDetailProgram, blur_program()}; }

void DetailMaskStage::run(StageContext& context) {
  const int count = static_cast<int>(size_.pixels());
  auto difference = context.kernel(kDetailProgram, "detail_difference");
  difference.set_args(context.buffer(source_), context.buffer(buffers::kRgb), context.buffer(buffers::kMagnitude),
                      count, context.buffer(scratch::kDetailDifference));
  context.launch(difference, static_cast<std::size_t>(count), 0, 64);
  gaussian_blur(context, context.buffer(scratch::kDetailDifference), context.buffer(scratch::kDetailScratch),
                context.buffer(scratch::kDetailBlurred), size_, options_.blur_sigma, 4);
  auto mask = context.kernel(kDetailProgram, "detail_mask");
  mask.set_args(context.buffer(scratch::kDetailBlurred), count, options_.threshold, options_.strength, seed_,
                options_.seed_share, context.buffer(buffers::kDetailMask), context.buffer(buffers::kDetailSeeds));
  context.launch(mask, static_cast<std::size_t>(count), 0, 64);
}

std::vector<BufferSpec> DetailCompositeStage::specs(const Blackboard&) const { return {target_.spec(size_)}; }

std::vector<ProgramKey> DetailCompositeStage::programs() const { return {kDetailProgram}; }

void DetailCompositeStage::run(StageContext& context) {
  auto kernel = context.kernel(kDetailProgram, "detail_composite");
  const int count = static_cast<int>(size_.pixels());
  kernel.set_args(context.buffer(source_), context.buffer(buffers::kRgb), context.buffer(buffers::kDetailMask),
                  context.buffer(buffers::kDetailStreaks), context.buffer(buffers::kPaper), count, options_.seed_share,
                  detail_spread(options_), grain_, static_cast<int>(options_.monochrome), context.buffer(target_));
  context.launch(kernel, static_cast<std::size_t>(count), 0, 64);
}

}  // namespace pastel
