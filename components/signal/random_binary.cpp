#include <cmath>

#include "components/common/random.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Random binary signal; equation in kDescription (hpsim describe signal.random_binary).
class RandomBinary final : public ComponentBase<RandomBinary> {
 public:
  static constexpr const char* kDescription =
      "Random binary signal for identification: +-amplitude, redrawn every period (seeded).\n"
      "  y = amplitude * (+1 or -1 with equal odds) on [start + k period, start + (k+1) period),"
      "\n  0 before start\n"
      "Each level is a function of (seed, k), not of the run's history; the solver restarts\n"
      "at each redraw.";

  explicit RandomBinary(Builder& b) {
    amplitude_ = b.real("amplitude", "1", 1.0, Bounds::any(), "level");
    period_ = b.real("period", "s", std::nullopt, Bounds::positive(), "time between redraws");
    start_ = b.real("start", "s", 0.0, Bounds::non_negative(), "time of the first level");
    seed_ = static_cast<std::uint64_t>(b.integer("seed", 1, Bounds::non_negative(), "random seed"));
    b.time_events();
    output_ = b.signal_output("y", "binary level");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    x.set_output(output_, S(level(x.time())));
  }

  double next_time_event(double t) const override {
    if (t < start_) return start_;
    return start_ + (std::floor((t - start_) / period_ + 1e-9) + 1.0) * period_;
  }

 private:
  double level(double t) const {
    if (t < start_) return 0.0;
    const auto k = static_cast<std::uint64_t>(std::floor((t - start_) / period_ + 1e-9));
    return uniform_from(seed_, k) < 0.5 ? -amplitude_ : amplitude_;
  }

  double amplitude_ = 1.0, period_ = 0.01, start_ = 0.0;
  std::uint64_t seed_ = 1;
  PortId output_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::RandomBinary, "signal.random_binary")
