#pragma once
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "pipeline/presets.hpp"

namespace pastel {

// The per-region stroke parameters as the kernels read them, one float8 per parameter region:
// (l, w, S, T, τ in radians, density, darts per pixel, reach).
struct alignas(32) StrokeRow {
  std::array<float, 8> values;
};

// Darts per pixel are capped so the dart set stays small; past one rectangle per pixel more darts only
// add overlap that min(1, Σδ) discards anyway.
constexpr float kMaxDartsPerPixel = 1.0f;
constexpr int kDartTile = 256;

struct DartLayout {
  int per_tile = 1;  // candidates per tile: the tile area times the largest darts-per-pixel
  int tile = kDartTile;
  // A power of two about a third of the largest reach: a pixel looks at the (2n+1)^2 cells within reach
  // (n = neighbour_cells()), an area near (2 reach)^2 rather than the (3 · 2 reach)^2 of reach-sized cells.
  int cell = 4;
  float reach = 0.0f;  // the largest half diagonal of a stroke
  int neighbour_cells() const;
};

// The layout over one image: how many tiles and cells cover it. Candidate id = tile * per_tile + j.
struct DartGrid {
  DartLayout layout;
  int tiles_x = 1, tiles_y = 1;
  int cells_x = 1, cells_y = 1;
  std::size_t candidates() const {
    return static_cast<std::size_t>(tiles_x) * static_cast<std::size_t>(tiles_y) * static_cast<std::size_t>(layout.per_tile);
  }
  // The -D defines of the kernels that read the layout: the tile only, which is fixed (the cell size follows
  // the strokes, which the automatic strokes choose per photo: as an argument it compiles nothing new).
  std::string defines() const;
};

std::vector<StrokeRow> stroke_rows(const std::vector<StrokeParams>& strokes);
DartLayout dart_layout(const std::vector<StrokeRow>& rows);
DartGrid dart_grid(int width, int height, DartLayout layout);

}  // namespace pastel
