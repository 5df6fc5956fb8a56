#pragma once
#include <array>
#include <cstdint>

#include "pipeline/buffer_keys.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"

namespace pastel {

// The procedural paper height field ("paper", mean 1/2).
class PaperStage : public Stage {
 public:
  PaperStage(ImageSize size, std::uint32_t seed)
      : Stage("paper", {},
              {buffers::kPaper, buffers::scratch::kPaperFineLattice, buffers::scratch::kPaperCoarseLattice}),
        size_(size),
        seed_(seed) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  std::uint32_t seed_;
};

enum class Compositing { Media, Alpha };

struct CompositeOptions {
  Compositing mode = Compositing::Media;
  std::array<float, 3> paper_color{0.96f, 0.94f, 0.88f};
  float paper_texture = 0.12f;  // how much the paper's valleys darken bare paper
  float grain = 0.2f;           // how much more pigment the paper's peaks catch than its valleys
  bool charcoal = false;        // opaque black pigment, tone by coverage on the paper's tooth (one layer)
};

// The layered rendering over the paper ("picture").
class CompositeStage : public Stage {
 public:
  // `source`: `layers` planes of the filtered layers' layout.
  CompositeStage(ImageSize size, int layers, CompositeOptions options,
                 const ImageBufferKey& source = buffers::kFiltered, const ImageBufferKey& target = buffers::kPicture)
      : Stage("composite", {source, buffers::kPaper}, {target}),
        size_(size),
        layers_(layers),
        options_(options),
        source_(with_layout_of(source, buffers::kFiltered)),
        target_(with_layout_of(target, buffers::kPicture)) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  ParameterList parameters() const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ProgramKey program() const;
  ImageSize size_;
  int layers_;
  CompositeOptions options_;
  ImageBufferKey source_;
  ImageBufferKey target_;
};

}  // namespace pastel
