#include "pipeline/stages/stroke_stage.hpp"

#include "pipeline/stages/stage_util.hpp"

namespace pastel {

std::vector<BufferSpec> StrokeParametersStage::specs(const Blackboard&) const {
  return {{"strokes", rows_.size() * sizeof(StrokeRow)}, image_buffer("param-labels", size_, 1, View::Labels)};
}

void StrokeParametersStage::run(StageContext& context) {
  upload(context, "strokes", rows_);
  if (map_) {
    upload(context, "param-labels", *map_);
  } else {
    const cl_uchar row_zero = 0;
    context.fill(context.buffer("param-labels"), &row_zero, 1, 0, size_.pixels());
  }
}

}  // namespace pastel
