#include "host/error.hpp"

#include <boost/compute/exception/opencl_error.hpp>

namespace pastel {

void throw_opencl_error(const std::string& stage, const std::string& call, int code) {
  throw Error("stage '" + stage + "': " + call + " failed with " +
              boost::compute::opencl_error::to_string(static_cast<cl_int>(code)) + " (" +
              std::to_string(code) + ")");
}

}  // namespace pastel
