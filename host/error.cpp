#include "host/error.hpp"

#include <boost/compute/exception/opencl_error.hpp>
#include <cstdio>

namespace pastel {

void throw_opencl_error(const std::string& stage, const std::string& call, int code) {
  throw Error("stage '" + stage + "': " + call + " failed with " +
              boost::compute::opencl_error::to_string(static_cast<cl_int>(code)) + " (" +
              std::to_string(code) + ")");
}

std::string one_line(const std::string& message) {
  std::string out;
  for (std::size_t i = 0; i < message.size();) {
    const auto c = static_cast<unsigned char>(message[i]);
    // The length of a well-formed UTF-8 sequence starting here, 0 if there is none.
    std::size_t length = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    for (std::size_t k = 1; k < length; ++k)
      if (i + k >= message.size() || (static_cast<unsigned char>(message[i + k]) >> 6) != 0x2) length = 0;
    if (length > 1 || (length == 1 && c >= 0x20 && c != 0x7f)) {
      out.append(message, i, length);
      i += length;
      continue;
    }
    char escape[8];
    std::snprintf(escape, sizeof(escape), c == '\n' ? "\\n" : c == '\t' ? "\\t" : "\\x%02x", c);
    out += escape;
    ++i;
  }
  return out;
}

}  // namespace pastel
