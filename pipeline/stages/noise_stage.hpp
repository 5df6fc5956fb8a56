#pragma once
#include <cstdint>

#include "pipeline/buffer_keys.hpp"
#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"
#include "pipeline/stages/darts_stage.hpp"
#include "pipeline/stroke_table.hpp"

namespace pastel {

// Each kept dart's rectangle: centre, orientation (stroke direction plus a seeded Gaussian jitter), size.
class DartShapesStage : public Stage {
 public:
  DartShapesStage(ImageSize size, DartGrid grid, std::uint32_t seed, float jitter_radians)
      : Stage("dart-shapes",
              {buffers::kDartIds, buffers::scratch::kDartPositions, buffers::kParamLabels, buffers::kStrokes,
               buffers::kDirection},
              {buffers::kDartShape, buffers::kDartSize}),
        size_(size),
        grid_(grid),
        seed_(seed),
        jitter_(jitter_radians) {
    reads(board::kDartCount);
  }
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  DartGrid grid_;
  std::uint32_t seed_;
  float jitter_;
};

struct ColorCoordination {
  float strength = 0.5f;  // probability that a dart's colour is coordinated at all
  bool darker = false;    // the reversed rule: channels go to 0, E = c^2
  bool saturated_on_top = true;
  bool monochrome = false;  // darts take the luminance of their colour (charcoal)
};

// Stochastic colour coordination (eqs. 2-3) and the layer of each dart by saturation ("dart-color").
class ColorCoordinationStage : public Stage {
 public:
  ColorCoordinationStage(ImageSize size, int layers, ColorCoordination options, std::uint32_t seed)
      : Stage("color-coordination", {buffers::kDartIds, buffers::kDartShape, buffers::kRgb}, {buffers::kDartColor}),
        size_(size),
        layers_(layers),
        options_(options),
        seed_(seed) {
    reads(board::kDartCount);
  }
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  ParameterList parameters() const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;

 private:
  ImageSize size_;
  int layers_;
  ColorCoordination options_;
  std::uint32_t seed_;
};

// Anti-aliased deposition of the rectangles into `layers` premultiplied planes ("noise": (d c, d)).
class BoldNoiseStage : public Stage {
 public:
  BoldNoiseStage(ImageSize size, int layers, DartGrid grid)
      : Stage("bold-noise", {buffers::kDartShape, buffers::kDartSize, buffers::kDartColor, buffers::kCellRanges},
              {buffers::kNoise, buffers::scratch::kCellReaches}),
        size_(size),
        layers_(layers),
        grid_(grid) {}
  std::vector<BufferSpec> specs(const Blackboard& board) const override;
  std::vector<ProgramKey> programs() const override;
  void run(StageContext& context) override;
  double reference_seconds() const override;

 private:
  ImageSize size_;
  int layers_;
  DartGrid grid_;
};

}  // namespace pastel
