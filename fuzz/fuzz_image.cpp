// libFuzzer target: the image loader (header check, decoding, sample checks) on arbitrary bytes. A refusal
// (pastel::Error) is the right answer to bad input; anything else that escapes, a crash, a sanitizer report
// or memory over libFuzzer's limit is a finding.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "apps/image_io.hpp"
#include "host/error.hpp"

namespace {
// A few megapixels: large enough for every decoder's paths, small enough for libFuzzer's memory limit.
constexpr std::size_t kMaxPixels = std::size_t{1} << 22;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    pastel::decode_image(std::vector<unsigned char>(data, data + size), "fuzz", kMaxPixels);
  } catch (const pastel::Error&) {
  }
  return 0;
}
