#pragma once
#include <string>

#include "pipeline/buffer_keys.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"

namespace pastel {

// An RGBA image ("rgb" unless named) averaged over factor x factor boxes (cut short at the right and bottom
// edges) into `output`: the photo for the automatic regions' analysis, or for a reduced segmentation.
class ReduceStage : public Stage {
 public:
  // `output` and `input` of the photo's layout (RGBA).
  ReduceStage(ImageSize size, int factor, const ImageBufferKey& output, const ImageBufferKey& input = buffers::kRgb)
      : Stage("reduce-" + std::string(output), {input}, {output}),
        size_(size),
        factor_(factor),
        input_(with_layout_of(input, buffers::kRgb)),
        output_(with_layout_of(output, buffers::kRgb)) {}
  static ImageSize reduced(ImageSize size, int factor);
  ImageSize small_size() const { return reduced(size_, factor_); }
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  ParameterList parameters() const override { return {{"factor", std::to_string(factor_)}}; }
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  int factor_;
  ImageBufferKey input_, output_;
};

}  // namespace pastel
