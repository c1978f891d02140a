// vehicle.road: every kind and option under the linear quarter car, the rate as the
// height's derivative, the errors of a rate that does not exist, and the two-track
// coherence against the isotropic surface it stands for.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "components/vehicle/road_profile.hpp"
#include "framework/netlist/netlist.hpp"
#include "tests/simulation_run.hpp"

namespace hpsim {
namespace {

constexpr double kStaticLoad = (2100.0 + 600.0) * 9.80665;  // the quarter car's weight [N]

double max_abs(const std::vector<double>& values) {
  double largest = 0.0;
  for (double v : values) largest = std::max(largest, std::fabs(v));
  return largest;
}

struct RoadCase {
  std::string kind, rise_time, delay, seed;
  std::string name() const {
    return fmt::format("{}, rise_time {}, delay {}, seed {}", kind, rise_time, delay, seed);
  }
};

testing::SimulationRun quarter_car_on(const RoadCase& road) {
  LoadOptions options;
  // Ideal steps have no bounded rate: the tyre then damps its hub velocity.
  const bool ideal_steps = road.kind == "random_steps" && road.rise_time == "0 s";
  options.overrides = {{"road.kind", road.kind},
                       {"road_rise_time", road.rise_time},
                       {"road.delay", road.delay},
                       {"seed", road.seed},
                       {"road.amplitude", "50 mm"},
                       {"road.frequency", "3 Hz"},
                       {"tyre_damping_on", ideal_steps ? "hub" : "relative"}};
  options.t_end = 3.0;
  return testing::simulate_file("models/quarter_car/linear.yaml", options);
}

TEST(Road, EveryKindAndOptionDrivesTheLinearQuarterCar) {
  constexpr double kDelay = 0.25, kPeriod = 0.1, kInterval = 1e-3;
  for (const char* kind : {"random_steps", "iso8608", "filtered_noise", "sine"}) {
    for (const char* rise_time : {"0 s", "5 ms", "20 ms", "25 ms"}) {
      std::vector<double> undelayed, first_seed;
      for (const char* delay : {"0 s", "0.25 s"}) {
        for (const char* seed : {"1", "7"}) {
          const RoadCase road{kind, rise_time, delay, seed};
          const testing::SimulationRun run = quarter_car_on(road);
          ASSERT_NEAR(run.recorder.times.back(), 3.0, 1e-12) << road.name();
          for (const RangeViolation& violation : run.statistics.violations) {
            ADD_FAILURE() << road.name() << ": " << violation.message();
          }
          // The tyre never pulls its wheel down.
          for (double change : run.column("tyre_load")) {
            EXPECT_GE(kStaticLoad + change, -1e-3) << road.name();
          }
          const std::vector<double> z = run.column("road"), rate = run.column("road_rate");
          const std::vector<double>& t = run.recorder.times;
          const double road_delay = std::string(delay) == "0 s" ? 0.0 : kDelay;
          const std::string k(kind);
          if (k == "random_steps") {
            for (double level : z) {
              EXPECT_LE(std::fabs(level), 0.1 + 1e-12) << road.name();
            }
          } else if (k == "sine") {
            for (double level : z) EXPECT_LE(std::fabs(level), 0.05 + 1e-12) << road.name();
          } else {
            for (double level : z) EXPECT_LT(std::fabs(level), 0.5) << road.name();
          }
          if (k == "random_steps" && std::string(rise_time) == "0 s") {
            // Ideal steps: the level changes only at the steps, first_step + delay + j period
            // (the row at a step shows the new level).
            for (std::size_t i = 1; i < z.size(); ++i) {
              if (z[i] == z[i - 1]) continue;
              const double phase = (t[i] - road_delay) / kPeriod;
              EXPECT_NEAR(phase, std::round(phase), 1e-6) << road.name() << " at " << t[i];
            }
          } else {
            // Continuous: no change beyond the largest rate over one output interval.
            const double bound = 1.05 * max_abs(rate) * kInterval + 1e-12;
            for (std::size_t i = 1; i < z.size(); ++i) {
              ASSERT_LE(std::fabs(z[i] - z[i - 1]), bound) << road.name() << " at " << t[i];
            }
          }
          // A delayed road is the undelayed one, later; another seed, another road.
          if (road_delay == 0.0 && std::string(seed) == "1") undelayed = z;
          if (road_delay > 0.0 && std::string(seed) == "1") {
            const auto shift = static_cast<std::size_t>(std::lround(kDelay / kInterval));
            for (std::size_t i = shift; i < z.size(); ++i) {
              ASSERT_NEAR(z[i], undelayed[i - shift], 1e-9) << road.name() << " at " << t[i];
            }
          }
          if (std::string(seed) == "1") first_seed = z;
          if (std::string(seed) == "7" && k != "sine") {
            EXPECT_NE(z, first_seed) << road.name();
          }
        }
      }
    }
  }
}

// A road's rate integrated is its height: dy feeds an integrator, which must follow
// y - y(0) to the integration's accuracy, for every kind with a rate.
TEST(Road, RateIntegratesToTheHeight) {
  const std::vector<std::string> roads = {
      "kind: random_steps, rise_time: 5 ms",
      "kind: random_steps, rise_time: 20 ms, delay: 0.03 s, seed: 4",
      "kind: iso8608, class: D",
      "kind: iso8608, coherence: isotropic, seed: 2, partner_seed: 1, track_spacing: 2.16 m",
      "kind: filtered_noise",
      "kind: filtered_noise, coherence: isotropic, seed: 2, partner_seed: 1, delay: 0.1 s",
      "kind: sine, amplitude: 0.02 m, frequency: 7 Hz, phase: 0.4"};
  for (const std::string& road : roads) {
    const testing::SimulationRun run = testing::simulate_text(fmt::format(R"(
components:
  road: {{type: vehicle.road, {}}}
  sum: {{type: signal.integrator}}
connections:
  - [road.dy, sum.u]
outputs: {{z: road.y, integral: sum.y}}
simulation: {{t_end: 1.5 s, output_interval: 1 ms, rtol: 1e-10, atol: 1e-12}}
)",
                                                                          road));
    const std::vector<double> z = run.column("z"), integral = run.column("integral");
    const double scale = max_abs(z);
    ASSERT_GT(scale, 1e-3) << road;
    double worst = 0.0;
    for (std::size_t i = 0; i < z.size(); ++i) {
      worst = std::max(worst, std::fabs(integral[i] - (z[i] - z.front())));
    }
    EXPECT_LT(worst, 1e-7 * scale) << road;
  }
}

TEST(Road, IdealStepsHaveNoRateForAnInputThatReadsIt) {
  // The quarter car's tyre reads the road's rate: its steps must rise over a time.
  LoadOptions options;
  options.overrides = {{"road_rise_time", "0 s"}};
  try {
    load_model(std::string(HPSIM_SOURCE_DIR) + "/models/quarter_car/linear.yaml", options);
    ADD_FAILURE() << "no error for ideal steps under a relative-damping tyre";
  } catch (const ModelError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("models/quarter_car/linear.yaml:18:5: 'road.dy' feeds "
                           "'tyre.road_rate', but component 'road' (vehicle.road) has no value "
                           "for output 'dy': with rise_time 0 (kind random_steps)"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("give rise_time > 0"), std::string::npos) << message;
  }
  // Any reader, in any file: an integrator, and the truck's tyres inside its subsystems.
  try {
    load_model_from_string(R"(components:
  road: {type: vehicle.road, kind: random_steps}
  sum: {type: signal.integrator}
connections:
  - [road.dy, sum.u]
)",
                           "steps.yaml");
    ADD_FAILURE() << "no error for an integrator of ideal steps' rate";
  } catch (const ModelError& error) {
    EXPECT_EQ(std::string(error.what()).rfind("steps.yaml:5:5: 'road.dy' feeds 'sum.u'", 0), 0u)
        << error.what();
  }
  LoadOptions truck;
  truck.overrides = {{"road_kind", "random_steps"}};
  try {
    load_model(std::string(HPSIM_SOURCE_DIR) + "/models/truck/passive_proposed_hpd.yaml", truck);
    ADD_FAILURE() << "no error for the truck on ideal steps";
  } catch (const ModelError& error) {
    EXPECT_NE(std::string(error.what()).find("wheel.yaml"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("'truck.corner1.wheel.tyre.road_rate'"),
              std::string::npos)
        << error.what();
  }
  // A tyre damping its hub velocity does not read the rate; recording it is allowed.
  options.overrides.emplace_back("tyre_damping_on", "hub");
  const testing::SimulationRun run = testing::simulate_model(
      load_model(std::string(HPSIM_SOURCE_DIR) + "/models/quarter_car/linear.yaml", options));
  EXPECT_EQ(max_abs(run.column("road_rate")), 0.0);
}

TEST(Road, BadChoicesNameTheParameter) {
  const auto error_of = [](const std::string& road, const std::string& tyre) {
    try {
      load_model_from_string(fmt::format(R"(components:
  road: {{type: vehicle.road, {}}}
  tyre: {{type: vehicle.tyre_vertical, stiffness: 1 kN/m, {}}}
  wheel: {{type: translational.mass, mass: 1 kg}}
connections:
  - [road.y, tyre.road]
  - [road.dy, tyre.road_rate]
  - [tyre.hub, wheel.p]
)",
                                         road, tyre),
                             "road.yaml");
    } catch (const ModelError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  const std::string coherence = error_of("coherence: full", "");
  EXPECT_EQ(coherence.rfind("road.yaml:2:", 0), 0u) << coherence;
  EXPECT_NE(coherence.find("component 'road' (vehicle.road): parameter 'coherence'"),
            std::string::npos)
      << coherence;
  EXPECT_NE(coherence.find("isotropic"), std::string::npos) << coherence;
  const std::string law = error_of("kind: sine", "damping_on: wheel");
  EXPECT_EQ(law.rfind("road.yaml:3:", 0), 0u) << law;
  EXPECT_NE(law.find("component 'tyre' (vehicle.tyre_vertical): parameter 'damping_on'"),
            std::string::npos)
      << law;
  const std::string spacing = error_of("track_spacing: 0 m", "");
  EXPECT_NE(spacing.find("parameter 'track_spacing'"), std::string::npos) << spacing;
  // Without damping the relative law needs no road rate.
  EXPECT_EQ(error_of("kind: sine", "damping_on: relative").find("road_rate"), std::string::npos);
}

// The cross-spectral density of two tracks B apart on an isotropic surface whose tracks
// have Gd(n) ~ n^-2, over Gd(n): its 2-D spectrum goes as |k|^-3, so with m = n u
//   gamma(n) = int_0^inf cos(2 pi n B u) (1 + u^2)^-3/2 du,
// integrated here by Simpson's rule to u = 2000 (the tail is below 1.3e-7).
double isotropic_coherence_by_quadrature(double z) {
  constexpr int kSteps = 2'000'000;
  constexpr double kEnd = 2000.0, h = kEnd / kSteps;
  double sum = 0.0;
  for (int i = 0; i <= kSteps; ++i) {
    const double u = i * h;
    const double weight = (i == 0 || i == kSteps) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    sum += weight * std::cos(z * u) / std::pow(1.0 + u * u, 1.5);
  }
  return sum * h / 3.0;
}

TEST(Road, IsotropicCoherenceIsTheIsotropicSurfaces) {
  constexpr double kSpacing = 2.16;
  for (double n : {0.001, 0.02, 0.0926, 0.3, 1.0}) {
    const double z = 2.0 * std::numbers::pi * n * kSpacing;
    EXPECT_NEAR(isotropic_coherence(n, kSpacing), isotropic_coherence_by_quadrature(z), 1e-6) << n;
  }
  EXPECT_NEAR(isotropic_coherence(0.2 / kSpacing, kSpacing), 0.5, 2e-3);
  // The filtered road's coherence 1/(1 + z^2) and the isotropic one leave the left-right
  // difference the same variance for Gd ~ n^-2: both integrals of (1 - gamma) / z^2 are
  // pi / 2. Below z = 1e-4, where 1 - z K1(z) is lost to rounding, by its expansion
  // -(z^2 / 2) (ln(z / 2) + gamma_E - 1/2); above, by trapezoids in ln z up to z = e^40.
  constexpr double kFrom = 1e-4, kStep = 1e-3;
  double integral = kFrom / 2 * (-std::log(kFrom / 2) + 1.5 - std::numbers::egamma);
  const int steps = static_cast<int>(std::lround((40.0 - std::log(kFrom)) / kStep));
  for (int i = 0; i <= steps; ++i) {
    const double z = kFrom * std::exp(i * kStep);
    const double weight = (i == 0 || i == steps) ? 0.5 : 1.0;
    integral += weight * kStep * (1.0 - isotropic_coherence(z / (2.0 * std::numbers::pi), 1.0)) / z;
  }
  EXPECT_NEAR(integral, std::numbers::pi / 2, 1e-6);
}

// Each harmonic of a coherent iso8608 track is gamma_i of its partner's harmonic and
// sqrt(1 - gamma_i^2) of its own seed's. With n_min = 0.01 and dn = 0.01 1/m at 20 m/s the
// harmonics are at (2 i + 3) 0.1 Hz, so 10 s of 1 ms rows resolve each one exactly.
TEST(Road, CoherentHarmonicsMixThePartnersAndTheirOwn) {
  constexpr double kSpacing = 2.16, kSpeed = 20.0;
  const testing::SimulationRun run = testing::simulate_text(R"(
components:
  left: {type: vehicle.road, kind: iso8608, n_min: 0.01, n_max: 2.01, harmonics: 200, seed: 1}
  own: {type: vehicle.road, kind: iso8608, n_min: 0.01, n_max: 2.01, harmonics: 200, seed: 1001}
  right: {type: vehicle.road, kind: iso8608, n_min: 0.01, n_max: 2.01, harmonics: 200,
          seed: 1001, coherence: isotropic, partner_seed: 1, track_spacing: 2.16 m}
  sum: {type: signal.integrator}
connections:
  - [right.dy, sum.u]
outputs: {left: left.y, own: own.y, right: right.y}
simulation: {t_end: 10 s, output_interval: 1 ms}
)");
  const std::vector<double> left = run.column("left"), own = run.column("own"),
                            right = run.column("right");
  const auto& times = run.recorder.times;
  for (int i = 0; i < 200; i += 7) {
    const double n = 0.01 + (i + 0.5) * 0.01;
    const double omega = 2.0 * std::numbers::pi * n * kSpeed;
    std::complex<double> l = 0.0, o = 0.0, r = 0.0;
    for (std::size_t k = 0; k + 1 < times.size(); ++k) {
      const std::complex<double> basis = std::polar(1.0, -omega * times[k]);
      l += left[k] * basis;
      o += own[k] * basis;
      r += right[k] * basis;
    }
    const double gamma = isotropic_coherence(n, kSpacing);
    const std::complex<double> mixed = gamma * l + std::sqrt(1.0 - gamma * gamma) * o;
    EXPECT_LT(std::abs(r - mixed), 1e-9 * std::abs(l)) << "harmonic " << i << ", n = " << n;
  }
}

// A coherent filtered-noise track z = z_own + y, y' = (V/B) ((z_partner - z_own) - y): its
// rate and height satisfy z' - z_own' = (V/B) (z_partner - z); it is its partner for a
// narrow spacing and its own seed's track for a wide one.
TEST(Road, CoherentFilteredNoiseFollowsItsPartnerThroughALowPass) {
  for (double spacing : {0.01, 2.16, 1e6}) {
    const testing::SimulationRun run = testing::simulate_text(fmt::format(R"(
components:
  left: {{type: vehicle.road, kind: filtered_noise, seed: 1}}
  own: {{type: vehicle.road, kind: filtered_noise, seed: 1001}}
  right: {{type: vehicle.road, kind: filtered_noise, seed: 1001, coherence: isotropic,
          partner_seed: 1, track_spacing: {} m}}
  sum: {{type: signal.integrator}}
connections:
  - [right.dy, sum.u]
outputs: {{left: left.y, own: own.y, right: right.y, left_rate: left.dy, own_rate: own.dy,
          right_rate: right.dy}}
simulation: {{t_end: 4 s, output_interval: 1 ms}}
)",
                                                                          spacing));
    const std::vector<double> left = run.column("left"), own = run.column("own"),
                              right = run.column("right"), left_rate = run.column("left_rate"),
                              own_rate = run.column("own_rate"),
                              right_rate = run.column("right_rate");
    const double bandwidth = 20.0 / spacing, scale = max_abs(left);
    ASSERT_GT(scale, 1e-3);
    double worst = 0.0, from_left = 0.0, from_own = 0.0, difference = 0.0, difference_rate = 0.0;
    for (std::size_t i = 0; i < left.size(); ++i) {
      const double expected = bandwidth * (left[i] - right[i]);
      worst = std::max(worst, std::fabs(right_rate[i] - own_rate[i] - expected) /
                                  std::max(1.0, std::fabs(expected)));
      from_left = std::max(from_left, std::fabs(right[i] - left[i]));
      from_own = std::max(from_own, std::fabs(right[i] - own[i]));
      difference = std::max(difference, std::fabs(left[i] - own[i]));
      difference_rate = std::max(difference_rate, std::fabs(left_rate[i] - own_rate[i]));
    }
    EXPECT_LT(worst, 1e-9) << spacing;
    // The lag y follows u = z_partner - z_own from y(0) = u(0) = 0: |u - y| <= max|u'| / b,
    // and |y| <= b t max|u|.
    if (spacing < 1.0) {
      EXPECT_LE(from_left, 1.01 * difference_rate / bandwidth);
    }
    if (spacing > 1e3) {
      EXPECT_LE(from_own, bandwidth * 4.0 * difference);
    }
    if (spacing == 2.16) {
      EXPECT_GT(std::min(from_left, from_own), 0.05 * scale);
    }
  }
}

}  // namespace
}  // namespace hpsim

