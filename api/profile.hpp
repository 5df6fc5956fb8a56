#pragma once
#include <string>

#include "pipeline/graph.hpp"
#include "pipeline/placement.hpp"

namespace pastel {

// A render's stage times, and its timeline as Chrome trace events ("traceEvents": chrome://tracing and
// Perfetto open the document as it is), one lane for the host and one per device of `placement`; and how many
// programs the process has compiled and loaded from the disk cache so far ("programs").
std::string profile_json(const Placement& placement, const RunReport& report);

}  // namespace pastel
