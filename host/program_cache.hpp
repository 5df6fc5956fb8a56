#pragma once
#include <boost/compute/context.hpp>
#include <boost/compute/kernel.hpp>
#include <boost/compute/program.hpp>
#include <map>
#include <string>
#include <utility>

#include "host/binary_cache.hpp"

namespace pastel {

// Builds each (kernel file, options) program once per context from the sources embedded at build time; files
// that the renders run together and build without options share one program (kFilesBuiltTogether).
// Every program is prefixed with the headers the host shares with the kernels, rng.h (the counter-based
// generator) and kubelka_munk.h (colour maths), with prefetch.h (cache hints, which CPU devices get
// through -DCPU_DEVICE) and lanes.h (loads and bilinear samples for kernels that work in float8 lanes). Binaries are
// kept on disk (BinaryCache) so later processes skip the compiler.
class ProgramCache {
 public:
  explicit ProgramCache(const boost::compute::context& context, BinaryCache disk = {})
      : context_(context), disk_(std::move(disk)) {}


  boost::compute::program& program(const std::string& file, const std::string& options = "");
  boost::compute::kernel kernel(const std::string& file, const std::string& name, const std::string& options = "");
  // The programs built so far (from source or from a binary on disk): a render of a new image size builds none.
  std::size_t builds() const { return programs_.size(); }

 private:
  boost::compute::context context_;
  BinaryCache disk_;
  std::map<std::pair<std::string, std::string>, boost::compute::program> programs_;
};

// The source of one embedded kernel file; throws pastel::Error for an unknown name.
const char* kernel_source(const std::string& file);

}  // namespace pastel
