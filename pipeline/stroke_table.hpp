#pragma once
#include <array>
#include <vector>

#include "pipeline/presets.hpp"

namespace pastel {

// The per-region stroke parameters as the kernels read them, one float8 per parameter region:
// (l, w, S, T, τ in radians, density, darts per pixel, reach).
struct alignas(32) StrokeRow {
  std::array<float, 8> values;
};

// Darts per pixel are capped so the dart set stays small; past one rectangle per two pixels more darts only
// add overlap that min(1, Σδ) discards anyway.
constexpr float kMaxDartsPerPixel = 0.5f;
constexpr int kDartTile = 256;

struct DartLayout {
  int per_tile = 1;  // candidates per tile: the tile area times the largest darts-per-pixel
  int tile = kDartTile;
  int cell = 4;  // a power of two at least the largest reach, so a pixel only looks at its 3x3 cells
};

std::vector<StrokeRow> stroke_rows(const std::vector<StrokeParams>& strokes);
DartLayout dart_layout(const std::vector<StrokeRow>& rows);

}  // namespace pastel
