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
    {"load.cl", "blur.cl", "etf.cl", "segment.cl", "scan.cl", "paper.cl", "directions.cl", "lic.cl"},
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

ProgramKey program_holding(const ProgramKey& program) {
  return {files_built_with(program.file, program.options).front(), program.options};
}

const char* kernel_source(const std::string& file) {
  const auto& sources = embedded::kernel_sources();
  const auto found = sources.find(file);
  if (found == sources.end()) throw Error("no embedded kernel file named '" + file + "'");
  return found->second;
}

ProgramCache::Source ProgramCache::source_of(const ProgramKey& program) const {
  Source source;
  source.files = files_built_with(program.file, program.options);
  // The headers shared with the host go before every program; duotone_error.h again in float8 lanes before
  // the colored-pencil kernels, the one file that scores and maps 8 at a time.
  source.text = std::string(kernel_source("rng.h")) + "\n" + kernel_source("duotone_error.h") + "\n" +
                kernel_source("kubelka_munk.h") + "\n" + kernel_source("prefetch.h") + "\n" + kernel_source("lanes.h");
  for (const auto& part : source.files) {
    if (part == "colored_pencil.cl")
      source.text +=
          std::string("\n#define PASTEL_LANES 8\n") + kernel_source("duotone_error.h") + "\n#undef PASTEL_LANES";
    source.text += std::string("\n") + kernel_source(part);
  }
  const compute::device device = context_.get_device();
  const bool cpu = (device.type() & CL_DEVICE_TYPE_CPU) != 0;
  source.build_options = std::string("-cl-std=CL1.2 ") + (cpu ? "-DCPU_DEVICE " : "") + program.options;
  source.disk_key = device.platform().name() + "\n" + device.platform().version() + "\n" + device.name() + "\n" +
                    device.driver_version() + "\n" + source.build_options + "\n" + source.text;
  return source;
}

std::optional<compute::program> ProgramCache::load_from_disk(const Source& source) const {
  const auto binary = disk_.load(source.disk_key);
  if (!binary) return std::nullopt;
  try {
    auto cached = compute::program::create_with_binary(*binary, context_);
    cached.build(source.build_options);
    return cached;
  } catch (const compute::opencl_error&) {
    return std::nullopt;  // a binary the driver no longer accepts: built from source and replaced
  }
}

compute::program ProgramCache::build_from_source(const Source& source) const {
  auto program = compute::program::create_with_source(source.text, context_);
  try {
    program.build(source.build_options);
  } catch (const compute::opencl_error& error) {
    std::string log;
    try {
      log = program.build_log();
    } catch (const compute::opencl_error&) {
      log = "(no build log)";
    }
    std::string names = source.files.front();
    for (std::size_t i = 1; i < source.files.size(); ++i) names += " + " + source.files[i];
    throw Error("kernel file " + names + " failed to build (" + error.error_string() + "): " + log);
  }
  disk_.store(source.disk_key, program.binary());
  return program;
}

ProgramCache::~ProgramCache() {
  if (preloading_.valid()) preloading_.wait();
}

void ProgramCache::preload(const std::vector<ProgramKey>& programs) {
  if (preloading_.valid()) preloading_.wait();
  std::vector<std::pair<Source, std::promise<std::optional<compute::program>>>> loads;
  for (const auto& program : programs) {
    const ProgramKey key = program_holding(program);
    if (programs_.count(key) || preloaded_.count(key)) continue;
    auto source = source_of(program);
    if (!disk_.contains(source.disk_key)) continue;
    loads.emplace_back(std::move(source), std::promise<std::optional<compute::program>>());
    preloaded_.emplace(key, loads.back().second.get_future().share());
  }
  if (loads.empty()) return;
  preloading_ = std::async(std::launch::async, [this, loads = std::move(loads)]() mutable {
    for (auto& [source, loaded] : loads) {
      try {
        loaded.set_value(load_from_disk(source));
      } catch (...) {
        loaded.set_exception(std::current_exception());
      }
    }
  });
}

compute::program& ProgramCache::program(const std::string& file, const std::string& options) {
  const ProgramKey asked{file, options};
  if (std::find(requested_.begin(), requested_.end(), asked) == requested_.end()) requested_.push_back(asked);
  const ProgramKey key = program_holding(asked);
  if (auto found = programs_.find(key); found != programs_.end()) return found->second;
  if (const auto preloaded = preloaded_.find(key); preloaded != preloaded_.end()) {
    const auto loaded = preloaded->second.get();
    preloaded_.erase(preloaded);
    if (loaded) return programs_.emplace(key, *loaded).first->second;
  }
  const auto source = source_of(asked);
  if (auto cached = load_from_disk(source)) return programs_.emplace(key, *cached).first->second;
  const auto claim = disk_.claim(source.disk_key, BinaryCache::Wait::Yes);
  // Another process may have stored it while this one waited for the claim.
  if (auto cached = load_from_disk(source)) return programs_.emplace(key, *cached).first->second;
  auto built = build_from_source(source);
  ++compiled_;
  return programs_.emplace(key, built).first->second;
}

void ProgramCache::build_unless_claimed(const ProgramKey& program) {
  const auto source = source_of(program);
  if (disk_.contains(source.disk_key)) return;
  const auto claim = disk_.claim(source.disk_key, BinaryCache::Wait::No);
  if (!claim.held() || disk_.contains(source.disk_key)) return;
  build_from_source(source);
}

bool ProgramCache::missing(const ProgramKey& program) const {
  return programs_.count(program_holding(program)) == 0 && !disk_.contains(source_of(program).disk_key);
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
