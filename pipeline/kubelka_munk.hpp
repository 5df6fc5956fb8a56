#pragma once
#include <cmath>

#include "pipeline/rng.hpp"

namespace pastel::km {
inline float native_exp2(float x) { return std::exp2(x); }
inline float native_log2(float x) { return std::log2(x); }
using std::exp;
using std::fabs;
using std::fmax;
using std::fmin;
using std::log;
using std::pow;
using std::sqrt;
#include "kernels/kubelka_munk.h"
}  // namespace pastel::km
