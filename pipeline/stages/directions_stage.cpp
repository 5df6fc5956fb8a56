#include "pipeline/stages/directions_stage.hpp"

#include <cmath>
#include <vector>

#include "pipeline/rng.hpp"
#include "pipeline/stages/stage_util.hpp"

namespace pastel {

namespace {
const ProgramKey kDirectionsProgram{"directions.cl", ""};
}  // namespace

std::vector<BufferSpec> DirectionsStage::specs(const Blackboard&) const { return {output_.spec(size_)}; }

std::vector<ProgramKey> DirectionsStage::programs() const { return {kDirectionsProgram}; }

void DirectionsStage::run(StageContext& context) {
  // The classic rule's seeded direction of every region; the other rules read none.
  std::vector<cl_float2> angles(1, cl_float2{{0.0f, 0.0f}});
  if (rule_ == DirectionRule::Classic) {
    angles.resize(context.get(board::kRegionCount));
    for (std::uint32_t region = 0; region < angles.size(); ++region) {
      const float angle = 3.14159265f * rng::pastel_uniform(seed_, PASTEL_STREAM_REGION_ANGLE, region);
      angles[region] = cl_float2{{std::cos(angle), std::sin(angle)}};
    }
  }
  const auto region_angle = context.table(angles.data(), angles.size() * sizeof(cl_float2));
  auto kernel = context.kernel(kDirectionsProgram, "stroke_directions");
  kernel.set_args(context.buffer(field_), context.buffer(buffers::kMagnitude), context.buffer(buffers::kLabels),
                  context.buffer(buffers::kRegionFlow), region_angle, static_cast<int>(size_.pixels()),
                  static_cast<int>(rule_), flat_threshold_, std::cos(rotation_), std::sin(rotation_),
                  context.buffer(output_));
  context.launch(kernel, size_.pixels());
}

}  // namespace pastel
