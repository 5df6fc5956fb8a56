// libFuzzer target: the region presets JSON reader (colours, presets, overrides, pencils) on arbitrary text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "apps/region_map.hpp"
#include "host/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const pastel::StrokeParams fallback = pastel::find_preset("building").stroke;
  try {
    const auto presets =
        pastel::parse_region_presets(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json", fallback);
    for (const auto& row : presets.rows) pastel::validate(row);
  } catch (const pastel::Error&) {
  }
  return 0;
}
