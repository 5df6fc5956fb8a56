#pragma once
#include <string>

#include "pastel/error.hpp"

namespace pastel {

// Names the OpenCL failure after the stage and the call that raised it.
[[noreturn]] void throw_opencl_error(const std::string& stage, const std::string& call, int code);

}  // namespace pastel
