#include "pipeline/stages/composite_stage.hpp"

#include <boost/compute/types/fundamental.hpp>
#include <utility>

#include "pipeline/stages/stage_util.hpp"

namespace pastel {

namespace {
const ProgramKey kPaperProgram{"paper.cl", ""};
}  // namespace

ProgramKey CompositeStage::program() const { return {"composite.cl", "-DLAYERS=" + std::to_string(layers_)}; }

namespace scratch = buffers::scratch;

namespace {
// The lattice points an octave's pixels interpolate between: x stretched by `stretch`, `scale` pixels apart,
// one spare row and column for floating-point rounding.
ImageSize paper_lattice(ImageSize size, float stretch, float scale) {
  return {static_cast<int>(static_cast<float>(size.width - 1) * stretch / scale) + 3,
          static_cast<int>(static_cast<float>(size.height - 1) / scale) + 3};
}
ImageSize fine_lattice(ImageSize size) { return paper_lattice(size, 0.8f, 2.0f); }
ImageSize coarse_lattice(ImageSize size) { return paper_lattice(size, 0.7f, 9.0f); }
}  // namespace

std::vector<BufferSpec> PaperStage::specs(const Blackboard&) const {
  return {buffers::kPaper.spec(size_), scratch::kPaperFineLattice.spec(fine_lattice(size_).pixels()),
          scratch::kPaperCoarseLattice.spec(coarse_lattice(size_).pixels())};
}

std::vector<ProgramKey> PaperStage::programs() const { return {kPaperProgram}; }

void PaperStage::run(StageContext& context) {
  auto lattice = context.kernel(kPaperProgram, "paper_lattice");
  const std::pair<TableBufferKey, ImageSize> octaves[2] = {{scratch::kPaperFineLattice, fine_lattice(size_)},
                                                           {scratch::kPaperCoarseLattice, coarse_lattice(size_)}};
  for (cl_uint octave = 1; octave <= 2; ++octave) {
    const auto& [name, points] = octaves[octave - 1];
    lattice.set_args(seed_, octave, points.width, points.height, context.buffer(name));
    context.launch(lattice, static_cast<std::size_t>(points.width), static_cast<std::size_t>(points.height), 64, 1);
  }
  auto kernel = context.kernel(kPaperProgram, "paper_height");
  kernel.set_args(size_.width, size_.height, context.buffer(scratch::kPaperFineLattice), octaves[0].second.width,
                  context.buffer(scratch::kPaperCoarseLattice), octaves[1].second.width,
                  context.buffer(buffers::kPaper));
  context.launch(kernel, static_cast<std::size_t>(size_.width + 7) / 8, static_cast<std::size_t>(size_.height), 64, 1);
}

std::vector<BufferSpec> CompositeStage::specs(const Blackboard&) const { return {target_.spec(size_)}; }

ParameterList CompositeStage::parameters() const {
  return {{"mode", options_.charcoal ? "charcoal" : options_.mode == Compositing::Media ? "media" : "alpha"},
          {"layers", std::to_string(layers_)}};
}

std::vector<ProgramKey> CompositeStage::programs() const { return {program()}; }

void CompositeStage::run(StageContext& context) {
  // As composite.cl numbers them.
  const int mode = options_.charcoal ? 2 : options_.mode == Compositing::Alpha ? 1 : 0;
  auto kernel = context.kernel(program(), "composite_layers");
  const auto& c = options_.paper_color;
  kernel.set_args(context.buffer(source_), context.buffer(buffers::kPaper), static_cast<int>(size_.pixels()),
                  compute::float4_(c[0], c[1], c[2], 1.0f), options_.paper_texture, options_.grain, mode,
                  context.buffer(target_));
  context.launch(kernel, size_.pixels());
}

}  // namespace pastel
