#pragma once
#include <string>

namespace pastel {

// PoCL keeps its own cache of compiled kernels (bitcode, shared objects per work-group size) and aborts the
// process when a file there is damaged (an assertion on a truncated program.bc, a failed dlopen of a
// truncated .so). Unless the user names a folder (POCL_CACHE_DIR), the tool gives PoCL a private one,
// `pocl` under its own cache folder, marked as the tool's (`pastel-owned`), and checks it before PoCL starts
// against the manifest written after the last clean run (each file's path, length, modification time and
// checksum; lengths first, so a huge file is not read, and only a file whose time changed is read: a warm
// start reads none). Processes share the folder under a lock (`pocl.lock`, flock): one that
// finds itself alone removes the folder when any file is missing, changed or added since (a write cut short
// by a crash), so PoCL compiles afresh instead of loading it; one that starts beside others checks only the
// recorded files (the others may be writing new ones) and, if one of those is damaged, compiles into a new
// folder of its own for this run (mkdtemp), removed at the end. So does a run that finds a `pocl` folder it
// did not make (it is never touched), and a run without a cache folder of ours (PASTEL_CACHE_DIR=off: in
// the temporary folder), so PoCL never loads from a folder nobody checked. A manifest that is not a regular
// file of at most 4 MiB, and anything in the folder that is neither a file nor a folder, count as damage.
class PoclCacheGuard {
 public:
  // Before the first OpenCL call of the process: checks the folder and points POCL_CACHE_DIR at it.
  explicit PoclCacheGuard(const std::string& cache_folder);
  ~PoclCacheGuard();
  PoclCacheGuard(const PoclCacheGuard&) = delete;
  PoclCacheGuard& operator=(const PoclCacheGuard&) = delete;
  // After a clean run: the manifest of what the folder now holds, when no other process is using it and it
  // changed (only new or changed files are read).
  // Failures to write are ignored (the next run then finds files it has no record of and starts afresh).
  void record() const;
  const std::string& folder() const { return folder_; }

 private:
  std::string folder_;         // empty: not ours to manage
  bool own_folder_ = false;    // a folder for this run only, removed at the end
  int lock_ = -1;
};

}  // namespace pastel
