#pragma once
#include <string>

#include "pastel/error.hpp"

namespace pastel {

// An error is one line whatever names it quotes: control characters (a newline in a file name) are shown
// as escapes.
// Bytes that are not UTF-8 (a file name in another encoding) are escaped as well, so a terminal shows the line
// as it is.
std::string one_line(const std::string& message);

// Names the OpenCL failure after the stage and the call that raised it.
[[noreturn]] void throw_opencl_error(const std::string& stage, const std::string& call, int code);

}  // namespace pastel
