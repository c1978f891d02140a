// Smooth (C1) replacements for kinks, so laws stay differentiable where physics is
// smooth enough and IDA needs no event.
#pragma once

#include "framework/core/dual.hpp"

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

// max(x, 0) with its corner rounded inside the positive side only: exactly 0 for x <= 0,
// x^2 (2w - x) / w^2 for 0 < x < w, exactly x for x >= w. Unlike smooth_ramp it keeps
// the line x itself beyond the corner (not x - w/2), so a law "0 below a threshold, linear
// above it" stays exact outside [0, w]. C1 and monotone; its slope peaks at 4/3 at
// x = 2w/3 (an average slope of 1 over [0, w] from a slope of 0 needs more than 1).
template <class S>
S smooth_onset(const S& x, double width) {
  if (x <= 0.0) return S(0.0);
  if (x >= width) return x;
  return x * x * (2.0 * width - x) / (width * width);
}

// The slope of smooth_onset: 0 below 0, x (4w - 3x) / w^2 up to w, 1 above.
template <class S>
S smooth_onset_slope(const S& x, double width) {
  if (x <= 0.0) return S(0.0);
  if (x >= width) return S(1.0);
  return x * (4.0 * width - 3.0 * x) / (width * width);
}

// Clamps x to [0, 1] with both corners rounded inside [0, 1] over `width` (at most 1/2):
// exactly 0 for x <= 0, exactly 1 for x >= 1, and x itself on [width, 1 - width].
// Monotone and C1.
template <class S>
S smooth_unit_clamp(const S& x, double width) {
  return 1.0 - smooth_onset(1.0 - smooth_onset(x, width), width);
}

// Clamps x to [-1, 1]: x itself for |x| <= 1 - width/2, exactly +-1 for |x| >= 1 + width/2,
// the corners rounded in between.
template <class S>
S smooth_symmetric_clamp(const S& x, double width) {
  return x - smooth_ramp(x - 1.0 + 0.5 * width, width) + smooth_ramp(-x - 1.0 + 0.5 * width, width);
}

}  // namespace hpsim
