#include "apps/output_files.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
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

void write_flushed(const fs::path& path, const std::vector<unsigned char>& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw Error("could not create '" + path.string() + "'");
  std::size_t done = 0;
  while (done < bytes.size()) {
    const auto written = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (written <= 0) break;
    done += static_cast<std::size_t>(written);
  }
  const bool flushed = done == bytes.size() && ::fsync(fd) == 0;
  if (::close(fd) != 0 || !flushed) throw Error("could not write '" + path.string() + "'");
}

}  // namespace

OutputFiles::OutputFiles(std::vector<std::string> inputs) : inputs_(std::move(inputs)) {}

void OutputFiles::check(const std::string& path, const std::string& what) const {
  check_target({path, what, {}, false});
}

void OutputFiles::check_target(const Pending& file) const {
  std::error_code error;
  const fs::path target(file.path);
  if (file.path.empty()) throw Error(file.what + ": empty path");
  for (const auto& input : inputs_) {
    if (!input.empty() && same_file(target, input)) {
      throw Error(file.what + " '" + file.path + "' is the input '" + input + "'; refusing to overwrite it");
    }
  }
  for (const auto& other : pending_) {
    if (&other != &file && same_file(target, other.path)) {
      throw Error(file.what + " '" + file.path + "' is also the " + other.what + " '" + other.path +
                  "'; each output needs its own file");
    }
  }
  if (fs::is_directory(target, error)) throw Error(file.what + " '" + file.path + "' is a folder");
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
  for (const auto& file : pending_) check_target(file);
  std::vector<fs::path> created_folders, temporaries;
  std::error_code error;
  const auto roll_back = [&] {
    for (const auto& temporary : temporaries) fs::remove(temporary, error);
    for (auto it = created_folders.rbegin(); it != created_folders.rend(); ++it) fs::remove(*it, error);
  };
  std::random_device entropy;
  try {
    for (const auto& file : pending_) {
      const fs::path target(file.path);
      const fs::path folder = folder_of(target);
      if (file.create_folder && !fs::exists(folder, error)) {
        // Remember each level made, so a failed run removes exactly what it created.
        std::vector<fs::path> missing;
        for (fs::path level = fs::absolute(folder, error); !level.empty() && !fs::exists(level, error);
             level = level.parent_path()) {
          missing.push_back(level);
        }
        if (!fs::create_directories(folder, error) || error) {
          throw Error(file.what + ": cannot create folder '" + folder.string() + "'");
        }
        created_folders.insert(created_folders.end(), missing.rbegin(), missing.rend());
      }
      if (!fs::is_directory(folder, error)) throw Error(file.what + ": '" + folder.string() + "' is not a folder");
      const fs::path temporary = folder / (".pastel-" + std::to_string(entropy()) + "-" + target.filename().string());
      temporaries.push_back(temporary);
      try {
        write_flushed(temporary, file.bytes);
      } catch (const Error&) {
        throw Error("could not write " + file.what + " '" + file.path + "'");
      }
    }
    for (std::size_t i = 0; i < pending_.size(); ++i) {
      fs::rename(temporaries[i], pending_[i].path, error);
      if (error) throw Error("could not move the finished " + pending_[i].what + " into '" + pending_[i].path + "'");
    }
  } catch (...) {
    roll_back();
    throw;
  }
  pending_.clear();
}

}  // namespace pastel
