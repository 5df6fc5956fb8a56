#include "host/program_cache.hpp"

#include <algorithm>
#include <boost/compute/exception/opencl_error.hpp>
#include <vector>

#include "host/error.hpp"

namespace pastel {
namespace embedded {
const std::map<std::string, const char*>& kernel_sources();
}

namespace compute = boost::compute;

namespace {

// Kernel files that the renders run together and always build without options, one program each group:
// PoCL parses OpenCL C's builtin declarations once per program (about 0.2 s of a cold start a program),
// and compiles every kernel of a program to hand out its binary, so a group holds no file a style skips
// for long. Every style runs the first group; pastel and charcoal the second.
const std::vector<std::vector<std::string>> kFilesBuiltTogether = {
    {"load.cl", "etf.cl", "segment.cl", "scan.cl", "paper.cl", "directions.cl", "lic.cl"},
    {"auto_regions.cl", "detail.cl"},
};

std::vector<std::string> files_built_with(const std::string& file, const std::string& options) {
  if (options.empty()) {
    for (const auto& group : kFilesBuiltTogether) {
      if (std::find(group.begin(), group.end(), file) != group.end()) return group;
    }
  }
  return {file};
}

}  // namespace

const char* kernel_source(const std::string& file) {
  const auto& sources = embedded::kernel_sources();
  const auto found = sources.find(file);
  if (found == sources.end()) throw Error("no embedded kernel file named '" + file + "'");
  return found->second;
}

compute::program& ProgramCache::program(const std::string& file, const std::string& options) {
  const auto files = files_built_with(file, options);
  const auto key = std::make_pair(files.front(), options);
  if (auto found = programs_.find(key); found != programs_.end()) return found->second;

  // The headers shared with the host go before every program.
  std::string source = std::string(kernel_source("rng.h")) + "\n" + kernel_source("kubelka_munk.h") + "\n" +
                       kernel_source("prefetch.h") + "\n" + kernel_source("lanes.h");
  for (const auto& part : files) source += std::string("\n") + kernel_source(part);
  const compute::device device = context_.get_device();
  const bool cpu = (device.type() & CL_DEVICE_TYPE_CPU) != 0;
  const std::string build_options = std::string("-cl-std=CL1.2 ") + (cpu ? "-DCPU_DEVICE " : "") + options;
  const std::string disk_key = device.platform().name() + "\n" + device.platform().version() + "\n" + device.name() +
                               "\n" + device.driver_version() + "\n" + build_options + "\n" + source;
  if (const auto binary = disk_.load(disk_key)) {
    try {
      auto cached = compute::program::create_with_binary(*binary, context_);
      cached.build(build_options);
      return programs_.emplace(key, cached).first->second;
    } catch (const compute::opencl_error&) {
      // A binary the driver no longer accepts: build from source and replace it.
    }
  }
  auto program = compute::program::create_with_source(source, context_);
  try {
    program.build(build_options);
  } catch (const compute::opencl_error& error) {
    std::string log;
    try {
      log = program.build_log();
    } catch (const compute::opencl_error&) {
      log = "(no build log)";
    }
    std::string names = files.front();
    for (std::size_t i = 1; i < files.size(); ++i) names += " + " + files[i];
    throw Error("kernel file " + names + " failed to build (" + error.error_string() + "): " + log);
  }
  disk_.store(disk_key, program.binary());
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
