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
// The helper is the `pastel` tool's hidden `build-programs` command: the tool starts itself, the library the
// tool installed beside it (or found in its build folder).
class ProgramHelper {
 public:
  // Starts `tool build-programs` when two or more of `needed` must be compiled for the runtime's device, the
  // machine has a second core, the disk cache is on and PASTEL_BUILD_HELPER is not "off".
  ProgramHelper(Runtime& runtime, const std::vector<ProgramKey>& needed, const std::string& tool);
  ~ProgramHelper();  // waits for it: by then it has stored what it built
  ProgramHelper(const ProgramHelper&) = delete;
  ProgramHelper& operator=(const ProgramHelper&) = delete;

 private:
  pid_t pid_ = -1;
};

// The tool the library starts as its helper: `pastel` in the install's bin folder beside the library's, or in
// the build folder; empty where neither is an executable file.
std::string installed_helper_tool();

// How `build-programs` names a program on its command line: FILE|OPTIONS (no file name or -D option holds
// a '|'), and back; the second throws pastel::Error for a word of another form.
std::string program_word(const ProgramKey& program);
ProgramKey parse_program_word(const std::string& word);

}  // namespace pastel
