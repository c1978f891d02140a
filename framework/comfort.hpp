// ISO 2631-1 frequency weightings (Wk vertical, Wd horizontal) and the metrics of a
// sampled signal that studies report.
//
// W(s) = Hh(s) Hl(s) Ht(s) Hs(s):
//   Hh = s^2 / (s^2 + w1 s / Q1 + w1^2)                    high pass, f1 = 0.4 Hz
//   Hl = w2^2 / (s^2 + w2 s / Q2 + w2^2)                   low pass, f2 = 100 Hz
//   Ht = (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)           acceleration-velocity transition
//   Hs = (s^2 + w5 s/Q5 + w5^2) / (s^2 + w6 s/Q6 + w6^2)   upward step (Wk only)
//   Q1 = Q2 = 1/sqrt(2); Wk: f3 = f4 = 12.5 Hz, Q4 = 0.63, f5 = 2.37 Hz, Q5 = 0.91,
//   f6 = 3.35 Hz, Q6 = 0.91; Wd: f3 = f4 = 2 Hz, Q4 = 0.63, no step.
// Each factor is discretized by the bilinear transform, pre-warped at its own frequency.
#pragma once

#include <complex>
#include <string>
#include <vector>

namespace hpsim {

enum class Weighting { kWk, kWd };

// The analog weighting's gain |W(j 2 pi f)|.
double weighting_gain(Weighting weighting, double frequency);
// The weighted signal, for samples `dt` apart.
std::vector<double> apply_weighting(Weighting weighting, const std::vector<double>& signal,
                                    double dt);

// Vibration dose value (integral a^4 dt)^(1/4) of samples `dt` apart.
double vibration_dose_value(const std::vector<double>& signal, double dt);

}  // namespace hpsim
