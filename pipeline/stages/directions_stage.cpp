#include "pipeline/stages/directions_stage.hpp"

#include <cmath>

#include "pipeline/stages/stage_util.hpp"

namespace pastel {

namespace {
const ProgramKey kDirectionsProgram{"directions.cl", ""};
}  // namespace

std::vector<BufferSpec> DirectionsStage::specs(const Blackboard&) const { return {output_.spec(size_)}; }

std::vector<ProgramKey> DirectionsStage::programs() const { return {kDirectionsProgram}; }

void DirectionsStage::run(StageContext& context) {
  auto kernel = context.kernel(kDirectionsProgram, "stroke_directions");
  kernel.set_args(context.buffer(field_), context.buffer(buffers::kMagnitude), context.buffer(buffers::kLabels),
                  context.buffer(buffers::kRegionFlow), static_cast<int>(size_.pixels()), static_cast<int>(rule_),
                  flat_threshold_, seed_, std::cos(rotation_), std::sin(rotation_), context.buffer(output_));
  context.launch(kernel, size_.pixels());
}

}  // namespace pastel
