#pragma once
#include <string>
#include <vector>

namespace pastel {

// Stroke parameters of one region (pastel paper, Table 1): bold-noise rectangle l x w, thick filter extent
// S along and T across the stroke, angular spread τ in degrees, and density, the fraction of the area the
// darts' rectangles add up to (coverage; 1 covers the region once on average).
struct StrokeParams {
  float length = 35.0f;
  float width = 3.0f;
  int along = 31;
  int across = 1;
  float spread_degrees = 15.0f;
  float density = 2.5f;
};

struct Preset {
  std::string name;
  std::string origin;  // which picture and region of Table 1 it comes from
  StrokeParams stroke;
};

const std::vector<Preset>& presets();
// Throws pastel::Error naming the known presets when `name` is not one of them.
const Preset& find_preset(const std::string& name);
// Throws pastel::Error for parameters outside the supported ranges.
void validate(const StrokeParams& stroke);

}  // namespace pastel
