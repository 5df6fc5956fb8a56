#pragma once
#include <stdexcept>
#include <string>

#include "pastel/version.hpp"

namespace pastel {

// Every failure a user can cause or see (bad input, a missing device, a kernel build, an OpenCL call) ends
// up as one of these, with a message that fits on one line.
class PASTEL_API Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// The caller's arguments refused: an unknown name, a value out of range, an image the library cannot take.
class PASTEL_API InvalidArgument : public Error {
 public:
  using Error::Error;
};

}  // namespace pastel
