#include "pipeline/palette.hpp"

#include <fstream>
#include <sstream>

#include "host/error.hpp"
#include "host/regular_file.hpp"
#include "pipeline/named.hpp"

namespace pastel {

namespace {
Pencil pencil(const char* name, int r, int g, int b) {
  return {name, {static_cast<float>(r) / 255.0f, static_cast<float>(g) / 255.0f, static_cast<float>(b) / 255.0f}};
}
}  // namespace

const std::vector<Palette>& builtin_palettes() {
  // Typical artists' pencil colours, measured by eye against common 24-pencil sets (no vendor's data).
  static const std::vector<Palette> palettes = {
      {"artist-24",
       {pencil("lemon yellow", 250, 232, 60), pencil("cadmium yellow", 250, 196, 30), pencil("orange", 240, 130, 40),
        pencil("vermilion", 226, 72, 42), pencil("scarlet", 200, 32, 45), pencil("crimson", 150, 25, 50),
        pencil("magenta", 200, 45, 130), pencil("pink", 240, 150, 170), pencil("violet", 120, 60, 150),
        pencil("purple", 80, 40, 100), pencil("ultramarine", 40, 60, 160), pencil("cobalt blue", 30, 100, 190),
        pencil("sky blue", 110, 180, 225), pencil("turquoise", 30, 160, 170), pencil("emerald green", 20, 130, 90),
        pencil("leaf green", 70, 150, 50), pencil("yellow green", 160, 200, 60), pencil("olive green", 100, 110, 40),
        pencil("yellow ochre", 205, 150, 60), pencil("burnt sienna", 160, 80, 45), pencil("raw umber", 120, 90, 60),
        pencil("dark brown", 75, 50, 35), pencil("warm grey", 140, 130, 120), pencil("black", 35, 35, 38)}},
      {"basic-12",
       {pencil("yellow", 250, 220, 40), pencil("orange", 240, 130, 40), pencil("red", 210, 40, 40),
        pencil("pink", 240, 150, 170), pencil("violet", 120, 60, 150), pencil("blue", 40, 80, 180),
        pencil("light blue", 110, 180, 225), pencil("green", 40, 140, 60), pencil("light green", 150, 200, 70),
        pencil("ochre", 205, 150, 60), pencil("brown", 110, 70, 40), pencil("black", 35, 35, 38)}},
  };
  return palettes;
}

const Palette& find_palette(const std::string& name) { return find_named(builtin_palettes(), name, "palette"); }

Palette parse_gpl(std::istream& in, const std::string& source) {
  Palette palette;
  palette.name = source;
  std::string line;
  int number = 0;
  const auto fail = [&](const std::string& why) {
    throw Error("palette " + source + " line " + std::to_string(number) + ": " + why);
  };
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (number == 1) {
      if (line != "GIMP Palette") fail("expected the header 'GIMP Palette'");
      continue;
    }
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    if (line.rfind("Name:", 0) == 0) {
      const auto start = line.find_first_not_of(" \t", 5);
      if (start != std::string::npos) palette.name = line.substr(start);
      continue;
    }
    if (line.rfind("Columns:", 0) == 0) continue;
    std::istringstream fields(line);
    long r = -1, g = -1, b = -1;
    if (!(fields >> r >> g >> b)) fail("expected 'R G B name'");
    if (r < 0 || r > 255 || g < 0 || g > 255 || b < 0 || b > 255) fail("components must be in 0..255");
    std::string name;
    std::getline(fields >> std::ws, name);
    if (name.empty()) name = "colour " + std::to_string(palette.pencils.size() + 1);
    palette.pencils.push_back(pencil(name.c_str(), static_cast<int>(r), static_cast<int>(g), static_cast<int>(b)));
  }
  if (number == 0) fail("the file is empty");
  if (palette.pencils.size() < 2) throw Error("palette " + source + " has fewer than two colours");
  if (palette.pencils.size() > 64) throw Error("palette " + source + " has more than 64 colours");
  return palette;
}

Palette read_gpl(const std::string& path) {
  require_regular_file(path, "palette", kMaxTextFileBytes);
  std::ifstream in(path);
  if (!in) throw Error("palette '" + path + "' cannot be read");
  return parse_gpl(in, path);
}

Palette load_palette(const std::string& name_or_path) {
  const bool is_file = name_or_path.size() > 4 && name_or_path.compare(name_or_path.size() - 4, 4, ".gpl") == 0;
  return is_file ? read_gpl(name_or_path) : find_palette(name_or_path);
}

}  // namespace pastel
