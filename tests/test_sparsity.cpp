// The Jacobian's pattern is each component's structure, found from its own residual: it
// holds every entry that can be nonzero (compared with finite differences at random
// states, in every mode the components' switches reach) and little that cannot.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "framework/assembly/system.hpp"
#include "framework/io/recorder.hpp"
#include "framework/netlist/netlist.hpp"
#include "solvers/simulator.hpp"
#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

using Entry = std::pair<std::int64_t, std::int64_t>;  // (row, column)

std::set<Entry> pattern_of(const System& system) {
  std::set<Entry> entries;
  for (int col = 0; col < system.size(); ++col) {
    for (auto k = system.column_starts()[col]; k < system.column_starts()[col + 1]; ++k)
      entries.insert({system.row_indices()[k], col});
  }
  return entries;
}

// The entries of dF/dy + cj dF/dy' that central differences of the residual show nonzero
// at (y, yp): a change of the row larger than 1e-11 of its size, some 50 times the
// rounding noise of a residual evaluated at a step of 1e-7.
std::set<Entry> nonzero_by_differences(System& system, const std::vector<double>& y,
                                       const std::vector<double>& yp, double cj) {
  const int n = system.size();
  std::set<Entry> entries;
  std::vector<double> plus(n), minus(n);
  for (int col = 0; col < n; ++col) {
    const double h = 1e-7 * std::max(std::fabs(y[col]), system.nominal()[col]);
    std::vector<double> y_plus = y, y_minus = y, yp_plus = yp, yp_minus = yp;
    y_plus[col] += h;
    y_minus[col] -= h;
    yp_plus[col] += cj * h;
    yp_minus[col] -= cj * h;
    system.residual(0.0, y_plus.data(), yp_plus.data(), plus.data());
    system.residual(0.0, y_minus.data(), yp_minus.data(), minus.data());
    for (int row = 0; row < n; ++row) {
      const double change = std::fabs(plus[row] - minus[row]);
      if (change > 1e-11 * (std::fabs(plus[row]) + std::fabs(minus[row])) && change > 1e-300)
        entries.insert({row, col});
    }
  }
  return entries;
}

struct Coverage {
  std::size_t pattern = 0;  // entries in the pattern
  std::size_t seen = 0;     // of those, seen nonzero at some test state
};

Coverage check_model(const std::string& relative_path) {
  SCOPED_TRACE(relative_path);
  const Model model = load_model(std::string(HPSIM_SOURCE_DIR) + "/" + relative_path);
  System system(model);
  const std::set<Entry> pattern = pattern_of(system);
  std::set<Entry> seen;
  // Other states than the detection's: their own seed and a wider spread.
  std::mt19937_64 random(20261215);
  std::normal_distribution<double> normal;
  const std::vector<double> start_modes = system.modes();
  for (int flipped = 0; flipped <= 1; ++flipped) {
    system.modes() = start_modes;
    if (flipped && system.num_zero_crossings() > 0) {
      // Every switch thrown once: each component in its other mode.
      const std::vector<int> all(static_cast<std::size_t>(system.num_zero_crossings()), 1);
      system.handle_zero_crossings(0.0, system.start_y().data(), system.start_yp().data(),
                                   all.data());
    }
    for (int sample = 0; sample < 4; ++sample) {
      std::vector<double> y = system.start_y(), yp(y.size(), 0.0);
      for (std::size_t i = 0; i < y.size(); ++i) {
        y[i] += 0.7 * system.nominal()[i] * normal(random);
        yp[i] = 0.7 * system.nominal()[i] * normal(random);
      }
      const double cj = 10.0 + 1000.0 * std::fabs(normal(random));
      for (const Entry& entry : nonzero_by_differences(system, y, yp, cj)) {
        if (pattern.count(entry) == 0) {
          ADD_FAILURE() << "d(" << system.variable_name(static_cast<int>(entry.first)) << ")/d("
                        << system.variable_name(static_cast<int>(entry.second))
                        << ") is nonzero but outside the pattern";
        }
        seen.insert(entry);
      }
    }
  }
  Coverage coverage;
  coverage.pattern = pattern.size();
  for (const Entry& entry : pattern) coverage.seen += seen.count(entry);
  return coverage;
}

