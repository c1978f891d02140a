#include "components/common/waveform.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hpsim {

Waveform::Waveform(Builder& builder, Kind kind, const std::string& unit, bool smooth_step)
    : kind_(kind) {
  if (kind != Kind::kSine) builder.time_events();
  switch (kind) {
    case Kind::kSine:
      amplitude_ = builder.real("amplitude", unit, std::nullopt, Bounds::any(), "amplitude");
      frequency_ =
          builder.real("frequency", "Hz", std::nullopt, Bounds::non_negative(), "frequency");
      phase_ = builder.real("phase", "rad", 0.0, Bounds::any(), "phase at t = 0");
      offset_ = builder.real("offset", unit, 0.0, Bounds::any(), "value added to the sine");
      break;
    case Kind::kStep:
      initial_ = builder.real("initial", unit, 0.0, Bounds::any(), "value before the step");
      height_ = builder.real("height", unit, std::nullopt, Bounds::any(), "size of the step");
      step_time_ = builder.real("time", "s", 0.0, Bounds::any(), "time of the step");
      if (smooth_step) {
        rise_time_ = builder.real("rise_time", "s", std::nullopt, Bounds::positive(),
                                  "duration of the half-cosine rise");
      }
      break;
    case Kind::kTable:
      times_ = builder.real_list("times", "s", std::nullopt, Bounds::any(),
                                 "breakpoint times, increasing");
      values_ = builder.real_list("values", unit, std::nullopt, Bounds::any(),
                                  "values at the breakpoints (linear in between, held outside)");
      builder.require(!times_.empty() && times_.size() == values_.size(), "values",
                      "'times' and 'values' must be non-empty and of equal length");
      builder.require(std::is_sorted(times_.begin(), times_.end()) &&
                          std::adjacent_find(times_.begin(), times_.end()) == times_.end(),
                      "times", "breakpoint times must be strictly increasing");
      break;
  }
}

double Waveform::value(double t) const {
  switch (kind_) {
    case Kind::kSine:
      return offset_ + amplitude_ * std::sin(2.0 * std::numbers::pi * frequency_ * t + phase_);
    case Kind::kStep: {
      if (t < step_time_) return initial_;
      if (rise_time_ <= 0.0 || t >= step_time_ + rise_time_) return initial_ + height_;
      const double s = (t - step_time_) / rise_time_;
      return initial_ + height_ * 0.5 * (1.0 - std::cos(std::numbers::pi * s));
    }
    case Kind::kTable: {
      if (t <= times_.front()) return values_.front();
      if (t >= times_.back()) return values_.back();
      const auto upper = std::upper_bound(times_.begin(), times_.end(), t);
      const std::size_t i = static_cast<std::size_t>(upper - times_.begin());
      const double w = (t - times_[i - 1]) / (times_[i] - times_[i - 1]);
      return values_[i - 1] + w * (values_[i] - values_[i - 1]);
    }
  }
  return 0.0;
}

double Waveform::rate(double t) const {
  switch (kind_) {
    case Kind::kSine: {
      const double omega = 2.0 * std::numbers::pi * frequency_;
      return amplitude_ * omega * std::cos(omega * t + phase_);
    }
    case Kind::kStep: {
      if (rise_time_ <= 0.0 || t < step_time_ || t >= step_time_ + rise_time_) return 0.0;
      const double s = (t - step_time_) / rise_time_;
      return height_ * 0.5 * std::numbers::pi / rise_time_ * std::sin(std::numbers::pi * s);
    }
    case Kind::kTable: {
      if (t < times_.front() || t >= times_.back()) return 0.0;
      const auto upper = std::upper_bound(times_.begin(), times_.end(), t);
      const std::size_t i = static_cast<std::size_t>(upper - times_.begin());
      return (values_[i] - values_[i - 1]) / (times_[i] - times_[i - 1]);
    }
  }
  return 0.0;
}

double Waveform::next_discontinuity(double t) const {
  switch (kind_) {
    case Kind::kSine:
      return kInfinity;
    case Kind::kStep:
      if (t < step_time_) return step_time_;
      if (rise_time_ > 0.0 && t < step_time_ + rise_time_) return step_time_ + rise_time_;
      return kInfinity;
    case Kind::kTable: {
      const auto next = std::upper_bound(times_.begin(), times_.end(), t);
      return next == times_.end() ? kInfinity : *next;
    }
  }
  return kInfinity;
}

}  // namespace hpsim
