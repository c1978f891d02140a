// ISO 2631-1 frequency weightings (Wk vertical, Wd horizontal) and the metrics of a
// sampled signal that studies report.
//
// The weightings are those of ISO 2631-1:1997 Annex A (their mathematical definition):
// W(s) = Hh(s) Hl(s) Ht(s) Hs(s):
//   Hh = s^2 / (s^2 + w1 s / Q1 + w1^2)                    high pass, f1 = 0.4 Hz
//   Hl = w2^2 / (s^2 + w2 s / Q2 + w2^2)                   low pass, f2 = 100 Hz
//   Ht = (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)           acceleration-velocity transition
//   Hs = (s^2 + w5 s/Q5 + w5^2) / (s^2 + w6 s/Q6 + w6^2)   upward step (Wk only)
//   Q1 = Q2 = 1/sqrt(2); Wk: f3 = f4 = 12.5 Hz, Q4 = 0.63, f5 = 2.37 Hz, Q5 = 0.91,
//   f6 = 3.35 Hz, Q6 = 0.91; Wd: f3 = f4 = 2 Hz, Q4 = 0.63, no step.
//
// The weighting is applied in the frequency domain: the signal, padded with zeros, is
// transformed, each frequency below the Nyquist frequency fN = 1 / (2 dt) is multiplied by
// W(j 2 pi f), and the product transformed back. That is the analog weighting of the
// samples' content, exactly, at any dt, the band-limiting low pass at 100 Hz included
// (above fN there is nothing for it to remove); a recursive discretization such as the
// bilinear transform has no response at fN and falls short of W well below it (17 % at
// fN / 2 for 10 ms samples), and cannot place the 100 Hz pole at all once fN < 100 Hz.
//
// Sampling rule. Samples dt apart hold nothing above fN, and content above fN aliases into
// the band below it, so the weighted value is right only if the band the weighting counts
// lies below fN. ISO 2631-1 weights 0.5-80 Hz; above 50 Hz Wk has fallen to a quarter of
// its plateau (0.246 at 50 Hz in the standard's
// table of weighting factors) and Wd to 4 % or less. fN >= 50 Hz is required,
// i.e. dt <= 10 ms, for both (a coarser dt is refused with std::invalid_argument naming dt,
// fN and the band). Measured: the weighted RMS and VDV of the quarter-car body accelerations
// (linear and hydraulic damper, random-step road) at 2-10 ms are within 0.5 % of their 1 ms
// values, of a sum of sines in 0.5-20 Hz within 0.01 %; at 20 ms the quarter car's aliased
// wheel-hop and road content already moves Wk by 1-4 %, which is why it is refused.
#pragma once

#include <complex>
#include <string>
#include <vector>

namespace hpsim {

enum class Weighting { kWk, kWd };

// The analog weighting's gain |W(j 2 pi f)|.
double weighting_gain(Weighting weighting, double frequency);
// Throws std::invalid_argument unless samples `dt` apart can carry `weighting` (the rule
// above), saying why and which interval would do.
void check_weighting_interval(Weighting weighting, double dt);
// The weighted signal, for samples `dt` apart; check_weighting_interval first.
std::vector<double> apply_weighting(Weighting weighting, const std::vector<double>& signal,
                                    double dt);

// Vibration dose value (integral a^4 dt)^(1/4) of samples `dt` apart.
double vibration_dose_value(const std::vector<double>& signal, double dt);

}  // namespace hpsim
