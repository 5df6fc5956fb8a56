#include "apps/output_files.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <array>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <random>

#include "host/error.hpp"

namespace pastel {
namespace fs = std::filesystem;

bool same_file(const std::string& a, const std::string& b) {
  std::error_code error;
  if (fs::exists(a, error) && fs::exists(b, error) && fs::equivalent(a, b, error)) return true;
  const auto canonical_a = fs::weakly_canonical(fs::absolute(a, error), error);
  const auto canonical_b = fs::weakly_canonical(fs::absolute(b, error), error);
  return canonical_a == canonical_b;
}

namespace {

fs::path folder_of(const fs::path& path) { return path.has_parent_path() ? path.parent_path() : fs::path("."); }

// Where writing `path` lands: through every symlink of its last component (a dangling one too), so the link
// stays and what it names is replaced, as writing through it would.
fs::path resolved_target(const fs::path& path) {
  fs::path target = path;
  std::error_code error;
  for (int hop = 0; hop < 40 && fs::is_symlink(fs::symlink_status(target, error)); ++hop) {
    const fs::path link = fs::read_symlink(target, error);
    if (error) break;
    target = link.is_absolute() ? link : folder_of(target) / link;
  }
  return target;
}

// Throws the reason (a full disk, a read-only folder) and leaves no file behind when it fails.
void write_flushed(const fs::path& path, const std::vector<unsigned char>& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(std::strerror(errno));
  std::size_t done = 0;
  int failure = 0;
  while (done < bytes.size()) {
    const auto written = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (written <= 0) {
      failure = written < 0 ? errno : ENOSPC;
      break;
    }
    done += static_cast<std::size_t>(written);
  }
  if (failure == 0 && ::fsync(fd) != 0) failure = errno;
  if (::close(fd) != 0 && failure == 0) failure = errno;
  if (failure != 0) {
    ::unlink(path.c_str());
    throw Error(std::strerror(failure));
  }
}

// One output of a commit in progress. The handlers of interrupting signals undo it as a failure would, with
// async-signal-safe calls only (rename, unlink) on names fixed before they are installed.
struct CommitEntry {
  std::string target, temporary, backup;
  // Set before the step they name starts, so that an interrupting signal undoes a step under way (a write
  // takes its fsync's time): written, the temporary may exist; backed_up, the backup may; renaming, the
  // rename may have happened (the temporary is gone once it has). Their names are unique to this commit.
  volatile sig_atomic_t written = 0, backed_up = 0, renaming = 0;
};
std::vector<CommitEntry> commit_entries;
std::vector<std::string> commit_folders;        // folders the commit makes, parents first
volatile sig_atomic_t commit_folders_made = 0;  // how many of them it has made
volatile sig_atomic_t commit_finished = 0;      // every output is in place: nothing to undo any more

// Replaced targets get their old files back (or go, if there were none); the rest leave no file behind.
void undo_commit() {
  for (auto& entry : commit_entries) {
    if (entry.renaming && ::access(entry.temporary.c_str(), F_OK) != 0) {
      if (entry.backed_up) {
        ::rename(entry.backup.c_str(), entry.target.c_str());
      } else {
        ::unlink(entry.target.c_str());
      }
    } else {
      if (entry.written) ::unlink(entry.temporary.c_str());
      if (entry.backed_up) ::unlink(entry.backup.c_str());
    }
  }
  for (auto made = commit_folders_made; made > 0; --made) ::rmdir(commit_folders[made - 1].c_str());
}

void undo_and_die(int signal_number) {
  if (!commit_finished) undo_commit();
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

// Installs the handlers for the lifetime of a commit and restores the previous ones after it.
class SignalGuard {
 public:
  SignalGuard() {
    struct sigaction action {};
    action.sa_handler = undo_and_die;
    sigemptyset(&action.sa_mask);
    for (std::size_t i = 0; i < kSignals.size(); ++i) ::sigaction(kSignals[i], &action, &previous_[i]);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;
  ~SignalGuard() {
    for (std::size_t i = 0; i < kSignals.size(); ++i) ::sigaction(kSignals[i], &previous_[i], nullptr);
  }

 private:
  static constexpr std::array<int, 4> kSignals{SIGINT, SIGTERM, SIGHUP, SIGQUIT};
  std::array<struct sigaction, 4> previous_{};
};

// Makes and removes a probe file in `folder`: what would stop the output's own write stops it now.
void require_folder_takes_files(const fs::path& folder, const std::string& what) {
  std::error_code error;
  if (!fs::is_directory(folder, error)) return;  // check_target names a missing folder
  std::string probe = (folder / ".pastel-probe-XXXXXX").string();
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) {
    throw Error("cannot write " + what + ": '" + folder.string() + "' takes no new file (" + std::strerror(errno) + ")");
  }
  ::close(fd);
  ::unlink(probe.c_str());
}

}  // namespace

OutputFiles::OutputFiles(std::vector<std::string> inputs) : inputs_(std::move(inputs)) {}

void OutputFiles::plan(const std::string& path, const std::string& what) {
  planned_.push_back({path, what, {}, false});
  try {
    check_target(planned_.back());
    check_not_in_reserved_folder(planned_.back());
    require_folder_takes_files(folder_of(resolved_target(path)), what + " '" + path + "'");
  } catch (...) {
    planned_.pop_back();
    throw;
  }
}

void OutputFiles::plan_folder(const std::string& folder, const std::string& what) {
  if (folder.empty()) throw Error(what + ": empty path");
  std::error_code error;
  const auto status = fs::status(folder, error);
  if (fs::exists(status) && !fs::is_directory(status)) throw Error(what + " '" + folder + "' is a file, not a folder");
  for (const auto* files : {&planned_, &pending_}) {
    for (const auto& file : *files) {
      if (same_file(folder, file.path)) throw Error(what + " '" + folder + "' is also the " + file.what);
    }
  }
  folders_.push_back({folder, what, {}, false});
  for (const auto* files : {&planned_, &pending_}) {
    for (const auto& file : *files) check_not_in_reserved_folder(file);
  }
  // A folder still to be made is made in its nearest existing parent.
  fs::path existing = folder;
  while (!fs::exists(existing, error) && existing.has_parent_path() && existing.parent_path() != existing)
    existing = existing.parent_path();
  require_folder_takes_files(fs::exists(existing, error) ? existing : fs::path("."), what + " '" + folder + "'");
}

void OutputFiles::check_not_in_reserved_folder(const Pending& file) const {
  const fs::path folder = folder_of(resolved_target(file.path));
  for (const auto& reserved : folders_) {
    if (same_file(folder.string(), reserved.path)) {
      throw Error(file.what + " '" + file.path + "' is inside the " + reserved.what + " '" + reserved.path +
                  "', whose files the run names: give it a folder of its own");
    }
  }
}

void OutputFiles::check_target(const Pending& file) const {
  std::error_code error;
  if (file.path.empty()) throw Error(file.what + ": empty path");
  const fs::path target = resolved_target(file.path);
  for (const auto& input : inputs_) {
    if (!input.empty() && (same_file(file.path, input) || same_file(target.string(), input))) {
      throw Error(file.what + " '" + file.path + "' is the input '" + input + "'; refusing to overwrite it");
    }
  }
  for (const auto* others : {&planned_, &pending_}) {
    for (const auto& other : *others) {
      // A queued output's own plan is not another output.
      const bool itself = &other == &file || (other.path == file.path && other.what == file.what);
      if (!itself && same_file(target.string(), resolved_target(other.path).string())) {
        throw Error(file.what + " '" + file.path + "' is also the " + other.what + " '" + other.path +
                    "'; each output needs its own file");
      }
    }
  }
  const auto status = fs::status(target, error);
  if (fs::is_directory(status)) throw Error(file.what + " '" + file.path + "' is a folder");
  if (fs::exists(status) && !fs::is_regular_file(status)) {
    throw Error(file.what + " '" + file.path +
                "' is not a regular file (a device, pipe or socket); refusing to replace it");
  }
  const fs::path folder = folder_of(target);
  if (!file.create_folder && !fs::is_directory(folder, error)) {
    throw Error(file.what + " folder '" + folder.string() + "' does not exist");
  }
}

void OutputFiles::add(const std::string& path, const std::string& what, std::vector<unsigned char> bytes,
                      bool create_folder) {
  pending_.push_back({path, what, std::move(bytes), create_folder});
  try {
    check_target(pending_.back());
  } catch (...) {
    pending_.pop_back();
    throw;
  }
}

void OutputFiles::commit() {
  // The signal handlers undo the one commit in progress (commit_entries): a batch's threads commit in turn.
  static std::mutex one_commit_at_a_time;
  const std::lock_guard<std::mutex> lock(one_commit_at_a_time);
  for (const auto& file : pending_) check_target(file);
  std::random_device entropy;
  const auto beside = [&](const fs::path& target, const char* kind) {
    return (folder_of(target) /
            (std::string(".pastel-") + kind + "-" + std::to_string(entropy()) + "-" + target.filename().string()))
        .string();
  };
  commit_entries = std::vector<CommitEntry>(pending_.size());
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    auto& entry = commit_entries[i];
    entry.target = resolved_target(pending_[i].path).string();
    entry.temporary = beside(entry.target, "new");
    entry.backup = beside(entry.target, "old");
  }
  std::error_code error;
  // The folders to make (stage dumps), every missing level, parents first.
  commit_folders.clear();
  commit_folders_made = 0;
  for (std::size_t i = 0; i < pending_.size(); ++i) {
    if (!pending_[i].create_folder) continue;
    std::vector<std::string> missing;
    for (fs::path level = fs::absolute(folder_of(commit_entries[i].target), error).lexically_normal();
         !level.empty() && level != level.root_path() && !fs::exists(level, error); level = level.parent_path()) {
      missing.push_back(level.string());
    }
    for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
      if (std::find(commit_folders.begin(), commit_folders.end(), *it) == commit_folders.end()) {
        commit_folders.push_back(*it);
      }
    }
  }
  commit_finished = 0;
  const SignalGuard guard;
  try {
    for (const auto& folder : commit_folders) {
      if (!fs::create_directory(folder, error) || error) throw Error("cannot create folder '" + folder + "'");
      commit_folders_made = commit_folders_made + 1;
    }
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      const auto& file = pending_[i];
      auto& entry = commit_entries[i];
      const fs::path folder = folder_of(entry.target);
      if (!fs::is_directory(folder, error)) throw Error(file.what + ": '" + folder.string() + "' is not a folder");
      try {
        entry.written = 1;
        write_flushed(entry.temporary, file.bytes);
      } catch (const Error& reason) {
        throw Error("could not write " + file.what + " '" + file.path + "': " + reason.what());
      }
      // A file about to be replaced keeps a second name until the commit is over, so a failure restores it.
      if (fs::exists(entry.target, error)) {
        entry.backed_up = 1;
        fs::create_hard_link(entry.target, entry.backup, error);
        if (error) fs::copy_file(entry.target, entry.backup, error);
        if (error)
          throw Error("could not keep the old " + file.what + " '" + file.path + "' until the new one is in place");
      }
    }
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      auto& entry = commit_entries[i];
      entry.renaming = 1;
      fs::rename(entry.temporary, entry.target, error);
      if (error) throw Error("could not move the finished " + pending_[i].what + " into '" + pending_[i].path + "'");
    }
    commit_finished = 1;
  } catch (...) {
    undo_commit();
    commit_entries.clear();
    commit_folders_made = 0;
    throw;
  }
  for (const auto& entry : commit_entries) {
    if (entry.backed_up) fs::remove(entry.backup, error);
  }
  commit_entries.clear();
  pending_.clear();
}

}  // namespace pastel
