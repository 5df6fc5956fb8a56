#include "pipeline/stroke_table.hpp"

#include <algorithm>
#include <cmath>

namespace pastel {

std::vector<StrokeRow> stroke_rows(const std::vector<StrokeParams>& strokes) {
  std::vector<StrokeRow> rows;
  for (const auto& s : strokes) {
    const float darts_per_pixel = std::min(kMaxDartsPerPixel, s.density / (s.length * s.width));
    // Half the rectangle's diagonal plus half a pixel's: no pixel farther than that can overlap it.
    const float reach = 0.5f * std::hypot(s.length, s.width) + 0.7072f;
    rows.push_back({{s.length, s.width, static_cast<float>(s.along), static_cast<float>(s.across),
                     s.spread_degrees * static_cast<float>(M_PI) / 180.0f, s.density, darts_per_pixel, reach}});
  }
  return rows;
}

DartLayout dart_layout(const std::vector<StrokeRow>& rows) {
  DartLayout layout;
  float max_density = 0.0f;
  float max_reach = 0.0f;
  for (const auto& row : rows) {
    max_density = std::max(max_density, row.values[6]);
    max_reach = std::max(max_reach, row.values[7]);
  }
  layout.per_tile = std::max(1, static_cast<int>(std::ceil(max_density * static_cast<float>(layout.tile * layout.tile))));
  while (3.0f * static_cast<float>(layout.cell) < max_reach && layout.cell < layout.tile) layout.cell *= 2;
  layout.reach = max_reach;
  return layout;
}

int DartLayout::neighbour_cells() const {
  return std::max(1, static_cast<int>(std::ceil(reach / static_cast<float>(cell))));
}

DartGrid dart_grid(int width, int height, DartLayout layout) {
  DartGrid grid;
  grid.layout = layout;
  grid.tiles_x = (width + layout.tile - 1) / layout.tile;
  grid.tiles_y = (height + layout.tile - 1) / layout.tile;
  grid.cells_x = (width + layout.cell - 1) / layout.cell;
  grid.cells_y = (height + layout.cell - 1) / layout.cell;
  return grid;
}

std::string DartGrid::defines() const { return "-DTILE=" + std::to_string(layout.tile); }

}  // namespace pastel
