#pragma once
#include <cstddef>

namespace pastel {

// The memory this machine can give a run now: MemAvailable of /proc/meminfo (what the kernel can hand out
// without swapping), else the physical memory. 0 when neither can be read.
std::size_t available_memory();

}  // namespace pastel
