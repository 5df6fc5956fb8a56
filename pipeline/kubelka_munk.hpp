#pragma once
#include <cmath>
#include <cstring>

#include "pipeline/rng.hpp"

namespace pastel::km {
inline float native_exp2(float x) { return std::exp2(x); }
inline float native_log2(float x) { return std::log2(x); }
inline int as_int(float x) {
  int bits;
  std::memcpy(&bits, &x, sizeof bits);
  return bits;
}
inline float as_float(int bits) {
  float x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}
using std::exp;
using std::fabs;
using std::fmax;
using std::fmin;
using std::log;
using std::pow;
using std::sqrt;
#include "kernels/duotone_error.h"
#include "kernels/kubelka_munk.h"
}  // namespace pastel::km
