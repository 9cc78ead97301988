// Floats that bound a double from one side: the conservative conversions
// the single-precision tree bounds and the swept-fan filter are built on.
#pragma once

#include <cmath>

namespace coverwalk {

// A float >= x (FloatAtLeast) or <= x (FloatAtMost), for finite x within
// float range: x is moved outwards by 2^-20 of itself (plus the smallest
// normal float, for x near 0) before the conversion, which rounds by at
// most 2^-24 of it. No libm call: cheap enough for per-query constants.
inline float FloatAtLeast(double x) {
  return static_cast<float>(x + std::abs(x) * 0x1.0p-20 + 0x1.0p-126);
}
inline float FloatAtMost(double x) {
  return static_cast<float>(x - std::abs(x) * 0x1.0p-20 - 0x1.0p-126);
}

}  // namespace coverwalk
