#pragma once
#include <cstdint>

#include "pipeline/board_keys.hpp"
#include "pipeline/buffer_keys.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"

namespace pastel {

// In this order: directions.cl takes the rule as its number.
enum class DirectionRule { Pastel, Pencil, Classic };

// "direction": a unit stroke direction per pixel from a per-pixel field and the region table (Sun & Huang).
// Pastel: the field where it is defined and the pixel is not flat; pencil: the region's in coherent regions;
// classic: one per region, a seeded random one where the region has no dominant direction.
class DirectionsStage : public Stage {
 public:
  // `rotation` turns every direction (the colored pencil's top layer, at a hatching angle to the bottom one).
  // `field`: a tangent field of the ETF's layout; `output` one of the direction's.
  DirectionsStage(ImageSize size, DirectionRule rule, const ImageBufferKey& field, float flat_threshold,
                  std::uint32_t seed = 1, const ImageBufferKey& output = buffers::kDirection,
                  float rotation_radians = 0.0f)
      : Stage(output == buffers::kDirection ? std::string("region-directions") : std::string(output),
              {field, buffers::kMagnitude, buffers::kLabels, buffers::kRegionFlow}, {output}),
        size_(size),
        rule_(rule),
        field_(with_layout_of(field, buffers::kEtf)),
        flat_threshold_(flat_threshold),
        seed_(seed),
        output_(with_layout_of(output, buffers::kDirection)),
        rotation_(rotation_radians) {
    reads(board::kRegionCount);
  }
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  DirectionRule rule_;
  ImageBufferKey field_;
  float flat_threshold_;
  std::uint32_t seed_;
  ImageBufferKey output_;
  float rotation_;
};

}  // namespace pastel
