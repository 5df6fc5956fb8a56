#pragma once
#include <array>
#include <istream>
#include <string>
#include <vector>

namespace pastel {

struct Pencil {
  std::string name;
  std::array<float, 3> srgb;  // its look over white paper, in [0,1]
};

struct Palette {
  std::string name;
  std::vector<Pencil> pencils;
};

const std::vector<Palette>& builtin_palettes();
// Throws pastel::Error naming the built-in palettes when `name` is none of them.
const Palette& find_palette(const std::string& name);

// A GIMP palette: "GIMP Palette", optional "Name:" / "Columns:" lines and '#' comments, then "R G B name"
// lines with 0..255 components. Throws pastel::Error naming the file and line for anything else.
Palette parse_gpl(std::istream& in, const std::string& source);
Palette read_gpl(const std::string& path);

// A built-in name or a .gpl file.
Palette load_palette(const std::string& name_or_path);

}  // namespace pastel