namespace hpsim {
namespace {

// The quarter car over one obstacle at 10 m/s, 10 m from the start (at t = 1 s + delay).
testing::SimulationRun quarter_car_over(const std::string& kind, const std::string& height,
                                        const std::string& delay = "0 s") {
  LoadOptions options;
  options.overrides = {{"road.kind", kind},           {"road.bump_height", height},
                       {"road.speed", "10 m/s"},      {"road.bump_length", "0.5 m"},
                       {"road.edge_length", "0.1 m"}, {"road.delay", delay}};
  options.t_end = 3.0;
  return testing::simulate_file("models/quarter_car/linear.yaml", options);
}

TEST(Road, ABumpAndAPlankHaveTheirClosedFormsAndBreakpoints) {
  const double h = 0.04, start = 1.0 + 0.2, duration = 0.05, edge = 0.01;
  const auto bump = quarter_car_over("bump", "40 mm", "0.2 s");
  const auto plank = quarter_car_over("plank", "40 mm", "0.2 s");
  const std::vector<double>& t = bump.recorder.times;
  const std::vector<double> z = bump.column("road"), rate = bump.column("road_rate");
  const std::vector<double> plank_z = plank.column("road");
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double s = (t[i] - start) / duration;
    const bool on = s > 0.0 && s < 1.0;
    const double pi = std::numbers::pi;
    EXPECT_NEAR(z[i], on ? 0.5 * h * (1.0 - std::cos(2.0 * pi * s)) : 0.0, 1e-12) << t[i];
    EXPECT_NEAR(rate[i], on ? 0.5 * h * 2.0 * pi / duration * std::sin(2.0 * pi * s) : 0.0, 1e-9)
        << t[i];
    const double tau = t[i] - start;
    if (tau > edge + 1e-9 && tau < duration - edge - 1e-9) {
      EXPECT_NEAR(plank_z[i], h, 1e-12);
    }
    if (tau < -1e-9 || tau > duration + 1e-9) {
      EXPECT_EQ(plank_z[i], 0.0);
    }
  }
  // The solver stops at each breakpoint: it cannot step over the obstacle.
  EXPECT_GE(bump.statistics.restarts, 2);
  EXPECT_GE(plank.statistics.restarts, 4);
}

TEST(Road, TheLinearCarAnswersABumpInProportionAndAPotholeWithTheOppositeSign) {
  const auto small = quarter_car_over("bump", "20 mm");
  const auto large = quarter_car_over("bump", "40 mm");
  const auto pothole = quarter_car_over("bump", "-20 mm");
  const std::vector<double> a1 = small.column("sprung_acc"), a2 = large.column("sprung_acc"),
                            a3 = pothole.column("sprung_acc");
  ASSERT_EQ(a1.size(), a2.size());
  const double scale = max_abs(a1);
  EXPECT_GT(scale, 0.1);  // the bump does reach the body
  for (std::size_t i = 0; i < a1.size(); ++i) {
    // At the model's rtol of 1e-6 the runs agree to about 2e-4 of the peak.
    EXPECT_NEAR(a2[i], 2.0 * a1[i], 1e-3 * scale);
    EXPECT_NEAR(a3[i], -a1[i], 1e-3 * scale);
  }
}

TEST(Road, APlankLongerThanItsEdgesIsRequired) {
  LoadOptions options;
  options.overrides = {
      {"road.kind", "plank"}, {"road.bump_length", "0.1 m"}, {"road.edge_length", "0.06 m"}};
  try {
    load_model(std::string(HPSIM_SOURCE_DIR) + "/models/quarter_car/linear.yaml", options);
    FAIL() << "a plank shorter than its edges loaded";
  } catch (const ModelError& error) {
    EXPECT_NE(std::string(error.what()).find("edge_length"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace hpsim

namespace hpsim {
namespace {

// `road_class: A` is ISO 8608's class A, a word, not one ampere; with the same seed a class-A
// road is the class-C road scaled by sqrt(Gq_A / Gq_C) = sqrt(16e-6 / 256e-6) = 1/4.
TEST(Road, AClassNamedLikeAUnitIsTheClassAndScalesTheProfile) {
  const std::string netlist = R"(
parameters: {road_class: CLASS}
components:
  road: {type: vehicle.road, kind: iso8608, class: $road_class, seed: 3}
outputs: {y: road.y}
simulation: {t_end: 2 s, output_interval: 10 ms}
)";
  auto with_class = [&](const std::string& road_class) {
    std::string text = netlist;
    text.replace(text.find("CLASS"), 5, road_class);
    return testing::simulate_text(text).column("y");
  };
  const std::vector<double> class_a = with_class("A"), class_c = with_class("C");
  ASSERT_EQ(class_a.size(), class_c.size());
  EXPECT_GT(max_abs(class_c), 1e-3);
  for (std::size_t i = 0; i < class_a.size(); ++i)
    EXPECT_NEAR(class_a[i], 0.25 * class_c[i], 1e-12) << "row " << i;
}

}  // namespace
}  // namespace hpsim
