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
  // Starts `command` with --for-version V --device N -- PROGRAMS added (build_programs_command's arguments)
  // when two or more of `needed` must be compiled for the runtime's device, the process may run on a second core,
  // the disk cache is on and PASTEL_BUILD_HELPER is not "off"; an empty command starts nothing.
  ProgramHelper(Runtime& runtime, const std::vector<ProgramKey>& needed, const std::vector<std::string>& command);
  ~ProgramHelper();  // waits for it: by then it has stored what it built
  ProgramHelper(const ProgramHelper&) = delete;
  ProgramHelper& operator=(const ProgramHelper&) = delete;

 private:
  pid_t pid_ = -1;
};

// The helper the library starts: what a front end set (the Python module: its interpreter, loading the
// module again), else `pastel build-programs` with the tool installed beside the library (BIN/pastel for
// LIB/libpastel.so) or in the build folder; empty where there is none.
std::vector<std::string> library_helper_command();
void set_library_helper_command(std::vector<std::string> command);

// `build-programs --for-version V --device N FILE|OPTIONS...`: builds the programs in the order given into
// the disk cache, skipping those already there or claimed by another process; prints nothing. A library of
// another version than this one (V) asked for other sources: it builds nothing. Throws pastel::Error for a
// program word of another form or options other than -D words.
int build_programs_command(const std::string& for_version, const std::string& device_spec,
                           const std::vector<std::string>& programs);

}  // namespace pastel
