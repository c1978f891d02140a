// Every registered component's exact Jacobian against central finite differences, and
// the assembled sparse Jacobian of whole models against differences of the residual.
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "framework/netlist.hpp"
#include "framework/registry.hpp"
#include "framework/system.hpp"
#include "framework/testing.hpp"

namespace hpsim {
namespace {

using Parameters = std::map<std::string, std::string>;

// Parameter sets that reach every branch a type has; types not listed are built
// with their defaults and in-bounds placeholders.
const std::map<std::string, std::vector<Parameters>>& variants() {
  static const std::map<std::string, std::vector<Parameters>> table = {
      {"translational.prescribed_motion",
       {{{"kind", "sine"}, {"amplitude", "0.05 m"}, {"frequency", "2 Hz"}},
        {{"kind", "step"}, {"height", "0.1 m"}, {"time", "0.2 s"}, {"rise_time", "1 s"}},
        {{"kind", "table"}, {"times", "[0, 1, 2]"}, {"values", "[0, 0.3, 0.1]"}}}},
      {"signal.relay", {{{"on_threshold", "1"}, {"off_threshold", "-1"}}}},
      {"signal.table", {{{"times", "[0, 1, 2]"}, {"values", "[0, 2, -1]"}}}},
      {"hydraulic.turbulent_orifice", {{{"diameter", "1 mm"}}, {{"diameter", "1 mm"},
                                                                {"transition_pressure", "10 Pa"}}}},
  };
  return table;
}

TEST(ComponentJacobian, EveryRegisteredTypeMatchesFiniteDifferences) {
  int checked = 0;
  for (const ComponentType* type : Registry::instance().all()) {
    std::vector<Parameters> parameter_sets = {{}};
    if (auto found = variants().find(type->name); found != variants().end()) {
      parameter_sets = found->second;
    }
    for (const Parameters& parameters : parameter_sets) {
      ComponentHarness harness(type->name, parameters);
      for (std::uint32_t seed = 1; seed <= 5; ++seed) {
        harness.randomize(seed);
        harness.time = 0.37 * seed;
        EXPECT_LT(harness.jacobian_error(), 1e-5)
            << type->name << " seed " << seed << "\nexact:\n"
            << harness.jacobian(1.0) << "\nfinite differences:\n"
            << harness.finite_difference_jacobian(1.0);
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, static_cast<int>(Registry::instance().all().size()));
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
  const Model model = load_model(std::string(HPSIM_SOURCE_DIR) + "/models/basics/" + model_file);
  System system(model);
  const int n = system.size();
  std::vector<double> y = system.start_y();
  std::vector<double> yp(n);
  for (int i = 0; i < n; ++i) {
    y[i] += 0.3 * system.nominal()[i] * std::sin(1.0 + i);
    yp[i] = 0.7 * system.nominal()[i] * std::cos(2.0 + i);
  }
  const double cj = 123.0;
  std::vector<double> values(system.nonzeros());
  system.jacobian(0.1, y.data(), yp.data(), cj, values.data());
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
      EXPECT_NEAR(exact(row, col), fd, 1e-6 * (std::fabs(fd) + exact.row(row).cwiseAbs().maxCoeff()))
          << model_file << " row " << row << " col " << col << " (" << system.variable_name(col) << ")";
    }
  }
}

TEST(AssembledJacobian, MassSpringDamper) { expect_assembled_jacobian_exact("mass_spring_damper.yaml"); }
TEST(AssembledJacobian, OrificeFill) { expect_assembled_jacobian_exact("orifice_fill.yaml"); }
TEST(AssembledJacobian, TwoVolumes) { expect_assembled_jacobian_exact("two_volumes.yaml"); }

}  // namespace
}  // namespace hpsim
