// Smooth (C1) replacements for kinks, so laws stay differentiable where physics is
// smooth enough and IDA needs no event.
#pragma once

#include "framework/dual.hpp"

namespace hpsim {

// 0 for x <= 0, x^2 / (2w) for 0 < x < w, x - w/2 for x >= w: max(x, 0) with the corner
// rounded over the width w. Exactly zero below 0 and of slope exactly 1 above w.
template <class S>
S smooth_ramp(const S& x, double width) {
  if (x <= 0.0) return S(0.0);
  if (x >= width) return x - 0.5 * width;
  return x * x / (2.0 * width);
}

// The slope of smooth_ramp: 0 below 0, x / w up to w, 1 above.
template <class S>
S smooth_ramp_slope(const S& x, double width) {
  if (x <= 0.0) return S(0.0);
  if (x >= width) return S(1.0);
  return x / width;
}

// Clamps x to [0, 1] with both corners rounded over `width`: exactly 0 for x <= 0 and
// exactly 1 for x >= 1 + width.
template <class S>
S smooth_unit_clamp(const S& x, double width) {
  return smooth_ramp(x, width) - smooth_ramp(x - 1.0, width);
}

// Clamps x to [-1, 1]: x itself for |x| <= 1 - width/2, exactly +-1 for |x| >= 1 + width/2,
// the corners rounded in between.
template <class S>
S smooth_symmetric_clamp(const S& x, double width) {
  return x - smooth_ramp(x - 1.0 + 0.5 * width, width) + smooth_ramp(-x - 1.0 + 0.5 * width, width);
}

}  // namespace hpsim
