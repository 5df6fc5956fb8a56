#pragma once
#include <cstdint>

#include "pipeline/buffer_keys.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"

namespace pastel {

enum class DirectionRule { Pastel, Pencil, Classic };

// "direction": a unit stroke direction per pixel from a per-pixel field and the region table (Sun & Huang).
// Pastel: the field where it is defined and the pixel is not flat; pencil: the region's in coherent regions;
// classic: one per region, a seeded random one where the region has no dominant direction.
class DirectionsStage : public Stage {
 public:
  // `rotation` turns every direction (the colored pencil's top layer, at a hatching angle to the bottom one).
  DirectionsStage(ImageSize size, DirectionRule rule, std::string field, float flat_threshold, std::uint32_t seed = 1,
                  std::string output = buffers::kDirection.name, float rotation_radians = 0.0f)
      : Stage(output == buffers::kDirection.name ? "region-directions" : output,
              {field, buffers::kMagnitude.name, buffers::kLabels.name, buffers::kRegionFlow.name}, {output}),
        size_(size),
        rule_(rule),
        field_(std::move(field)),
        flat_threshold_(flat_threshold),
        seed_(seed),
        output_(std::move(output)),
        rotation_(rotation_radians) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  DirectionRule rule_;
  std::string field_;
  float flat_threshold_;
  std::uint32_t seed_;
  std::string output_;
  float rotation_;
};

}  // namespace pastel
