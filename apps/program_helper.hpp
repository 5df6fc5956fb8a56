#pragma once
#include <sys/types.h>

#include <string>
#include <vector>

#include "host/device.hpp"

namespace pastel {

// A second process compiling, on another core, the programs a render that starts with empty caches lacks:
// PoCL compiles one program at a time in a process (a lock of its own), so a cold render had one core
// compiling and the other idle. The helper takes the programs from the last the render needs, the render
// from the first; each claims a program in the disk cache before compiling it (BinaryCache::claim), so they
// meet in the middle and neither compiles what the other has, and the render loads the helper's binaries.
class ProgramHelper {
 public:
  // Starts `pastel build-programs` when two or more of `needed` must be compiled for the runtime's device,
  // the machine has a second core, the disk cache is on and PASTEL_BUILD_HELPER is not "off".
  ProgramHelper(Runtime& runtime, const std::vector<ProgramKey>& needed);
  ~ProgramHelper();  // waits for it: by then it has stored what it built
  ProgramHelper(const ProgramHelper&) = delete;
  ProgramHelper& operator=(const ProgramHelper&) = delete;

 private:
  pid_t pid_ = -1;
};

// `pastel build-programs --device N FILE|OPTIONS...` (not in the help: the render starts it): builds the
// programs in the order given into the disk cache, skipping those already there or claimed by another
// process. Prints nothing; the render compiles whatever the helper did not.
int build_programs_command(const std::string& device_spec, const std::vector<std::string>& programs);

}  // namespace pastel
