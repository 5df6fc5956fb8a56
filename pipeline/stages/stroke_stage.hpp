#pragma once
#include <memory>

#include "pipeline/buffer_keys.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"
#include "pipeline/stroke_table.hpp"

namespace pastel {

// Uploads the per-region stroke table ("strokes") and the parameter-region map ("param-labels": which row
// each pixel uses; all zero without a user map).
class StrokeParametersStage : public Stage {
 public:
  StrokeParametersStage(ImageSize size, std::vector<StrokeRow> rows,
                        std::shared_ptr<const std::vector<unsigned char>> map)
      : Stage("stroke-parameters", {}, {buffers::kStrokes, buffers::kParamLabels}),
        size_(size),
        rows_(std::move(rows)),
        map_(std::move(map)) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  std::vector<StrokeRow> rows_;
  std::shared_ptr<const std::vector<unsigned char>> map_;
};

}  // namespace pastel
