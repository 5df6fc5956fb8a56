#pragma once
#include <cstdint>

#include "pipeline/buffer_keys.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"
#include "pipeline/stroke_table.hpp"

namespace pastel {

// darts.cl with the layout's defines: the darts and the dart shapes stages build it.
inline ProgramKey dart_program(const DartGrid& grid) { return {"darts.cl", grid.defines()}; }

// Keeps darts of the tiled progressive Poisson-disk set by rank against each region's density, compacts
// them in order ("dart-ids", the count on the blackboard as "dart_count") and finds each cell's range of
// kept darts ("cell-ranges"). "dart-positions" is the tile's point set, for the stages after.
class DartsStage : public Stage {
 public:
  DartsStage(ImageSize size, DartGrid grid, std::uint32_t seed)
      : Stage("darts", {buffers::kParamLabels, buffers::kStrokes},
              {buffers::scratch::kDartPositions, buffers::scratch::kDartRanks, buffers::scratch::kDartCellFirst,
               buffers::scratch::kDartKeep, buffers::scratch::kDartSlots, buffers::scratch::kDartScanTotals,
               buffers::kDartIds, buffers::kCellRanges}),
        size_(size),
        grid_(grid),
        seed_(seed) {
    writes(board::kDartCount);
  }
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  ParameterList parameters() const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;
  double reference_seconds() const override;

 private:
  ImageSize size_;
  DartGrid grid_;
  std::uint32_t seed_;
};

}  // namespace pastel
