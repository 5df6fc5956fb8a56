#include "apps/program_helper.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <regex>
#include <thread>

#include "host/error.hpp"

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

ProgramHelper::ProgramHelper(Runtime& runtime, const std::vector<ProgramKey>& needed) {
  const char* wanted = std::getenv("PASTEL_BUILD_HELPER");
  if ((wanted && std::string(wanted) == "off") || std::thread::hardware_concurrency() < 2 || !BinaryCache().enabled()) {
    return;
  }
  // Files built as one program are one entry, where the first of them is needed.
  std::vector<ProgramKey> programs;
  for (const auto& program : needed) add_programs(programs, {program_holding(program)});
  std::vector<std::string> missing;
  for (const auto& program : programs) {
    if (runtime.programs().missing(program)) missing.push_back(program.file + kSeparator + program.options);
  }
  if (missing.size() < 2) return;
  const std::string index = device_index(runtime.device());
  if (index.empty()) return;
  std::vector<std::string> words{"pastel", "build-programs", "--device", index, "--"};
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
  if (posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, argv.data(), environ) == 0) pid_ = pid;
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

int build_programs_command(const std::string& device_spec, const std::vector<std::string>& programs) {
  // The options a stage builds with are -D words; nothing else reaches the driver (PoCL crashed on a bare -D).
  static const std::regex kDefines(R"(^( *-D[A-Za-z_][A-Za-z0-9_]*(=[A-Za-z0-9_.]+)?)* *$)");
  std::vector<ProgramKey> keys;
  for (const auto& program : programs) {
    const auto separator = program.find(kSeparator);
    if (separator == std::string::npos) throw Error("build-programs takes FILE|OPTIONS, not '" + program + "'");
    keys.push_back({program.substr(0, separator), program.substr(separator + 1)});
    if (!std::regex_match(keys.back().options, kDefines)) {
      throw Error("build-programs: options are -DNAME or -DNAME=VALUE words, not '" + keys.back().options + "'");
    }
  }
  Runtime runtime(device_spec);
  for (const auto& key : keys) runtime.programs().build_unless_claimed(key);
  return 0;
}

}  // namespace pastel
