#pragma once
#include <stdexcept>
#include <string>

namespace pastel {

// Every failure the user can cause or see (bad input, missing device, kernel build, OpenCL call) ends up as
// one of these, with a message that fits on one line of stderr.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Names the OpenCL failure after the stage and the call that raised it.
[[noreturn]] void throw_opencl_error(const std::string& stage, const std::string& call, int code);

}  // namespace pastel
