#pragma once
#include <cmath>

#include "pipeline/rng.hpp"

namespace pastel::km {
using std::exp;
using std::fabs;
using std::fmax;
using std::fmin;
using std::log;
using std::pow;
using std::sqrt;
#include "kernels/kubelka_munk.h"
}  // namespace pastel::km
