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
  ReduceStage(ImageSize size, int factor, const std::string& output, const std::string& input = buffers::kRgb.name)
      : Stage("reduce-" + output, {input}, {output}), size_(size), factor_(factor), input_(input), output_(output) {}
  static ImageSize reduced(ImageSize size, int factor);
  ImageSize small_size() const { return reduced(size_, factor_); }
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  ParameterList parameters() const override { return {{"factor", std::to_string(factor_)}}; }
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  int factor_;
  std::string input_, output_;
};

}  // namespace pastel
