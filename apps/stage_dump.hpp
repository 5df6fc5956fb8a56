#pragma once
#include <string>

#include "apps/output_files.hpp"
#include "pipeline/graph.hpp"

namespace pastel {

// Queues every retained buffer that has a picture (View other than None) as a PNG in `folder`, named after
// it: labels as 16-bit ids, flow fields as hue = doubled angle, layers as <name>-<i>-density / -color. The
// folder is made when the outputs are committed.
void dump_stages(Executor& executor, const std::string& folder, OutputFiles& outputs);

}  // namespace pastel
