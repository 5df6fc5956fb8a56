#pragma once
#include <string>

namespace pastel {

// PoCL keeps its own cache of compiled kernels (bitcode, shared objects per work-group size) and aborts the
// process when a file there is damaged (an assertion on a truncated program.bc, a failed dlopen of a
// truncated .so). Unless the user names a folder (POCL_CACHE_DIR), the tool gives PoCL a private one,
// `pocl` under its own cache folder, and checks it before PoCL starts against the manifest written after
// the last clean run (each file's path, length and checksum). Processes share the folder under a lock
// (`pocl.lock`, flock): one that finds itself alone removes the folder when any file is missing, changed or
// added since (a write cut short by a crash), so PoCL compiles afresh instead of loading it; one that starts
// beside others checks only the recorded files (the others may be writing new ones) and, if one of those is
// damaged, compiles into a folder of its own for this run. The last process out records the manifest.
// Without a cache folder of our own (PASTEL_CACHE_DIR=off) PoCL is left alone.
class PoclCacheGuard {
 public:
  // Before the first OpenCL call of the process: checks the folder and points POCL_CACHE_DIR at it.
  explicit PoclCacheGuard(const std::string& cache_folder);
  ~PoclCacheGuard();
  PoclCacheGuard(const PoclCacheGuard&) = delete;
  PoclCacheGuard& operator=(const PoclCacheGuard&) = delete;
  // After a clean run: the manifest of what the folder now holds, when no other process is using it.
  // Failures to write are ignored (the next run then finds files it has no record of and starts afresh).
  void record() const;
  const std::string& folder() const { return folder_; }

 private:
  std::string folder_;         // empty: not ours to manage
  bool own_folder_ = false;    // a folder for this run only, removed at the end
  int lock_ = -1;
};

}  // namespace pastel
