#include "host/program_cache.hpp"

#include <boost/compute/exception/opencl_error.hpp>

#include "host/error.hpp"

namespace pastel {
namespace embedded {
const std::map<std::string, const char*>& kernel_sources();
}

namespace compute = boost::compute;

const char* kernel_source(const std::string& file) {
  const auto& sources = embedded::kernel_sources();
  const auto found = sources.find(file);
  if (found == sources.end()) throw Error("no embedded kernel file named '" + file + "'");
  return found->second;
}

compute::program& ProgramCache::program(const std::string& file, const std::string& options) {
  const auto key = std::make_pair(file, options);
  if (auto found = programs_.find(key); found != programs_.end()) return found->second;

  // The headers shared with the host go before every program.
  const std::string source =
      std::string(kernel_source("rng.h")) + "\n" + kernel_source("kubelka_munk.h") + "\n" + kernel_source(file);
  auto program = compute::program::create_with_source(source, context_);
  const std::string build_options = "-cl-std=CL1.2 " + options;
  try {
    program.build(build_options);
  } catch (const compute::opencl_error& error) {
    std::string log;
    try {
      log = program.build_log();
    } catch (const compute::opencl_error&) {
      log = "(no build log)";
    }
    throw Error("kernel file " + file + " failed to build (" + error.error_string() + "): " + log);
  }
  return programs_.emplace(key, program).first->second;
}

compute::kernel ProgramCache::kernel(const std::string& file, const std::string& name, const std::string& options) {
  auto& built = program(file, options);
  try {
    return built.create_kernel(name);
  } catch (const compute::opencl_error& error) {
    throw Error("kernel '" + name + "' not found in " + file + " (" + error.error_string() + ")");
  }
}

}  // namespace pastel
