// The slip tyre and the anti-roll bar against their laws, evaluated on their own.
#include <gtest/gtest.h>

#include <cmath>

#include "framework/core/testing.hpp"

namespace hpsim {
namespace {

const std::map<std::string, std::string> kTyre = {{"stiffness", "848 kN/m"},
                                                  {"radius", "0.5 m"},
                                                  {"longitudinal_stiffness", "190 kN"},
                                                  {"cornering_stiffness", "199 kN/rad"},
                                                  {"rolling_resistance", "0"},
                                                  {"slip_velocity", "0.1 m/s"}};

// A tyre rolling at `speed` with slip ratio `kappa`, lateral velocity `lateral`, steer
// `steer`, and 20 kN of load.
ComponentHarness rolling(const std::string& model, double speed, double kappa, double lateral,
                         double steer) {
  auto parameters = kTyre;
  parameters["model"] = model;
  ComponentHarness tyre("vehicle.tyre", parameters);
  std::fill(tyre.y.begin(), tyre.y.end(), 0.0);
  std::fill(tyre.yp.begin(), tyre.yp.end(), 0.0);
  tyre.y[tyre.port_slot("x")] = speed;
  tyre.y[tyre.port_slot("y")] = lateral;
  tyre.y[tyre.port_slot("steer")] = steer;
  tyre.y[tyre.variable_slot("d0")] = 20e3 / 848e3;
  const double contact_x = speed * std::cos(steer) + lateral * std::sin(steer);
  const double slip_speed = std::sqrt(contact_x * contact_x + 0.01);
  tyre.y[tyre.port_slot("spin")] = (contact_x + kappa * slip_speed) / 0.5;
  return tyre;
}

TEST(Tyre, LinearSlipForces) {
  const auto tyre = rolling("linear", 20.0, 0.02, 0.0, 0.0);
  EXPECT_NEAR(tyre.observable("slip_ratio"), 0.02, 1e-12);
  EXPECT_NEAR(tyre.observable("fx"), 190e3 * 0.02, 1e-6);
  EXPECT_NEAR(tyre.observable("force"), 20e3, 1e-6);
  const auto sliding = rolling("linear", 20.0, 0.0, 0.5, 0.0);
  const double alpha = std::atan(0.5 / std::sqrt(400.0 + 0.01));
  EXPECT_NEAR(sliding.observable("fy"), -199e3 * alpha, 1e-6);
}

TEST(Tyre, DugoffSaturatesAtTheFrictionLimit) {
  // Small slip: Dugoff equals the linear law. Large slip: |F| is bounded by mu Fz.
  EXPECT_NEAR(rolling("dugoff", 20.0, 0.01, 0.0, 0.0).observable("fx"), 190e3 * 0.01, 1e-6);
  const auto locked = rolling("dugoff", 20.0, 0.5, 0.0, 0.0);
  EXPECT_LT(locked.observable("fx"), 0.9 * 20e3 + 1e-6);
  EXPECT_GT(locked.observable("fx"), 0.75 * 0.9 * 20e3);
}

TEST(Tyre, SteerRotatesTheWheelForcesIntoBodyAxes) {
  // Eqs. 27-28: a purely longitudinal wheel force shows as (cos d, sin d) Fxw.
  const double steer = 0.2;
  const auto tyre = rolling("linear", 20.0, 0.02, 20.0 * std::tan(steer), steer);
  const double wheel_force = 190e3 * 0.02;
  EXPECT_NEAR(tyre.observable("slip_angle"), 0.0, 1e-12);
  EXPECT_NEAR(tyre.observable("fx"), wheel_force * std::cos(steer), 1e-6);
  EXPECT_NEAR(tyre.observable("fy"), wheel_force * std::sin(steer), 1e-6);
}

TEST(AntiRollBar, TwistLoadsTheSidesOppositely) {
  ComponentHarness bar("vehicle.anti_roll_bar", {{"stiffness", "80 kN*m/rad"}, {"track", "2 m"}});
  std::fill(bar.y.begin(), bar.y.end(), 0.0);
  bar.y[bar.variable_slot("twist")] = 0.01;
  const std::vector<double> r = bar.residual();
  const double force = 80e3 * 0.01 / 2.0;  // k_ar twist / track
  EXPECT_NEAR(bar.observable("force"), force, 1e-9);
  // Through contributions (rows in port order): the left pair in tension, the right in
  // compression, nothing left over.
  EXPECT_NEAR(r[0], force, 1e-9);   // left_body
  EXPECT_NEAR(r[1], -force, 1e-9);  // left_wheel
  EXPECT_NEAR(r[2], -force, 1e-9);  // right_body
  EXPECT_NEAR(r[3], force, 1e-9);   // right_wheel
}

}  // namespace
}  // namespace hpsim
