#include "apps/program_helper.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <thread>

#include "host/error.hpp"

extern char** environ;

namespace pastel {

namespace {

// FILE|OPTIONS: no kernel file name or -D option holds a '|'.
constexpr char kSeparator = '|';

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
  int status = 0;
  while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
  }
}

int build_programs_command(const std::string& device_spec, const std::vector<std::string>& programs) {
  Runtime runtime(device_spec);
  for (const auto& program : programs) {
    const auto separator = program.find(kSeparator);
    if (separator == std::string::npos) throw Error("build-programs takes FILE|OPTIONS, not '" + program + "'");
    runtime.programs().build_unless_claimed({program.substr(0, separator), program.substr(separator + 1)});
  }
  return 0;
}

}  // namespace pastel
