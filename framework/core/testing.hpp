// Test support for component authors: one component on its own, every port open,
// its residual evaluated at chosen local values, its exact Jacobian compared with
// central finite differences.
//
//   hpsim::ComponentHarness orifice("hydraulic.turbulent_orifice", {{"diameter", "1 mm"}});
//   orifice.randomize(42);
//   EXPECT_LT(orifice.jacobian_error(), 1e-6);
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "framework/core/registry.hpp"

namespace hpsim {

class ComponentHarness {
 public:
  // Parameters are netlist text ("1 mm"); required ones not given get a value inside
  // their bounds.
  explicit ComponentHarness(const std::string& type,
                            const std::map<std::string, std::string>& parameters = {},
                            const Fluid& fluid = {});

  const Component& component() const { return *component_; }
  const Declaration& declaration() const { return component_->declaration(); }
  const LocalLayout& layout() const { return layout_; }

  // Local values: one entry per port (its net's across value), then the internal
  // variables. Start values at construction.
  std::vector<double> y, yp, modes;
  double time = 0.0;

  int port_slot(const std::string& port) const;
  int variable_slot(const std::string& variable) const;

  // Sets every local value to start + spread * nominal * uniform(-1, 1), and the
  // derivatives to nominal * uniform(-1, 1) (per unit time), from a seeded generator.
  void randomize(std::uint32_t seed, double spread = 1.0);

  std::vector<double> residual() const;
  double observable(const std::string& name) const;
  // dF/dy + cj dF/dy' from the dual-number evaluation hpsim uses.
  Eigen::MatrixXd jacobian(double cj) const;
  // The same by central differences.
  Eigen::MatrixXd finite_difference_jacobian(double cj) const;
  // max (|J - J_fd| - roundoff) / (|J_fd| + row scale) over both cj = 0 and cj = 1. The
  // row scale, 1e-6 of the row's largest entry, keeps entries that cancel to nothing out;
  // the roundoff is the difference quotient's own, from the size of the row's terms.
  double jacobian_error() const;

 private:
  std::vector<double> residual_at(const std::vector<double>& values,
                                  const std::vector<double>& rates) const;

  std::unique_ptr<Component> component_;
  LocalLayout layout_;
  std::vector<double> nominal_;
  std::vector<double> start_;
};

}  // namespace hpsim
