#pragma once
#include <string>

#include "pipeline/graph.hpp"

namespace pastel {

// Writes every retained buffer that has a picture (View other than None) into `folder`, named after it:
// labels as 16-bit ids, flow fields as hue = doubled angle, layers as <name>-<i>-density / -color.
void dump_stages(Runtime& runtime, const Executor& executor, const std::string& folder);

}  // namespace pastel
