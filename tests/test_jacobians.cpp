// Every registered component's exact Jacobian against central finite differences, and
// the assembled sparse Jacobian of whole models against differences of the residual.
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "framework/assembly/system.hpp"
#include "framework/core/registry.hpp"
#include "framework/core/testing.hpp"
#include "framework/netlist/netlist.hpp"

namespace hpsim {
namespace {

using Parameters = std::map<std::string, std::string>;

struct Variant {
  Parameters parameters;
  double spread = 1.0;  // of the random states around their start values, in nominals
};

// Parameter sets that reach every branch a type has; types not listed are built with
// their defaults and in-bounds placeholders.
const std::map<std::string, std::vector<Variant>>& variants() {
  static const std::map<std::string, std::vector<Variant>> table = {
      {"translational.prescribed_motion",
       {{{{"kind", "sine"}, {"amplitude", "0.05 m"}, {"frequency", "2 Hz"}}},
        {{{"kind", "step"}, {"height", "0.1 m"}, {"time", "0.2 s"}, {"rise_time", "1 s"}}},
        {{{"kind", "table"}, {"times", "[0, 1, 2]"}, {"values", "[0, 0.3, 0.1]"}}}}},
      {"signal.relay", {{{{"on_threshold", "1"}, {"off_threshold", "-1"}}}}},
      {"control.mpc",
       {{{{"plant", std::string(HPSIM_SOURCE_DIR) + "/tests/data/second_order_plant.yaml"},
          {"period", "0.01 s"}}}}},
      {"signal.saturation", {{{{"lower", "-0.5"}, {"upper", "0.5"}}}}},
      {"signal.table", {{{{"times", "[0, 1, 2]"}, {"values", "[0, 2, -1]"}}}}},
      {"hydraulic.turbulent_orifice",
       {{{{"diameter", "1 mm"}}}, {{{"diameter", "1 mm"}, {"transition_pressure", "10 Pa"}}}}},
      {"hydraulic.orifice", {{{{"diameter", "1 mm"}}, 0.2}, {{{"diameter", "2 mm"}}, 3.0}}},
      {"hydraulic.chamber",
       {{{{"volume", "1 L"}, {"p0", "20 bar"}, {"ports", "3"}}, 0.5},
        {{{"volume", "1 L"}, {"p0", "1 bar"}}, 0.9},
        {{{"volume", "1 L"}, {"p0", "20 bar"}, {"formulation", "volume"}}, 0.5}}},
      {"hydraulic.laminar_orifice",
       {{{{"conductance", "1 L/min/bar"}}, 1.0}, {{{"conductance", "1e-9 m^3/s/Pa"}}, 0.2}}},
      {"hydraulic.check_valve",
       {{{{"cracking_pressure", "0.5 bar"}, {"gradient", "1 L/min/bar"}}, 1.0},
        {{{"law", "orifice"},
          {"cracking_pressure", "0.5 bar"},
          {"saturation_pressure", "2 bar"},
          {"diameter", "3 mm"}},
         1.0},
        {{{"cracking_pressure", "0.5 bar"}, {"gradient", "1 L/min/bar"}, {"hysteresis", "0.2 bar"}},
         1.0}}},
      {"hydraulic.accumulator",
       {{{{"volume", "0.5 L"}, {"precharge", "53 bar"}, {"p0", "70 bar"}}, 0.1},
        {{{"volume", "0.5 L"}, {"precharge", "53 bar"}, {"p0", "40 bar"}}, 0.1},
        // Around the precharge, across the blend just above it.
        {{{"volume", "0.5 L"}, {"precharge", "53 bar"}, {"p0", "53.02 bar"}}, 0.0005},
        {{{"volume", "0.5 L"},
          {"precharge", "53 bar"},
          {"p0", "70 bar"},
          {"formulation", "volume"},
          {"inlet_laminar_resistance", "1e9 Pa*s/m^3"},
          {"inlet_turbulent_resistance", "1e13 Pa*s^2/m^6"}},
         0.1},
        {{{"volume", "0.5 L"},
          {"precharge", "53 bar"},
          {"p0", "70 bar"},
          {"inlet_turbulent_resistance", "1e13 Pa*s^2/m^6"}},
         0.1}}},
      {"hydraulic.cylinder",
       {{{{"piston_diameter", "60 mm"},
          {"rod_diameter", "30 mm"},
          {"stroke", "0.2 m"},
          {"p0", "70 bar"},
          {"coulomb_friction", "100 N"},
          {"viscous_friction", "50 N*s/m"}},
         0.1},
        {{{"piston_diameter", "60 mm"},
          {"rod_diameter", "30 mm"},
          {"stroke", "0.2 m"},
          {"p0", "70 bar"},
          {"z0", "0.1 m"}},
         0.1},
        {{{"piston_diameter", "60 mm"},
          {"rod_diameter", "30 mm"},
          {"stroke", "0.2 m"},
          {"p0", "70 bar"},
          {"z0", "-0.1 m"}},
         0.1},
        {{{"piston_diameter", "60 mm"},
          {"rod_diameter", "30 mm"},
          {"stroke", "0.2 m"},
          {"p0", "70 bar"},
          {"formulation", "volume"}},
         0.1}}},
      {"hydraulic.servo_valve",
       {{{{"max_area", "5 mm^2"}}, 2.0}, {{{"max_area", "5 mm^2"}, {"hysteresis", "0.1"}}, 2.0}}},
      {"hydraulic.line",
       {{{{"diameter", "13 mm"}, {"length", "2.5 m"}, {"p0", "30 bar"}}, 0.2},
        {{{"diameter", "13 mm"}, {"length", "2.5 m"}, {"p0", "30 bar"}, {"formulation", "volume"}},
         0.2}}},
      {"hydraulic.flow_source", {{{{"flow", "12 L/min"}}}}},
      {"vehicle.tyre",
       {{{{"stiffness", "848 kN/m"},
          {"radius", "0.5 m"},
          {"longitudinal_stiffness", "190 kN"},
          {"cornering_stiffness", "199 kN/rad"},
          {"damping", "500 N*s/m"}},
         1.0},
        {{{"stiffness", "848 kN/m"},
          {"radius", "0.5 m"},
          {"longitudinal_stiffness", "190 kN"},
          {"cornering_stiffness", "199 kN/rad"},
          {"model", "linear"}},
         1.0}}},
      {"vehicle.anti_roll_bar", {{{{"stiffness", "80 kN*m/rad"}, {"track", "2.16 m"}}, 1.0}}},
      // Large random angles (spread 30 nominals: 0.3 rad) exercise the exact rotation.
      {"vehicle.planar_body",
       {{{{"plane", "roll"},
          {"mass", "4000 kg"},
          {"inertia", "2000 kg*m^2"},
          {"horizontal", "true"},
          {"acceleration_outputs", "true"},
          {"points_y", "[1.08, -1.08, 0.2]"},
          {"points_z", "[-0.6, -0.6, 0.3]"}},
         30.0},
        {{{"plane", "pitch"},
          {"mass", "4000 kg"},
          {"inertia", "19000 kg*m^2"},
          {"points_x", "[2.9, -3.2]"},
          {"points_z", "[-0.6, -0.5]"}},
         30.0},
        {{{"plane", "pitch"},
          {"mass", "4000 kg"},
          {"inertia", "19000 kg*m^2"},
          {"horizontal", "true"},
          {"points_x", "[2.9, -3.2]"},
          {"points_z", "[-0.6, -0.5]"}},
         30.0}}},
      {"vehicle.rigid_body",
       {{{{"mass", "16000 kg"},
          {"inertia_xx", "5238 kg*m^2"},
          {"inertia_yy", "43361 kg*m^2"},
          {"inertia_zz", "44746 kg*m^2"},
          {"inertia_xz", "500 kg*m^2"},
          {"points_x", "[2.9, 2.9, -3.2]"},
          {"points_y", "[1.08, -1.08, 0]"},
          {"points_z", "[-0.5, -0.5, -0.6]"},
          {"u0", "20 m/s"}},
         1.0}}},
  };
  return table;
}

std::string joined(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text;
}

// A type counts as checked once one of its variants had a Jacobian with a non-zero entry to
// compare: an empty or all-zero one would pass any comparison.
TEST(ComponentJacobian, EveryRegisteredTypeMatchesFiniteDifferences) {
  std::set<std::string> registered, checked;
  for (const ComponentType* type : Registry::instance().all()) {
    if (type->origin != "built-in") continue;
    registered.insert(type->name);
    std::vector<Variant> variant_list = {Variant{}};
    if (auto found = variants().find(type->name); found != variants().end()) {
      variant_list = found->second;
    }
    for (const Variant& variant : variant_list) {
      ComponentHarness harness(type->name, variant.parameters);
      for (std::uint32_t seed = 1; seed <= 8; ++seed) {
        harness.randomize(seed, variant.spread);
        harness.time = 0.37 * seed;
        for (double& mode : harness.modes) mode = seed % 2;
        const Eigen::MatrixXd differences = harness.finite_difference_jacobian(1.0);
        EXPECT_LT(harness.jacobian_error(), 1e-5)
            << type->name << " seed " << seed << "\nexact:\n"
            << harness.jacobian(1.0) << "\nfinite differences:\n"
            << differences;
        if (differences.size() > 0 && differences.cwiseAbs().maxCoeff() > 0.0) {
          checked.insert(type->name);
        }
      }
    }
  }
  std::vector<std::string> unchecked, unknown;
  std::set_difference(registered.begin(), registered.end(), checked.begin(), checked.end(),
                      std::back_inserter(unchecked));
  EXPECT_TRUE(unchecked.empty()) << "no Jacobian entry compared for: " << joined(unchecked);
  for (const auto& [name, list] : variants()) {
    if (!registered.contains(name)) unknown.push_back(name);
  }
  EXPECT_TRUE(unknown.empty()) << "variants for types that are not registered: " << joined(unknown);
}

TEST(ComponentJacobian, DetectsAWrongDerivative) {
  // The check must be able to fail: a perturbed exact Jacobian is not accepted.
  ComponentHarness harness("hydraulic.turbulent_orifice", {{"diameter", "1 mm"}});
  harness.randomize(3);
  const Eigen::MatrixXd exact = harness.jacobian(1.0);
  const Eigen::MatrixXd fd = harness.finite_difference_jacobian(1.0);
  EXPECT_LT((exact - fd).cwiseAbs().maxCoeff(), 1e-6 * fd.cwiseAbs().maxCoeff());
  EXPECT_GT((1.001 * exact - fd).cwiseAbs().maxCoeff(), 1e-4 * fd.cwiseAbs().maxCoeff());
}

// The CSC Jacobian scattered from local blocks equals differences of the global residual.
void expect_assembled_jacobian_exact(const std::string& model_file) {
  const Model model = load_model(std::string(HPSIM_SOURCE_DIR) + "/models/" + model_file);
  System system(model);
  const int n = system.size();
  std::vector<double> y = system.start_y();
  std::vector<double> yp(n);
  for (int i = 0; i < n; ++i) {
    y[i] += 0.3 * system.nominal()[i] * std::sin(1.0 + i);
    yp[i] = 0.7 * system.nominal()[i] * std::cos(2.0 + i);
  }
  const double cj = 123.0;
  std::vector<double> values;
  system.jacobian(0.1, y.data(), yp.data(), cj, values);
  Eigen::MatrixXd exact = Eigen::MatrixXd::Zero(n, n);
  for (int col = 0; col < n; ++col) {
    for (auto k = system.column_starts()[col]; k < system.column_starts()[col + 1]; ++k) {
      exact(system.row_indices()[k], col) = values[k];
    }
  }
  std::vector<double> plus(n), minus(n);
  for (int col = 0; col < n; ++col) {
    const double h = 1e-6 * std::max(std::fabs(y[col]), system.nominal()[col]);
    auto perturbed_residual = [&](double sign, std::vector<double>& r) {
      std::vector<double> yy = y, yyp = yp;
      yy[col] += sign * h;
      yyp[col] += sign * cj * h;
      system.residual(0.1, yy.data(), yyp.data(), r.data());
    };
    perturbed_residual(1.0, plus);
    perturbed_residual(-1.0, minus);
    for (int row = 0; row < n; ++row) {
      const double fd = (plus[row] - minus[row]) / (2.0 * h);
      EXPECT_NEAR(exact(row, col), fd,
                  1e-6 * (std::fabs(fd) + exact.row(row).cwiseAbs().maxCoeff()))
          << model_file << " row " << row << " col " << col << " (" << system.variable_name(col)
          << ")";
    }
  }
}

TEST(AssembledJacobian, MassSpringDamper) {
  expect_assembled_jacobian_exact("basics/mass_spring_damper.yaml");
}
TEST(AssembledJacobian, OrificeFill) {
  expect_assembled_jacobian_exact("basics/orifice_fill.yaml");
}
TEST(AssembledJacobian, TwoVolumes) { expect_assembled_jacobian_exact("basics/two_volumes.yaml"); }
// The rigid body's 68 columns go in 32 colours (2 dual passes of 16 instead of 5).
TEST(AssembledJacobian, PassiveTruckWithItsColouredBody) {
  expect_assembled_jacobian_exact("truck/passive_proposed_hpd.yaml");
}

// A coloured component is evaluated in full every so many Jacobians (to catch a branch its
// structure missed): both evaluations give the same matrix, to the last bit, since in a
// colour each row has one variable whose entry can be nonzero.
TEST(AssembledJacobian, ColouredAndFullEvaluationsAgree) {
  const Model model =
      load_model(std::string(HPSIM_SOURCE_DIR) + "/models/truck/passive_proposed_hpd.yaml");
  System system(model);
  std::vector<double> y = system.start_y();
  std::vector<double> yp(system.size());
  for (int i = 0; i < system.size(); ++i) {
    y[i] += 0.1 * system.nominal()[i] * std::sin(3.0 + i);
    yp[i] = 0.2 * system.nominal()[i] * std::cos(1.0 + i);
  }
  std::vector<double> first, values;
  system.jacobian(0.5, y.data(), yp.data(), 50.0, first);
  for (int call = 0; call < 40; ++call) {
    system.jacobian(0.5, y.data(), yp.data(), 50.0, values);
    ASSERT_EQ(values, first) << "call " << call;
  }
}

}  // namespace
}  // namespace hpsim
