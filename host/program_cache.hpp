#pragma once
#include <algorithm>
#include <boost/compute/context.hpp>
#include <boost/compute/kernel.hpp>
#include <boost/compute/program.hpp>
#include <future>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "host/binary_cache.hpp"

namespace pastel {

// A kernel file and the options it is built with: what a stage asks the program cache for.
struct ProgramKey {
  std::string file;
  std::string options;
  bool operator<(const ProgramKey& other) const {
    return std::tie(file, options) < std::tie(other.file, other.options);
  }
  bool operator==(const ProgramKey& other) const { return file == other.file && options == other.options; }
};

// The program that holds the file (several files build as one: kFilesBuiltTogether), as the cache keys it.
ProgramKey program_holding(const ProgramKey& program);

// Appends the programs of `more` that `list` lacks, in their order.
inline void add_programs(std::vector<ProgramKey>& list, const std::vector<ProgramKey>& more) {
  for (const auto& program : more) {
    if (std::find(list.begin(), list.end(), program) == list.end()) list.push_back(program);
  }
}

// Builds each (kernel file, options) program once per context from the sources embedded at build time; files
// that the renders run together and build without options share one program (kFilesBuiltTogether).
// Every program is prefixed with the headers the host shares with the kernels, rng.h (the counter-based
// generator), duotone_error.h and kubelka_munk.h (colour maths), with prefetch.h (cache hints, which CPU devices
// get through -DCPU_DEVICE) and lanes.h (loads and bilinear samples for kernels that work in float8 lanes);
// colored_pencil.cl gets duotone_error.h again in float8 lanes (names ending in _x8). Binaries are
// kept on disk (BinaryCache) so later processes skip the compiler.
class ProgramCache {
 public:
  explicit ProgramCache(const boost::compute::context& context, BinaryCache disk = {})
      : context_(context), disk_(std::move(disk)) {}
  ~ProgramCache();  // waits for a preload in progress
  ProgramCache(const ProgramCache&) = delete;
  ProgramCache& operator=(const ProgramCache&) = delete;

  // Loads those of `programs` that are on disk and not in memory, in their order, on a thread of its own:
  // a render's first use of each would wait for its load (5-9 ms each on PoCL, the device idle), where the
  // thread has it ready. program() takes a preloaded one, waiting for it if need be; a second preload waits
  // for the first to end.
  void preload(const std::vector<ProgramKey>& programs);

  // From memory, else from a binary on disk, else from source (stored on disk). A program missing from the
  // disk is claimed there first (BinaryCache::claim): a process that needs one another process is building
  // waits for it and loads its binary instead of compiling it a second time.
  boost::compute::program& program(const std::string& file, const std::string& options = "");
  boost::compute::kernel kernel(const std::string& file, const std::string& name, const std::string& options = "");
  boost::compute::kernel kernel(const ProgramKey& program, const std::string& name) {
    return kernel(program.file, name, program.options);
  }
  // Builds the program and stores it on disk unless it is there already or another process has claimed it
  // (then that one is building it); keeps nothing in memory. What `pastel build-programs` does for a render
  // that starts with empty caches, so the two processes compile on two cores.
  void build_unless_claimed(const ProgramKey& program);
  // Whether the program must be compiled: neither in memory nor on disk.
  bool missing(const ProgramKey& program) const;
  // The programs built so far (from source or from a binary on disk): a render of a new image size builds none.
  std::size_t builds() const { return programs_.size(); }
  // Of those, how many were compiled here and how many loaded from the disk (stored by an earlier process,
  // or by `pastel build-programs` beside this one).
  std::size_t compiled() const { return compiled_; }
  std::size_t loaded() const { return programs_.size() - compiled_; }
  // Every (file, options) asked for so far, in the order first asked, however it was found.
  const std::vector<ProgramKey>& requested() const { return requested_; }

 private:
  struct Source {
    std::vector<std::string> files;  // the files built together, the one asked for among them
    std::string build_options;
    std::string text;
    std::string disk_key;
  };
  Source source_of(const ProgramKey& program) const;
  std::optional<boost::compute::program> load_from_disk(const Source& source) const;
  boost::compute::program build_from_source(const Source& source) const;

  boost::compute::context context_;
  BinaryCache disk_;
  std::map<ProgramKey, boost::compute::program> programs_;  // by program_holding
  // Loads in progress or done (by program_holding), none where the binary was refused; the thread's future.
  std::map<ProgramKey, std::shared_future<std::optional<boost::compute::program>>> preloaded_;
  std::future<void> preloading_;
  std::vector<ProgramKey> requested_;
  std::size_t compiled_ = 0;
};

// The source of one embedded kernel file; throws pastel::Error for an unknown name.
const char* kernel_source(const std::string& file);

}  // namespace pastel
