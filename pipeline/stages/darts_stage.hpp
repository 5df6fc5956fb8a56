#pragma once
#include <cstdint>

#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"
#include "pipeline/stroke_table.hpp"

namespace pastel {

// Keeps darts of the tiled progressive Poisson-disk set by rank against each region's density, compacts
// them in order ("dart-ids", the count on the blackboard as "dart_count") and finds each cell's range of
// kept darts ("cell-ranges"). "dart-positions" is the tile's point set, for the stages after.
class DartsStage : public Stage {
 public:
  DartsStage(ImageSize size, DartLayout layout, std::uint32_t seed) : size_(size), layout_(layout), seed_(seed) {}
  std::string name() const override { return "darts"; }
  std::vector<std::string> inputs() const override { return {"param-labels", "strokes"}; }
  std::vector<std::string> outputs() const override {
    return {"dart-positions", "dart-ranks", "dart-cell-first", "dart-keep", "dart-slots", "dart-ids", "cell-ranges"};
  }
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  ParameterList parameters() const override;
  void run(StageContext& context) override;

  int tiles_x() const { return (size_.width + layout_.tile - 1) / layout_.tile; }
  int tiles_y() const { return (size_.height + layout_.tile - 1) / layout_.tile; }
  int cells_x() const { return (size_.width + layout_.cell - 1) / layout_.cell; }
  int cells_y() const { return (size_.height + layout_.cell - 1) / layout_.cell; }
  int per_tile() const { return layout_.per_tile; }
  int cell() const { return layout_.cell; }
  std::size_t candidates() const { return static_cast<std::size_t>(tiles_x()) * tiles_y() * layout_.per_tile; }
  // Kernel defines shared by every stage that reads the dart layout.
  std::string defines() const;

 private:
  ImageSize size_;
  DartLayout layout_;
  std::uint32_t seed_;
};

}  // namespace pastel
