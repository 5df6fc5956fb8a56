#include "apps/region_map.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>
#include <type_traits>

#include "apps/codecs.hpp"
#include "apps/image_header.hpp"
#include "apps/tiff_samples.hpp"
#include "host/error.hpp"
#include "host/quiet_stderr.hpp"
#include "host/regular_file.hpp"

namespace pastel {

namespace {

// nlohmann's message without its "[json.exception.parse_error.101] " tag.
std::string json_reason(const nlohmann::json::exception& error) {
  const std::string text = error.what();
  const auto tag_end = text.find("] ");
  return tag_end == std::string::npos ? text : text.substr(tag_end + 2);
}

// The entry for colours the JSON does not name.
constexpr const char* kDefaultKey = "default";

std::uint32_t parse_color(const std::string& text) {
  const bool well_formed = text.size() == 7 && text[0] == '#' &&
                           std::all_of(text.begin() + 1, text.end(), [](unsigned char c) { return std::isxdigit(c); });
  if (!well_formed) throw Error("region colour '" + text + "' is not of the form #rrggbb");
  return static_cast<std::uint32_t>(std::stoul(text.substr(1), nullptr, 16));
}

// A number of an entry, checked as parsed: a JSON number (not a boolean), finite, within [low, high], and
// whole where the field is an integer, so nothing wraps or rounds on the way into the field.
template <class Field>
void read_number(const nlohmann::json& entry, const std::string& where, const char* key, const StrokeRange& bounds,
                 Field& field) {
  const double low = bounds.low, high = bounds.high;
  if (!entry.contains(key)) return;
  const auto& value = entry.at(key);
  const std::string name = where + " \"" + key + "\"";
  if (!value.is_number()) throw Error(name + " must be a number");
  const double number = value.get<double>();
  constexpr bool whole = std::is_integral_v<Field>;
  if (!(number >= low && number <= high) || (whole && number != std::floor(number))) {
    std::ostringstream range;
    range << name << " must be " << (whole ? "an integer" : "a number") << " in [" << low << ", " << high << "]";
    throw Error(range.str());
  }
  field = static_cast<Field>(number);
}

StrokeParams preset_named(const std::string& name, const std::string& where) {
  try {
    return find_preset(name).stroke;
  } catch (const Error& error) {
    throw Error(where + ": " + error.what());
  }
}

StrokeParams stroke_from_json(const nlohmann::json& entry, const std::string& where, const StrokeParams& fallback) {
  if (entry.is_string()) return preset_named(entry.get<std::string>(), where);
  if (!entry.is_object()) throw Error(where + " must be a preset name or an object");
  for (const auto& item : entry.items()) {
    const std::string& key = item.key();
    static const char* known[] = {"preset", "pencils", "l", "w", "S", "T", "tau", "density"};
    if (std::find_if(std::begin(known), std::end(known), [&](const char* k) { return key == k; }) == std::end(known)) {
      throw Error(where + " has an unknown key \"" + key + "\" (known: preset, pencils, l, w, S, T, tau, density)");
    }
  }
  if (entry.contains("preset") && !entry.at("preset").is_string()) throw Error(where + " \"preset\" must be a name");
  StrokeParams stroke = entry.contains("preset") ? preset_named(entry.at("preset").get<std::string>(), where) : fallback;
  using namespace stroke_ranges;
  read_number(entry, where, "l", kLength, stroke.length);
  read_number(entry, where, "w", kWidth, stroke.width);
  read_number(entry, where, "S", kAlong, stroke.along);
  read_number(entry, where, "T", kAcross, stroke.across);
  read_number(entry, where, "tau", kSpread, stroke.spread_degrees);
  read_number(entry, where, "density", kDensity, stroke.density);
  return stroke;
}

}  // namespace

namespace {
void refuse_what_the_style_ignores(const nlohmann::json& entry, const std::string& where, RegionEntries reads) {
  const bool pencils = entry.is_object() && entry.contains("pencils");
  const bool strokes = entry.is_string() || (entry.is_object() && entry.size() > (pencils ? 1u : 0u));
  if (reads == RegionEntries::Pencils && strokes) {
    throw Error(where + " sets stroke parameters (a preset, l, w, S, T, tau, density), which colored-pencil does not "
                "read: it takes \"pencils\" only");
  }
  if (reads == RegionEntries::Strokes && pencils) throw Error(where + " names \"pencils\", which only colored-pencil reads");
}
}  // namespace

RegionPresets parse_region_presets(const std::string& json_text, const std::string& source, const StrokeParams& fallback,
                                   RegionEntries reads) {
  nlohmann::json document;
  // nlohmann keeps the last of two equal keys; a file that names one twice is refused instead.
  std::vector<std::set<std::string>> keys_of_open_objects;
  std::string named_twice;
  const auto find_duplicates = [&](int, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    if (event == Event::object_start) keys_of_open_objects.emplace_back();
    if (event == Event::object_end && !keys_of_open_objects.empty()) keys_of_open_objects.pop_back();
    if (event == Event::key && !keys_of_open_objects.empty() &&
        !keys_of_open_objects.back().insert(parsed.get<std::string>()).second && named_twice.empty()) {
      named_twice = parsed.get<std::string>();
    }
    return true;
  };
  try {
    document = nlohmann::json::parse(json_text, find_duplicates);
  } catch (const nlohmann::json::exception& error) {
    throw Error("region presets '" + source + "' is not valid JSON: " + json_reason(error));
  }
  if (!named_twice.empty()) throw Error("region presets '" + source + "' names \"" + named_twice + "\" twice");
  if (!document.is_object()) throw Error("region presets '" + source + "' must be a JSON object");

  RegionPresets presets;
  presets.rows.push_back(fallback);
  presets.pencils.emplace_back();
  try {
    if (document.contains(kDefaultKey)) {
      const auto& entry = document.at(kDefaultKey);
      if (entry.is_object() && entry.contains("pencils")) throw Error("region \"default\" cannot name pencils");
      refuse_what_the_style_ignores(entry, "region \"default\"", reads);
      presets.rows[0] = stroke_from_json(entry, "region \"default\"", fallback);
    }
    for (const auto& [color, entry] : document.items()) {
      if (color == kDefaultKey) continue;
      if (presets.rows.size() >= 256) throw Error("at most 255 region colours are supported");
      const auto key = parse_color(color);
      if (presets.row_of_color.count(key)) throw Error("region colour " + color + " is named twice (hex digits ignore case)");
      refuse_what_the_style_ignores(entry, "region " + color, reads);
      presets.row_of_color[key] = static_cast<unsigned char>(presets.rows.size());
      presets.rows.push_back(stroke_from_json(entry, "region " + color, fallback));
      std::vector<std::string> pencils;
      if (entry.is_object() && entry.contains("pencils")) pencils = entry.at("pencils").get<std::vector<std::string>>();
      if (entry.is_object() && entry.contains("pencils") && pencils.size() < 2) {
        throw Error("region " + color + ": \"pencils\" needs at least two names");
      }
      presets.pencils.push_back(pencils);
    }
  } catch (const nlohmann::json::exception& error) {
    throw Error("region presets '" + source + "': " + json_reason(error));
  } catch (const Error& error) {
    throw Error("region presets '" + source + "': " + error.what());
  }
  return presets;
}

namespace {
// A TIFF map as OpenCV's IMREAD_COLOR would give it: 8-bit BGR, alpha dropped, gray repeated.
cv::Mat tiff_as_8bit_bgr(const cv::Mat& decoded) {
  if (decoded.empty()) return {};
  cv::Mat eight;
  decoded.convertTo(eight, CV_8U, decoded.depth() == CV_32F ? 255.0 : 1.0);
  if (eight.channels() == 3) return eight;
  cv::Mat bgr;
  cv::cvtColor(eight, bgr, eight.channels() == 1 ? cv::COLOR_GRAY2BGR : cv::COLOR_BGRA2BGR);
  return bgr;
}
}  // namespace

std::vector<unsigned char> decode_region_map(const std::vector<unsigned char>& bytes, const std::string& source,
                                             ImageSize expected, const std::map<std::uint32_t, unsigned char>& row_of_color) {
  const auto declared = declared_image_size(bytes);
  if (!declared) {
    throw Error("region map '" + source + "' is not an image this tool reads (" + std::string(kReadableFormats) +
                "), or its header is damaged");
  }
  const auto wrong_size = [&](ImageSize size) {
    return Error("region map '" + source + "' is " + std::to_string(size.width) + "x" + std::to_string(size.height) +
                 " but the image is " + std::to_string(expected.width) + "x" + std::to_string(expected.height));
  };
  // Checked from the header, so a map declaring a huge size is never decoded.
  if (declared->width != expected.width || declared->height != expected.height) throw wrong_size(*declared);
  cv::Mat map;
  try {
    const QuietStderr quiet;
    if (is_tiff(bytes)) {
      map = tiff_as_8bit_bgr(decode_tiff(bytes));
    } else {
      map = decode_image_file(bytes, cv::IMREAD_COLOR);
    }
  } catch (const cv::Exception&) {
    map.release();
  }
  if (map.empty()) throw Error("region map '" + source + "' is not an image the decoders can read (damaged, cut short, or a variant of its format they do not support)");
  if (map.cols != expected.width || map.rows != expected.height) throw wrong_size({map.cols, map.rows});
  std::vector<unsigned char> rows(expected.pixels(), 0);
  for (int y = 0; y < map.rows; ++y) {
    for (int x = 0; x < map.cols; ++x) {
      const auto bgr = map.at<cv::Vec3b>(y, x);
      const std::uint32_t key = (static_cast<std::uint32_t>(bgr[2]) << 16) | (static_cast<std::uint32_t>(bgr[1]) << 8) | bgr[0];
      const auto found = row_of_color.find(key);
      if (found != row_of_color.end()) rows[static_cast<std::size_t>(y) * map.cols + x] = found->second;
    }
  }
  return rows;
}

RegionAssignment load_region_map(const std::string& map_path, const std::string& json_path, ImageSize expected,
                                 const StrokeParams& fallback, RegionEntries reads) {
  require_regular_file(json_path, "region presets", kMaxTextFileBytes);
  require_regular_file(map_path, "region map");
  const auto json_bytes = read_file_bytes(json_path, "region presets");
  auto presets = parse_region_presets(std::string(json_bytes.begin(), json_bytes.end()), json_path, fallback, reads);
  RegionAssignment assignment;
  assignment.map = std::make_shared<const std::vector<unsigned char>>(
      decode_region_map(read_file_bytes(map_path, "region map"), map_path, expected, presets.row_of_color));
  assignment.rows = std::move(presets.rows);
  assignment.pencils = std::move(presets.pencils);
  return assignment;
}

namespace {

// Distinct colours for n regions, ascending as "#rrggbb" strings, so a JSON object (whose keys are kept in
// that order) lists them in region order. Hues step by the golden angle; none is black, which marks pixels
// of row 0.
std::vector<std::uint32_t> region_colors(std::size_t count) {
  std::vector<std::uint32_t> colors;
  for (std::size_t r = 0; r < count; ++r) {
    const double hue = std::fmod(static_cast<double>(r) * 0.618033988749895, 1.0) * 6.0;
    const double saturation = 0.45 + 0.15 * static_cast<double>(r % 4);
    const double value = 0.95 - 0.2 * static_cast<double>((r / 4) % 3);
    const double chroma = value * saturation;
    const double second = chroma * (1.0 - std::abs(std::fmod(hue, 2.0) - 1.0));
    const int sector = static_cast<int>(hue);
    const double rgb[6][3] = {{chroma, second, 0}, {second, chroma, 0}, {0, chroma, second},
                              {0, second, chroma}, {second, 0, chroma}, {chroma, 0, second}};
    std::uint32_t color = 0;
    for (int c = 0; c < 3; ++c) {
      color = (color << 8) | static_cast<std::uint32_t>(std::lround(255.0 * (rgb[sector][c] + value - chroma)));
    }
    while (color == 0 || std::find(colors.begin(), colors.end(), color) != colors.end()) ++color;
    colors.push_back(color);
  }
  std::sort(colors.begin(), colors.end());
  return colors;
}

std::string color_key(std::uint32_t color) {
  char text[8];
  std::snprintf(text, sizeof(text), "#%06x", color);
  return text;
}

nlohmann::json stroke_json(const StrokeParams& stroke) {
  return {{"l", stroke.length}, {"w", stroke.width},           {"S", stroke.along},
          {"T", stroke.across}, {"tau", stroke.spread_degrees}, {"density", stroke.density}};
}

}  // namespace

RegionMapFiles region_map_files(const std::vector<unsigned char>& rows, ImageSize size,
                                const std::vector<StrokeParams>& strokes) {
  const auto colors = region_colors(strokes.size() - 1);
  cv::Mat map(size.height, size.width, CV_8UC3);
  for (int y = 0; y < size.height; ++y) {
    for (int x = 0; x < size.width; ++x) {
      const unsigned char row = rows[static_cast<std::size_t>(y) * size.width + x];
      const std::uint32_t color = row == 0 ? 0 : colors[row - 1];
      map.at<cv::Vec3b>(y, x) = cv::Vec3b(static_cast<uchar>(color & 0xff), static_cast<uchar>((color >> 8) & 0xff),
                                          static_cast<uchar>(color >> 16));
    }
  }
  RegionMapFiles files;
  if (!encode_image_file(".png", map, files.map)) throw Error("could not encode the region map");
  nlohmann::json document = {{kDefaultKey, stroke_json(strokes[0])}};
  for (std::size_t r = 1; r < strokes.size(); ++r) document[color_key(colors[r - 1])] = stroke_json(strokes[r]);
  const std::string text = document.dump(2) + "\n";
  files.presets.assign(text.begin(), text.end());
  return files;
}

}  // namespace pastel
