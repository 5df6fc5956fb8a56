#include "apps/build_programs.hpp"

#include <regex>

#include "api/program_helper.hpp"
#include "host/error.hpp"
#include "pastel/version.hpp"

namespace pastel {

int build_programs_command(const std::string& for_version, const std::string& device_spec,
                           const std::vector<std::string>& programs) {
  if (for_version != PASTEL_VERSION_STRING) return 0;
  // The options a stage builds with are -D words; nothing else reaches the driver (PoCL crashed on a bare -D).
  static const std::regex kDefines(R"(^( *-D[A-Za-z_][A-Za-z0-9_]*(=[A-Za-z0-9_.]+)?)* *$)");
  std::vector<ProgramKey> keys;
  for (const auto& program : programs) {
    keys.push_back(parse_program_word(program));
    if (!std::regex_match(keys.back().options, kDefines)) {
      throw Error("build-programs: options are -DNAME or -DNAME=VALUE words, not '" + keys.back().options + "'");
    }
  }
  Runtime runtime(device_spec);
  for (const auto& key : keys) runtime.programs().build_unless_claimed(key);
  return 0;
}

}  // namespace pastel
