#include "framework/core/testing.hpp"

#include <fmt/format.h>

#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include "framework/core/local_jacobian.hpp"
#include "framework/core/units.hpp"

namespace hpsim {

namespace {

// Parameters from a map of netlist text; required ones not given get a value inside
// their bounds, so any registered type can be built for a test.
class HarnessReader final : public ParameterReader {
 public:
  HarnessReader(const std::map<std::string, std::string>& parameters, const Fluid& fluid)
      : parameters_(parameters), fluid_(fluid) {}

  std::optional<ParameterValue> read(const ParameterSpec& spec) override {
    auto given = parameters_.find(spec.name);
    if (given == parameters_.end()) {
      if (!spec.required) return std::nullopt;
      return placeholder(spec);
    }
    const std::string& text = given->second;
    ParameterValue value;
    switch (spec.kind) {
      case ParameterKind::kReal:
        value.real = parse_value_as(text, spec.unit);
        break;
      case ParameterKind::kInteger:
        value.integer = std::stoll(text);
        break;
      case ParameterKind::kBoolean:
        value.boolean = text == "true";
        break;
      case ParameterKind::kChoice:
      case ParameterKind::kText:
        value.text = text;
        break;
      case ParameterKind::kRealList: {
        std::string items = text;
        for (char& c : items) {
          if (c == '[' || c == ']' || c == ',') c = ' ';
        }
        std::istringstream stream(items);
        for (std::string item; stream >> item;)
          value.list.push_back(parse_value_as(item, spec.unit));
        break;
      }
    }
    return value;
  }

  const Fluid& fluid() const override { return fluid_; }

  [[noreturn]] void fail(const std::string& parameter, const std::string& message) override {
    throw std::invalid_argument(parameter + ": " + message);
  }

 private:
  static ParameterValue placeholder(const ParameterSpec& spec) {
    ParameterValue value;
    double inside = 1.0;
    if (std::isfinite(spec.bounds.lower) && inside <= spec.bounds.lower)
      inside = spec.bounds.lower + 1.0;
    if (std::isfinite(spec.bounds.upper) && inside >= spec.bounds.upper) {
      inside = std::isfinite(spec.bounds.lower) ? 0.5 * (spec.bounds.lower + spec.bounds.upper)
                                                : spec.bounds.upper - 1.0;
    }
    value.real = inside;
    value.integer = static_cast<long long>(inside);
    value.list = {0.0, 1.0};
    if (!spec.choices.empty()) value.text = spec.choices.front();
    return value;
  }