TEST(Sparsity, ThePatternHoldsEveryEntryNonzeroAtRandomStatesInEveryMode) {
  for (const char* model :
       {"models/basics/mass_spring_damper.yaml", "models/quarter_car/linear.yaml",
        "models/quarter_car/hydraulic.yaml", "models/quarter_car/hydro_pneumatic.yaml",
        "models/quarter_car/proposed_hpd.yaml", "models/damper_rig/proposed_hpd.yaml",
        "models/interconnected/proposed_hpis.yaml", "models/truck/passive_proposed_hpd.yaml",
        "models/truck/active_pid.yaml"}) {
    const Coverage coverage = check_model(model);
    // Entries the differences never showed: structural zeros of a branch the test states
    // missed, or the settle's damping diagonals. Few, or the pattern is the dense blocks.
    EXPECT_GE(coverage.seen, 0.9 * static_cast<double>(coverage.pattern))
        << model << ": " << coverage.seen << " of " << coverage.pattern << " entries seen";
  }
}

}  // namespace
}  // namespace hpsim

namespace hpsim {

// A valve that opens at a set time: q = g (p_a - p_b) from t_open on, 0 before. Its
// entries d(q)/d(p_b) and d(-q)/d(p_a) exist only from then: nothing at the start shows
// them, so the run must grow the pattern.
class TimedValve final : public ComponentBase<TimedValve> {
 public:
  static constexpr const char* kDescription = "Test-only: a linear valve opening at t_open.";
  explicit TimedValve(Builder& b) {
    conductance_ = b.real("conductance", "m^3/s/Pa", std::nullopt, Bounds::positive(), "g");
    open_at_ = b.real("t_open", "s", std::nullopt, Bounds::positive(), "when it opens");
    a_ = b.port("a", Domain::kHydraulic, "inlet");
    b_ = b.port("b", Domain::kHydraulic, "outlet");
    b.time_events();
  }
  template <class S>
  void residual(Equations<S>& x) const {
    const S q = x.time() >= open_at_ ? conductance_ * (x.across(a_) - x.across(b_)) : S(0.0);
    x.add_through(a_, q);
    x.add_through(b_, -q);
  }
  double next_time_event(double t) const override { return t < open_at_ ? open_at_ : kInfinity; }

 private:
  double conductance_ = 0.0, open_at_ = 0.0;
  PortId a_, b_;
};

namespace {

TEST(Sparsity, AnEntryThatAppearsDuringTheRunGrowsThePatternAndTheResultStaysExact) {
  static const bool registered = [] {
    testing::register_test_component<TimedValve>("test.timed_valve", "tests/test_sparsity.cpp");
    return true;
  }();
  (void)registered;
  // Two 1 L volumes (B = 1.5 GPa, compliance C = V/B) at 100 and 10 bar, joined at t = 0.1 s:
  // p_a - p_b = 90 bar exp(-2 g (t - 0.1) / C). A chain of volumes on each side makes the
  // system large enough for KLU.
  std::string text =
      "components:\n  valve: {type: test.timed_valve, conductance: 1e-12 m^3/s/Pa, "
      "t_open: 0.1 s}\n";
  std::string connections = "connections:\n";
  for (int side = 0; side < 2; ++side) {
    const std::string name = side == 0 ? "high" : "low";
    for (int k = 0; k < 8; ++k) {
      text += fmt::format("  {}{}: {{type: hydraulic.volume, volume: 0.125 L, p0: {} bar}}\n", name,
                          k, side == 0 ? 100 : 10);
    }
    connections += fmt::format("  - [valve.{}", side == 0 ? "a" : "b");
    for (int k = 0; k < 8; ++k) connections += fmt::format(", {}{}.a", name, k);
    connections += "]\n";
  }
  text += connections +
          "outputs: {pa: valve.a, pb: valve.b}\n"
          "simulation: {t_end: 3 s, output_interval: 10 ms, rtol: 1e-9, atol: 1e-9, "
          "linear_solver: klu}\n";
  const Model model = load_model_from_string(text, "timed_valve.yaml");
  System system(model);
  MemoryRecorder recorder;
  const SolverStatistics statistics = simulate(system, model.settings, recorder);
  EXPECT_GT(system.pattern_version(), 0) << "the valve's entries were there from the start";
  // Every entry of this pattern is nonzero once the valve is open, the grown ones included:
  // the count of entries seen nonzero follows the pattern's growth.
  EXPECT_EQ(statistics.nonzeros, system.nonzeros());
  EXPECT_EQ(statistics.nonzeros_ever_nonzero, system.nonzeros());
  const double compliance = 1e-3 / 1.5e9, g = 1e-12;
  for (std::size_t i = 0; i < recorder.times.size(); ++i) {
    const double t = recorder.times[i];
    const double expected = t < 0.1 ? 90e5 : 90e5 * std::exp(-2.0 * g * (t - 0.1) / compliance);
    EXPECT_NEAR(recorder.rows[i][0] - recorder.rows[i][1], expected, 1e-6 * 90e5) << t;
  }
}

}  // namespace
}  // namespace hpsim
