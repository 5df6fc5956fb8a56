#pragma once
#include <cstdint>

namespace pastel::rng {
using uint = std::uint32_t;
#include "kernels/rng.h"
}  // namespace pastel::rng
