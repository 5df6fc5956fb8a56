// libFuzzer target: the GIMP palette (.gpl) reader on arbitrary text.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "host/error.hpp"
#include "pipeline/palette.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream text(std::string(reinterpret_cast<const char*>(data), size));
  try {
    pastel::parse_gpl(text, "fuzz.gpl");
  } catch (const pastel::Error&) {
  }
  return 0;
}
