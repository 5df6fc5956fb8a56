#include "pipeline/stages/stroke_stage.hpp"

#include "pipeline/stages/stage_util.hpp"

namespace pastel {

std::vector<BufferSpec> StrokeParametersStage::specs(const Blackboard&) const {
  return {buffers::kStrokes.spec(rows_.size()), buffers::kParamLabels.spec(size_)};
}

void StrokeParametersStage::run(StageContext& context) {
  upload(context, buffers::kStrokes, rows_);
  if (map_) {
    upload(context, buffers::kParamLabels, *map_);
  } else {
    const cl_uchar row_zero = 0;
    context.fill(context.buffer(buffers::kParamLabels), &row_zero, 1, 0, size_.pixels());
  }
}

}  // namespace pastel
