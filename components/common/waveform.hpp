// Time functions shared by signal sources and prescribed motions: sine, step, table.
#pragma once

#include <string>
#include <vector>

#include "framework/core/component.hpp"

namespace hpsim {

class Waveform {
 public:
  enum class Kind { kSine, kStep, kTable };

  // Declares and reads the parameters of `kind`, values in `unit`. A step with
  // `smooth_step` gets a rise_time parameter (> 0) and a half-cosine rise, so its
  // rate stays finite.
  Waveform(Builder& builder, Kind kind, const std::string& unit, bool smooth_step);

  double value(double t) const;
  double rate(double t) const;
  // The first time after `t` where the value or rate jumps (step edges, table points).
  double next_discontinuity(double t) const;

 private:
  Kind kind_;
  double amplitude_ = 0.0, frequency_ = 0.0, phase_ = 0.0, offset_ = 0.0;
  double initial_ = 0.0, height_ = 0.0, step_time_ = 0.0, rise_time_ = 0.0;
  std::vector<double> times_, values_;
};

}  // namespace hpsim
