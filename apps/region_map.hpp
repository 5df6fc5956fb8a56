#pragma once
#include <memory>
#include <string>
#include <vector>

#include "pipeline/image.hpp"
#include "pipeline/presets.hpp"

namespace pastel {

struct RegionAssignment {
  std::vector<StrokeParams> rows;  // row 0: the command line's preset, for colours the JSON does not name
  std::vector<std::vector<std::string>> pencils;  // per row, the pencils it names (colored-pencil); empty: any
  std::shared_ptr<const std::vector<unsigned char>> map;
};

// A user label map (an image whose colours name regions) and a JSON object from colour to preset:
//   {"#87ceeb": "sky", "#228b22": {"preset": "leaves", "l": 20, "density": 1.5}}
// For colored pencil an entry may name its pencils instead (two: a fixed pair; more: a set to choose from):
//   {"#ff0000": {"pencils": ["crimson", "lemon yellow"]}}
// Throws pastel::Error for a map of another size, bad JSON, unknown presets or too many colours.
RegionAssignment load_region_map(const std::string& map_path, const std::string& json_path, ImageSize expected,
                                 const StrokeParams& fallback);

}  // namespace pastel
