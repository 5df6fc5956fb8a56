#include "pipeline/stages/directions_stage.hpp"

#include <cmath>

#include "pipeline/stages/stage_util.hpp"

namespace pastel {

std::vector<BufferSpec> DirectionsStage::specs(const Blackboard&) const {
  // The top strokes' directions ("direction-top") have the same layout as the default output.
  return {image_buffer(output_, size_, buffers::kDirection.bytes_per_pixel, buffers::kDirection.view)};
}

void DirectionsStage::run(StageContext& context) {
  const char* rule = rule_ == DirectionRule::Pastel   ? "-DRULE_PASTEL"
                     : rule_ == DirectionRule::Pencil ? "-DRULE_PENCIL"
                                                      : "-DRULE_CLASSIC";
  auto kernel = context.kernel("directions.cl", "stroke_directions", rule);
  kernel.set_args(context.buffer(field_), context.buffer(buffers::kMagnitude.name),
                  context.buffer(buffers::kLabels.name), context.buffer(buffers::kRegionFlow.name),
                  static_cast<int>(size_.pixels()), flat_threshold_, seed_, std::cos(rotation_), std::sin(rotation_),
                  context.buffer(output_));
  context.launch(kernel, size_.pixels());
}

}  // namespace pastel
