#pragma once
#include <cstdint>
#include <map>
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

// A user label map (an image whose colours name regions) and a JSON object from colour to preset, or to a
// preset with overrides, or to explicit parameters; "default" is for the colours it does not name:
//   {"#87ceeb": "sky", "#228b22": {"preset": "leaves", "l": 20, "density": 1.5},
//    "#a0522d": {"l": 4, "w": 2, "S": 10, "T": 1, "tau": 20, "density": 2.5}, "default": "building"}
// For colored pencil an entry may name its pencils instead (two: a fixed pair; more: a set to choose from):
//   {"#ff0000": {"pencils": ["crimson", "lemon yellow"]}}
// Throws pastel::Error for a map of another size, bad JSON, unknown presets or too many colours.
// The two files' readers, from memory:
struct RegionPresets {
  std::vector<StrokeParams> rows;                 // row 0: `fallback` or the JSON's "default"
  std::vector<std::vector<std::string>> pencils;  // per row
  std::map<std::uint32_t, unsigned char> row_of_color;  // 0xrrggbb to its row
};
// What the style reads of an entry: stroke parameters (pastel, charcoal) or pencils (colored pencil); an
// entry that sets what the style does not read is refused rather than ignored.
enum class RegionEntries { Any, Strokes, Pencils };
RegionPresets parse_region_presets(const std::string& json_text, const std::string& source, const StrokeParams& fallback,
                                   RegionEntries reads = RegionEntries::Any);
// Each pixel's row: the row of its colour, 0 for colours not named. The header must declare `expected`.
std::vector<unsigned char> decode_region_map(const std::vector<unsigned char>& bytes, const std::string& source,
                                             ImageSize expected, const std::map<std::uint32_t, unsigned char>& row_of_color);
RegionAssignment load_region_map(const std::string& map_path, const std::string& json_path, ImageSize expected,
                                 const StrokeParams& fallback, RegionEntries reads = RegionEntries::Any);

struct RegionMapFiles {
  std::vector<unsigned char> map;      // PNG: a colour per region
  std::vector<unsigned char> presets;  // JSON: each colour's explicit parameters, and "default"
};

// The files load_region_map reads back to the same stroke table and map: `rows` is each pixel's stroke
// row, `strokes` the table (row 0 becomes "default", and its pixels black).
RegionMapFiles region_map_files(const std::vector<unsigned char>& rows, ImageSize size,
                                const std::vector<StrokeParams>& strokes);

}  // namespace pastel
