#pragma once
// The device buffers that stages hand to one another under fixed names, each declared once with its layout:
// the stage that writes one sizes it from here, the stages that read it name it from here. Buffers private to
// one stage, and those whose names a graph chooses (a LIC's source and target, a composite's layers), are
// named where they are used.
#include <cstddef>

#include "pipeline/graph.hpp"
#include "pipeline/image.hpp"
#include "pipeline/stroke_table.hpp"

namespace pastel {

// A picture-sized buffer: `bytes_per_pixel` for each pixel of each plane.
struct ImageBufferKey {
  const char* name;
  std::size_t bytes_per_pixel;
  View view;
  BufferSpec spec(ImageSize size, int planes = 1) const {
    return {name, size.pixels() * bytes_per_pixel * static_cast<std::size_t>(planes), view, size.width, size.height,
            planes};
  }
};

// A table of `bytes_per_entry` per entry (per region, per stroke row).
struct TableBufferKey {
  const char* name;
  std::size_t bytes_per_entry;
  BufferSpec spec(std::size_t entries) const { return {name, entries * bytes_per_entry}; }
};

namespace buffers {
// The photo (load): RGBA float in [0, 1], and its luma.
inline constexpr ImageBufferKey kRgb{"rgb", 4 * sizeof(float), View::Rgba};
inline constexpr ImageBufferKey kLuma{"luma", sizeof(float), View::Gray};
// The ETF stage: Sobel gradient (x, y), its normalized magnitude, and the smoothed tangent field.
inline constexpr ImageBufferKey kGradient{"gradient", 2 * sizeof(float), View::Flow};
inline constexpr ImageBufferKey kMagnitude{"magnitude", sizeof(float), View::Gray};
inline constexpr ImageBufferKey kEtf{"etf", 2 * sizeof(float), View::Flow};
// The segmentation: each pixel's region (uint32), the region boundaries (one byte), and per region its
// mean colour (RGB, luma) and flow (direction x, y, spread, coherent).
inline constexpr ImageBufferKey kLabels{"labels", sizeof(std::uint32_t), View::Labels};
inline constexpr ImageBufferKey kBoundaries{"boundaries", 1, View::Mask};
inline constexpr TableBufferKey kRegionColor{"region-color", 4 * sizeof(float)};
inline constexpr TableBufferKey kRegionFlow{"region-flow", 4 * sizeof(float)};
// The stroke direction per pixel (the region-direction stage's default output).
inline constexpr ImageBufferKey kDirection{"direction", 2 * sizeof(float), View::Flow};
// The paper's height field.
inline constexpr ImageBufferKey kPaper{"paper", sizeof(float), View::Gray};
// Each pixel's stroke row (one byte), and the rows.
inline constexpr ImageBufferKey kParamLabels{"param-labels", 1, View::Labels};
inline constexpr TableBufferKey kStrokes{"strokes", sizeof(StrokeRow)};
}  // namespace buffers

}  // namespace pastel
