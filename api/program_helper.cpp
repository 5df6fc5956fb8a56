#include "api/program_helper.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <sched.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <mutex>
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

// The cores this process may run on (taskset, a container's cpuset), not the machine's.
int usable_cores() {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (::sched_getaffinity(0, sizeof(allowed), &allowed) != 0)
    return static_cast<int>(std::thread::hardware_concurrency());
  return CPU_COUNT(&allowed);
}

// How build-programs names a program: FILE|OPTIONS, and back.
std::string program_word(const ProgramKey& program) { return program.file + kSeparator + program.options; }

ProgramKey parse_program_word(const std::string& word) {
  const auto separator = word.find(kSeparator);
  if (separator == std::string::npos) throw Error("build-programs takes FILE|OPTIONS, not '" + word + "'");
  return {word.substr(0, separator), word.substr(separator + 1)};
}

}  // namespace

ProgramHelper::ProgramHelper(Runtime& runtime, const std::vector<ProgramKey>& needed,
                             const std::vector<std::string>& command) {
  const char* wanted = std::getenv("PASTEL_BUILD_HELPER");
  if ((wanted && std::string(wanted) == "off") || command.empty() || usable_cores() < 2 || !BinaryCache().enabled()) {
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
  // A helper of another version would compile other sources: it exits at once (--for-version).
  std::vector<std::string> words = command;
  words.insert(words.end(), {"--for-version", PASTEL_VERSION_STRING, "--device", index, "--"});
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
  if (posix_spawn(&pid, command.front().c_str(), &actions, nullptr, argv.data(), environ) == 0) pid_ = pid;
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

namespace {

std::mutex helper_command_mutex;
std::vector<std::string> helper_command_set;

std::string installed_tool() {
  std::vector<std::filesystem::path> candidates;
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&installed_tool), &info) != 0 && info.dli_fname != nullptr) {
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

}  // namespace

std::vector<std::string> library_helper_command() {
  {
    const std::lock_guard<std::mutex> lock(helper_command_mutex);
    if (!helper_command_set.empty()) return helper_command_set;
  }
  const std::string tool = installed_tool();
  if (tool.empty()) return {};
  return {tool, "build-programs"};
}

void set_library_helper_command(std::vector<std::string> command) {
  const std::lock_guard<std::mutex> lock(helper_command_mutex);
  helper_command_set = std::move(command);
}

namespace {

// Whether `options` are -DNAME or -DNAME=VALUE words, as every stage builds with (PoCL crashed on a bare -D).
// A loop, not std::regex, whose matcher recursed out of its stack on options of 40 KB.
bool only_defines(const std::string& options) {
  const auto name_start = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; };
  const auto name_char = [&](char c) { return name_start(c) || std::isdigit(static_cast<unsigned char>(c)); };
  std::size_t i = 0;
  while (i < options.size()) {
    if (options[i] == ' ') {
      ++i;
      continue;
    }
    if (options.compare(i, 2, "-D") != 0 || i + 2 >= options.size() || !name_start(options[i + 2])) return false;
    for (i += 3; i < options.size() && name_char(options[i]); ++i) {
    }
    if (i < options.size() && options[i] == '=') {
      const std::size_t value = ++i;
      for (; i < options.size() && (name_char(options[i]) || options[i] == '.'); ++i) {
      }
      if (i == value) return false;
    }
    if (i < options.size() && options[i] != ' ') return false;
  }
  return true;
}

}  // namespace

int build_programs_command(const std::string& for_version, const std::string& device_spec,
                           const std::vector<std::string>& programs) {
  if (for_version != PASTEL_VERSION_STRING) return 0;
  if (device_spec.find('\0') != std::string::npos) throw Error("build-programs: the device holds a NUL character");
  std::vector<ProgramKey> keys;
  for (const auto& program : programs) {
    if (program.find('\0') != std::string::npos) throw Error("build-programs: a program holds a NUL character");
    keys.push_back(parse_program_word(program));
    if (!only_defines(keys.back().options)) {
      throw Error("build-programs: options are -DNAME or -DNAME=VALUE words, not '" + keys.back().options + "'");
    }
  }
  Runtime runtime(device_spec);
  for (const auto& key : keys) runtime.programs().build_unless_claimed(key);
  return 0;
}

}  // namespace pastel
