// libFuzzer target: the region map reader on arbitrary bytes. The map must be the photo's size; here the
// photo is taken to be whatever size the bytes declare (up to a megapixel), so decoding is reached too.
#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "apps/image_header.hpp"
#include "apps/region_map.hpp"
#include "host/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::map<std::uint32_t, unsigned char> rows{{0xff0000, 1}, {0x00ff00, 2}, {0x0000ff, 3}};
  const std::vector<unsigned char> bytes(data, data + size);
  const auto declared = pastel::declared_image_size(bytes);
  const pastel::ImageSize photo =
      declared && declared->pixels() <= (std::size_t{1} << 20) ? *declared : pastel::ImageSize{16, 16};
  try {
    pastel::decode_region_map(bytes, "fuzz.png", photo, rows);
  } catch (const pastel::Error&) {
  }
  return 0;
}
