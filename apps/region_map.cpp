#include "apps/region_map.hpp"

#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "host/error.hpp"

namespace pastel {

namespace {

std::uint32_t parse_color(const std::string& text) {
  unsigned value = 0;
  if (text.size() != 7 || text[0] != '#' || std::sscanf(text.c_str() + 1, "%6x", &value) != 1) {
    throw Error("region colour '" + text + "' is not of the form #rrggbb");
  }
  return value;
}

StrokeParams stroke_from_json(const nlohmann::json& entry, const StrokeParams& fallback) {
  if (entry.is_string()) return find_preset(entry.get<std::string>()).stroke;
  if (!entry.is_object() || (!entry.contains("preset") && !entry.contains("pencils"))) {
    throw Error("a region entry must be a preset name or an object with \"preset\" or \"pencils\"");
  }
  StrokeParams stroke = entry.contains("preset") ? find_preset(entry.at("preset").get<std::string>()).stroke : fallback;
  const auto number = [&](const char* key, auto& field) {
    if (entry.contains(key)) field = entry.at(key).get<std::decay_t<decltype(field)>>();
  };
  number("l", stroke.length);
  number("w", stroke.width);
  number("S", stroke.along);
  number("T", stroke.across);
  number("tau", stroke.spread_degrees);
  number("density", stroke.density);
  return stroke;
}

}  // namespace

RegionAssignment load_region_map(const std::string& map_path, const std::string& json_path, ImageSize expected,
                                 const StrokeParams& fallback) {
  std::ifstream json_file(json_path);
  if (!json_file) throw Error("region presets '" + json_path + "' cannot be read");
  nlohmann::json document;
  try {
    document = nlohmann::json::parse(json_file);
  } catch (const nlohmann::json::exception& error) {
    throw Error("region presets '" + json_path + "' is not valid JSON: " + std::string(error.what()));
  }
  if (!document.is_object()) throw Error("region presets '" + json_path + "' must be a JSON object");

  RegionAssignment assignment;
  assignment.rows.push_back(fallback);
  assignment.pencils.emplace_back();
  std::map<std::uint32_t, unsigned char> row_of_color;
  try {
    for (const auto& [color, entry] : document.items()) {
      if (assignment.rows.size() >= 256) throw Error("at most 255 region colours are supported");
      const auto key = parse_color(color);
      row_of_color[key] = static_cast<unsigned char>(assignment.rows.size());
      assignment.rows.push_back(stroke_from_json(entry, fallback));
      std::vector<std::string> pencils;
      if (entry.is_object() && entry.contains("pencils")) pencils = entry.at("pencils").get<std::vector<std::string>>();
      if (entry.is_object() && entry.contains("pencils") && pencils.size() < 2) {
        throw Error("region " + color + ": \"pencils\" needs at least two names");
      }
      assignment.pencils.push_back(pencils);
    }
  } catch (const nlohmann::json::exception& error) {
    throw Error("region presets '" + json_path + "': " + std::string(error.what()));
  }

  cv::Mat map = cv::imread(map_path, cv::IMREAD_COLOR);
  if (map.empty()) throw Error("region map '" + map_path + "' is missing or not an image");
  if (map.cols != expected.width || map.rows != expected.height) {
    throw Error("region map is " + std::to_string(map.cols) + "x" + std::to_string(map.rows) + " but the image is " +
                std::to_string(expected.width) + "x" + std::to_string(expected.height));
  }
  auto rows = std::make_shared<std::vector<unsigned char>>(expected.pixels(), 0);
  for (int y = 0; y < map.rows; ++y) {
    for (int x = 0; x < map.cols; ++x) {
      const auto bgr = map.at<cv::Vec3b>(y, x);
      const std::uint32_t key = (static_cast<std::uint32_t>(bgr[2]) << 16) | (static_cast<std::uint32_t>(bgr[1]) << 8) | bgr[0];
      const auto found = row_of_color.find(key);
      if (found != row_of_color.end()) (*rows)[static_cast<std::size_t>(y) * map.cols + x] = found->second;
    }
  }
  assignment.map = rows;
  return assignment;
}

}  // namespace pastel