  const std::map<std::string, std::string>& parameters_;
  const Fluid& fluid_;
};

}  // namespace

ComponentHarness::ComponentHarness(const std::string& type,
                                   const std::map<std::string, std::string>& parameters,
                                   const Fluid& fluid) {
  const ComponentType* component_type = Registry::instance().find(type);
  if (component_type == nullptr) throw std::invalid_argument("unknown component type " + type);
  HarnessReader reader(parameters, fluid);
  component_ = construct_component(*component_type, reader);
  const Declaration& d = component_->declaration();
  for (const PortSpec& port : d.ports) {
    layout_.port_var.push_back(layout_.num_port_vars++);
    layout_.port_row.push_back(port.direction == PortDirection::kInput ? -1
                                                                       : layout_.num_port_rows++);
    const DomainInfo& info = domain_info(port.domain);
    start_.push_back(port.start.value_or(info.across_start));
    nominal_.push_back(port.nominal > 0.0 ? port.nominal : info.across_nominal);
  }
  layout_.num_internal = static_cast<int>(d.variables.size());
  for (const VariableSpec& variable : d.variables) {
    start_.push_back(variable.start);
    nominal_.push_back(variable.nominal);
  }
  y = start_;
  yp.assign(y.size(), 0.0);
  for (const ModeSpec& mode : d.modes) modes.push_back(mode.initial);
}

int ComponentHarness::port_slot(const std::string& port) const {
  const int index = declaration().find_port(port);
  if (index < 0) throw std::invalid_argument("no port " + port);
  return layout_.port_var[index];
}

int ComponentHarness::variable_slot(const std::string& variable) const {
  const int index = declaration().find_variable(variable);
  if (index < 0) throw std::invalid_argument("no variable " + variable);
  return layout_.num_port_vars + index;
}

void ComponentHarness::randomize(std::uint32_t seed, double spread) {
  std::mt19937 generator(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (std::size_t j = 0; j < y.size(); ++j) {
    y[j] = start_[j] + spread * nominal_[j] * uniform(generator);
    yp[j] = nominal_[j] * uniform(generator);
  }
}

std::vector<double> ComponentHarness::residual() const { return residual_at(y, yp); }

std::vector<double> ComponentHarness::residual_at(const std::vector<double>& values,
                                                  const std::vector<double>& rates) const {
  std::vector<double> r(layout_.num_rows(), 0.0);
  Equations<double> equations(layout_, time, values.data(), rates.data(), r.data(), modes.data(),
                              nullptr);
  component_->evaluate(equations);
  return r;
}

double ComponentHarness::observable(const std::string& name) const {
  const int index = declaration().find_observable(name);
  if (index < 0) throw std::invalid_argument("no observable " + name);
  std::vector<double> r(layout_.num_rows(), 0.0);
  std::vector<double> observed(declaration().observables.size(), std::nan(""));
  Equations<double> equations(layout_, time, y.data(), yp.data(), r.data(), modes.data(),
                              observed.data());
  component_->evaluate(equations);
  return observed[index];
}

Eigen::MatrixXd ComponentHarness::jacobian(double cj) const {
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(layout_.num_rows(), layout_.num_vars());
  auto add = [&](int row, int var, double value) { j(row, var) += value; };
  if (layout_.num_vars() <= 4) {
    std::vector<DualSmall> ys(y.size()), yps(y.size()), rs(layout_.num_rows());
    evaluate_local_jacobian(*component_, layout_, time, y.data(), yp.data(), modes.data(), cj, ys,
                            yps, rs, add);
  } else {
    std::vector<DualLarge> ys(y.size()), yps(y.size()), rs(layout_.num_rows());
    evaluate_local_jacobian(*component_, layout_, time, y.data(), yp.data(), modes.data(), cj, ys,
                            yps, rs, add);
  }
  return j;
}

Eigen::MatrixXd ComponentHarness::finite_difference_jacobian(double cj) const {
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(layout_.num_rows(), layout_.num_vars());
  std::vector<double> values = y;
  std::vector<double> rates = yp;
  // Perturbs entry `index` of `perturbed` (values or rates) and adds the difference quotient.
  auto column = [&](std::vector<double>& perturbed, std::size_t index, double weight, int col) {
    const double original = perturbed[index];
    // About the cube root of the machine epsilon: the best step of a central difference.
    const double step = 6e-6 * std::max(std::fabs(original), nominal_[index]);
    perturbed[index] = original + step;
    const std::vector<double> plus = residual_at(values, rates);
    perturbed[index] = original - step;
    const std::vector<double> minus = residual_at(values, rates);
    perturbed[index] = original;
    for (int row = 0; row < layout_.num_rows(); ++row) {
      j(row, col) += weight * (plus[row] - minus[row]) / (2.0 * step);
    }
  };
  for (int var = 0; var < layout_.num_vars(); ++var) {
    column(values, static_cast<std::size_t>(var), 1.0, var);
    if (cj != 0.0) column(rates, static_cast<std::size_t>(var), cj, var);
  }
  return j;
}

double ComponentHarness::jacobian_error() const {
  double worst = 0.0;
  for (double cj : {0.0, 1.0}) {
    const Eigen::MatrixXd exact = jacobian(cj);
    const Eigen::MatrixXd approximate = finite_difference_jacobian(cj);
    for (int row = 0; row < exact.rows(); ++row) {
      const double row_scale = 1e-6 * approximate.row(row).cwiseAbs().maxCoeff() + 1e-300;
      // The size of the terms summed in this row, and from it the roundoff of a
      // difference quotient over each column's step.
      double term_size = 0.0;
      for (int col = 0; col < exact.cols(); ++col) {
        const double size =
            std::max(std::max(std::fabs(y[col]), std::fabs(yp[col])), nominal_[col]);
        term_size = std::max(term_size, std::fabs(approximate(row, col)) * size);
      }
      for (int col = 0; col < exact.cols(); ++col) {
        const double step = 6e-6 * std::max(std::fabs(y[col]), nominal_[col]);
        const double roundoff = 100.0 * std::numeric_limits<double>::epsilon() * term_size / step;
        const double error =
            std::max(0.0, std::fabs(exact(row, col) - approximate(row, col)) - roundoff) /
            (std::fabs(approximate(row, col)) + row_scale);
        worst = std::max(worst, error);
      }
    }
  }
  return worst;
}

}  // namespace hpsim
