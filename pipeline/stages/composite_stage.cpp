#include "pipeline/stages/composite_stage.hpp"

#include <boost/compute/types/fundamental.hpp>

#include "pipeline/stages/stage_util.hpp"

namespace pastel {

std::vector<BufferSpec> PaperStage::specs(const Blackboard&) const {
  return {image_buffer("paper", size_, sizeof(float), View::Gray)};
}

void PaperStage::run(StageContext& context) {
  auto kernel = context.kernel("composite.cl", "paper_height", "-DLAYERS=1");
  kernel.set_args(size_.width, size_.height, seed_, context.buffer("paper"));
  context.launch(kernel, static_cast<std::size_t>(size_.width), static_cast<std::size_t>(size_.height), 64, 1);
}

std::vector<BufferSpec> CompositeStage::specs(const Blackboard&) const {
  return {image_buffer(target_, size_, sizeof(float) * 4, View::Rgba)};
}

ParameterList CompositeStage::parameters() const {
  return {{"mode", options_.charcoal ? "charcoal" : options_.mode == Compositing::Media ? "media" : "alpha"},
          {"layers", std::to_string(layers_)}};
}

void CompositeStage::run(StageContext& context) {
  std::string defines = "-DLAYERS=" + std::to_string(layers_);
  if (options_.mode == Compositing::Alpha) defines += " -DALPHA_BLEND";
  if (options_.charcoal) defines += " -DCHARCOAL";
  auto kernel = context.kernel("composite.cl", "composite_layers", defines);
  const auto& c = options_.paper_color;
  kernel.set_args(context.buffer(source_), context.buffer("paper"), static_cast<int>(size_.pixels()),
                  compute::float4_(c[0], c[1], c[2], 1.0f), options_.paper_texture, options_.grain,
                  context.buffer(target_));
  context.launch(kernel, size_.pixels());
}

}  // namespace pastel
