// The core against closed forms: free vibration, orifice filling, fluid conservation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "framework/assembly/system.hpp"
#include "framework/io/recorder.hpp"
#include "framework/netlist/netlist.hpp"
#include "solvers/simulator.hpp"
#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

using testing::SimulationRun;

SimulationRun run_basic(const std::string& file, const LoadOptions& options = {}) {
  return testing::simulate_file("models/basics/" + file, options);
}

// Times where `values` crosses zero downwards or upwards, by linear interpolation.
std::vector<double> zero_crossings(const std::vector<double>& t,
                                   const std::vector<double>& values) {
  std::vector<double> crossings;
  for (std::size_t i = 1; i < values.size(); ++i) {
    if ((values[i - 1] < 0) != (values[i] < 0)) {
      const double w = values[i - 1] / (values[i - 1] - values[i]);
      crossings.push_back(t[i - 1] + w * (t[i] - t[i - 1]));
    }
  }
  return crossings;
}

TEST(MassSpringDamper, FreeVibrationMatchesClosedForm) {
  const SimulationRun run = run_basic("mass_spring_damper.yaml");
  const double m = 1.0, k = 100.0, c = 0.4, x0 = 0.01;
  const double wn = std::sqrt(k / m);
  const double zeta = c / (2.0 * std::sqrt(k * m));
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  const std::vector<double> x = run.column("x");
  const std::vector<double> v = run.column("v");
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double t = run.recorder.times[i];
    const double exact =
        x0 * std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t));
    worst = std::max(worst, std::fabs(x[i] - exact) / x0);
  }
  EXPECT_LT(worst, 1e-5);

  // Frequency from the velocity's zero crossings (the extrema of x), decay from the
  // ratio of successive extrema.
  const std::vector<double> extrema = zero_crossings(run.recorder.times, v);
  ASSERT_GE(extrema.size(), 10u);
  const double half_period = (extrema.back() - extrema.front()) / double(extrema.size() - 1);
  EXPECT_NEAR(std::numbers::pi / half_period, wd, 1e-5 * wd);
  // Quadratic interpolation: linear would be off by dt^2 x''/8 at the flat extrema.
  auto x_at = [&](double t) {
    // The three samples around t, kept inside the record (an extremum can be the first row).
    const std::size_t i =
        std::clamp<std::size_t>(static_cast<std::size_t>(std::lround(t / 1e-3)), 1, x.size() - 2);
    const double s = (t - run.recorder.times[i]) / 1e-3;
    return x[i] + 0.5 * s * (x[i + 1] - x[i - 1]) +
           0.5 * s * s * (x[i + 1] - 2.0 * x[i] + x[i - 1]);
  };
  const double decay_rate = std::log(std::fabs(x_at(extrema.front()) / x_at(extrema.back()))) /
                            (extrema.back() - extrema.front());
  EXPECT_NEAR(decay_rate, zeta * wn, 1e-5 * zeta * wn);
}

TEST(OrificeFill, PressureRiseMatchesQuadrature) {
  const SimulationRun run = run_basic("orifice_fill.yaml");
  // dt/dp = V / (B q(p_s - p)): integrate from p0 to each simulated pressure.
  const double volume = 1e-3, bulk = 1.5e9, supply = 100e5, p0 = 1e5, rho = 850.0;
  const double cq_area = 0.7 * std::numbers::pi / 4.0 * 0.5e-3 * 0.5e-3;
  const double transition = 1e3;
  auto dt_dp = [&](double p) {
    const double dp = supply - p;
    const double q = cq_area * std::sqrt(2.0 / rho) * dp /
                     std::sqrt(std::sqrt(dp * dp + transition * transition));
    return volume / (bulk * q);
  };
  auto time_to_reach = [&](double p) {
    const int intervals = 20000;  // composite Simpson
    const double h = (p - p0) / intervals;
    double sum = dt_dp(p0) + dt_dp(p);
    for (int i = 1; i < intervals; ++i) sum += (i % 2 ? 4.0 : 2.0) * dt_dp(p0 + i * h);
    return sum * h / 3.0;
  };
  const std::vector<double> p = run.column("p");
  double worst = 0.0;
  for (std::size_t i = 10; i < p.size(); i += 10) {
    worst = std::max(worst, std::fabs(time_to_reach(p[i]) - run.recorder.times[i]));
  }
  EXPECT_LT(worst, 1e-6);  // seconds, over a 0.5 s fill
  EXPECT_GT(p.back(), 90e5);
  // The source supplies what the orifice passes.
  const std::vector<double> supplied = run.column("supplied");
  const std::vector<double> flow = run.column("flow");
  EXPECT_NEAR(supplied.back(), flow.back(), 1e-6 * flow.back());
}

TEST(TwoVolumes, ClosedCircuitConservesFluidMass) {
  const SimulationRun run = run_basic("two_volumes.yaml");
  const std::vector<double> high = run.column("mass_high");
  const std::vector<double> low = run.column("mass_low");
  const double initial = high.front() + low.front();
  double worst = 0.0;
  for (std::size_t i = 0; i < high.size(); ++i) {
    worst = std::max(worst, std::fabs(high[i] + low[i] - initial) / initial);
  }
  EXPECT_LT(worst, 1e-9);
  // Mass did move: the check is not vacuous.
  EXPECT_GT(high.front() - high.back(), 1e-4 * initial);
  // Linear bulk model: final pressure is the volume-weighted mean.
  const double expected = (0.5 * 100e5 + 2.0 * 5e5) / 2.5;
  EXPECT_NEAR(run.column("p_high").back(), expected, 1e-6 * expected);
  EXPECT_NEAR(run.column("p_low").back(), expected, 1e-6 * expected);
}

TEST(MassSpringDamper, StatisticsAreReported) {
  const SimulationRun run = run_basic("mass_spring_damper.yaml");
  EXPECT_GT(run.statistics.steps, 100);
  EXPECT_GT(run.statistics.jacobian_evaluations, 0);
  EXPECT_EQ(run.statistics.unknowns, 5u);
  EXPECT_EQ(run.recorder.times.size(), 5001u);
}

}  // namespace
}  // namespace hpsim

namespace hpsim {
namespace {

TEST(RotationalDomain, TorsionalOscillatorMatchesClosedForm) {
  // J phi'' + k phi = 0 with phi(0) = 0.1 rad: phi = 0.1 cos(sqrt(k/J) t).
  const SimulationRun run = testing::simulate_text(R"(
components:
  support: {type: rotational.fixed}
  shaft: {type: rotational.spring, stiffness: 50 N*m/rad, angle0: 0.1 rad}
  flywheel: {type: rotational.inertia, inertia: 0.5 kg*m^2, phi0: 0.1 rad}
connections:
  - [support.p, shaft.a]
  - [shaft.b, flywheel.p]
outputs: {phi: flywheel.phi, torque: support.torque}
simulation: {t_end: 2 s, output_interval: 10 ms, rtol: 1e-9, atol: 1e-10}
)",
                                                   "torsion.yaml");
  const std::vector<double> phi = run.column("phi");
  const std::vector<double> torque = run.column("torque");
  for (std::size_t i = 0; i < phi.size(); ++i) {
    const double t = run.recorder.times[i];
    EXPECT_NEAR(phi[i], 0.1 * std::cos(10.0 * t), 1e-6) << t;
    // The twisted shaft drags its support along: the support feels +k phi.
    EXPECT_NEAR(torque[i], 50.0 * phi[i], 1e-4) << t;
  }
}

}  // namespace
}  // namespace hpsim
