#include "api/program_helper.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "host/error.hpp"
#include "pastel/version.hpp"

extern char** environ;

namespace pastel {

namespace {

// FILE|OPTIONS: no kernel file name or -D option holds a '|'.
constexpr char kSeparator = '|';
constexpr std::chrono::seconds kLongestExitWait{10};

std::string device_index(const boost::compute::device& device) {
  for (const auto& entry : list_devices()) {
    if (entry.device.id() == device.id()) return std::to_string(entry.index);
  }
  return {};
}

}  // namespace

ProgramHelper::ProgramHelper(Runtime& runtime, const std::vector<ProgramKey>& needed, const std::string& tool) {
  const char* wanted = std::getenv("PASTEL_BUILD_HELPER");
  if ((wanted && std::string(wanted) == "off") || tool.empty() || std::thread::hardware_concurrency() < 2 ||
      !BinaryCache().enabled()) {
    return;
  }
  // Files built as one program are one entry, where the first of them is needed.
  std::vector<ProgramKey> programs;
  for (const auto& program : needed) add_programs(programs, {program_holding(program)});
  std::vector<std::string> missing;
  for (const auto& program : programs) {
    if (runtime.programs().missing(program)) missing.push_back(program_word(program));
  }
  if (missing.size() < 2) return;
  const std::string index = device_index(runtime.device());
  if (index.empty()) return;
  // A tool of another version would compile other sources: it exits at once (--for-version).
  std::vector<std::string> words{"pastel", "build-programs", "--for-version", PASTEL_VERSION_STRING, "--device", index,
                                 "--"};
  words.insert(words.end(), missing.rbegin(), missing.rend());
  std::vector<char*> argv;
  for (auto& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  if (posix_spawn_file_actions_init(&actions) != 0) return;
  for (const int descriptor : {STDIN_FILENO, STDOUT_FILENO, STDERR_FILENO}) {
    posix_spawn_file_actions_addopen(&actions, descriptor, "/dev/null",
                                     descriptor == STDIN_FILENO ? O_RDONLY : O_WRONLY, 0);
  }
  pid_t pid = -1;
  if (posix_spawn(&pid, tool.c_str(), &actions, nullptr, argv.data(), environ) == 0) pid_ = pid;
  posix_spawn_file_actions_destroy(&actions);
}

ProgramHelper::~ProgramHelper() {
  if (pid_ < 0) return;
  // By now the render has every program it needs, so the helper has none left to compile: one that has not
  // exited soon after is stopped or stuck, and is ended rather than waited for.
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  while (::waitpid(pid_, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() - start > kLongestExitWait) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, &status, 0);
      return;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::string installed_helper_tool() {
  std::vector<std::filesystem::path> candidates;
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&installed_helper_tool), &info) != 0 && info.dli_fname != nullptr) {
    candidates.push_back(std::filesystem::path(info.dli_fname).parent_path() / PASTEL_LIB_TO_BIN / "pastel");
  }
  candidates.push_back(std::filesystem::path(PASTEL_BUILD_DIR) / "pastel");
  for (const auto& candidate : candidates) {
    std::error_code error;
    if (std::filesystem::is_regular_file(candidate, error) && ::access(candidate.c_str(), X_OK) == 0)
      return candidate.lexically_normal().string();
  }
  return {};
}

std::string program_word(const ProgramKey& program) { return program.file + kSeparator + program.options; }

ProgramKey parse_program_word(const std::string& word) {
  const auto separator = word.find(kSeparator);
  if (separator == std::string::npos) throw Error("build-programs takes FILE|OPTIONS, not '" + word + "'");
  return {word.substr(0, separator), word.substr(separator + 1)};
}

}  // namespace pastel
