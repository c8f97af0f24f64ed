#pragma once
// Rounding a double bound to float in the safe direction (internal): lower bounds stored as float must not
// grow, margins subtracted from them must not shrink. +inf stays +inf.

#include <cmath>
#include <limits>

namespace g2t::runtime::detail {

/// The largest float <= v.
inline float floatDown(double v) {
  const float f = static_cast<float>(v);
  return static_cast<double>(f) > v ? std::nextafter(f, -std::numeric_limits<float>::infinity()) : f;
}

/// The smallest float >= v.
inline float floatUp(double v) {
  const float f = static_cast<float>(v);
  return static_cast<double>(f) < v ? std::nextafter(f, std::numeric_limits<float>::infinity()) : f;
}

}  // namespace g2t::runtime::detail
