#pragma once
#include <string>
#include <vector>

namespace pastel {

// Two names are one file when they resolve to the same path (symlinks followed, "./" and ".." folded) or,
// both existing, to the same inode (hard links).
bool same_file(const std::string& a, const std::string& b);

// Every file one run writes, committed together. Each output is encoded in memory first; at commit every
// target is checked against the run's inputs and its other outputs (by path, through symlinks, and by
// identity for hard links), written beside its target under a temporary name and flushed, and only when
// all of them were written are they renamed into place. A failure before that leaves nothing behind.
class OutputFiles {
 public:
  // `inputs`: files this run reads (photo, region map, region JSON, palette); none may ever be written.
  explicit OutputFiles(std::vector<std::string> inputs);
  OutputFiles(const OutputFiles&) = delete;
  OutputFiles& operator=(const OutputFiles&) = delete;

  // Refuses a target now (same checks as at commit, against the inputs and every output planned or queued so
  // far), so a bad command fails before it renders; the target then counts as one of this run's outputs.
  // Its folder must also take a new file now (a probe is made and removed): an output into /proc or a
  // read-only folder fails before the render, not after.
  void plan(const std::string& path, const std::string& what);
  // A folder whose files the run names later (the stage dumps): no file in it, nor the folder itself, may be
  // another output, and an existing one must be a folder that takes new files.
  void plan_folder(const std::string& folder, const std::string& what);

  // Queues a file. `create_folder`: its folder may be made at commit (a stage dump folder).
  void add(const std::string& path, const std::string& what, std::vector<unsigned char> bytes,
           bool create_folder = false);

  // Writes every queued file and renames them into place; throws pastel::Error, leaving no output, if any
  // target collides with an input or another output, or cannot be written.
  void commit();

 private:
  struct Pending {
    std::string path;
    std::string what;
    std::vector<unsigned char> bytes;
    bool create_folder;
  };
  void check_target(const Pending& file) const;
  void check_not_in_reserved_folder(const Pending& file) const;

  std::vector<std::string> inputs_;
  std::vector<Pending> planned_;  // outputs named before their bytes exist
  std::vector<Pending> pending_;
  std::vector<Pending> folders_;  // planned folders (path, what)
};

}  // namespace pastel
