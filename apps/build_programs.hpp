#pragma once
#include <string>
#include <vector>

namespace pastel {

// `pastel build-programs --for-version V --device N FILE|OPTIONS...` (not in the help: a cold render starts
// it, api/program_helper.hpp): builds the programs in the order given into the disk cache, skipping those
// already there or claimed by another process. Prints nothing; the render compiles whatever the helper did
// not. A library of another version than this tool's (V) asked for other sources: it builds nothing.
int build_programs_command(const std::string& for_version, const std::string& device_spec,
                           const std::vector<std::string>& programs);

}  // namespace pastel
