// What the integrator reports when a run fails: the time, IDA's error, the variables and
// components most responsible, and a hint for the likely cause.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <ida/ida.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <numeric>
#include <string>
#include <vector>

#include "solvers/integrator.hpp"
#include "solvers/linearize.hpp"
#include "solvers/serial_vector.hpp"

namespace hpsim::solvers_detail {

namespace {

std::string flag_name(int flag) {
  char* name = IDAGetReturnFlagName(flag);
  std::string text = name != nullptr ? name : fmt::format("flag {}", flag);
  std::free(name);
  return text;
}

std::string hint_for(int flag) {
  switch (flag) {
    case IDA_TOO_MUCH_WORK:
      return "the step size collapsed or the run is long: raise simulation.max_steps, or look "
             "for a fast oscillation or chattering switch in the variables above";
    case IDA_ERR_FAIL:
    case IDA_CONV_FAIL:
      return "the step size fell below its minimum: look for a discontinuity without an event, "
             "a parameter that makes the model far stiffer than intended, or an inconsistent "
             "state in the variables above";
    case IDA_LSETUP_FAIL:
    case IDA_LSOLVE_FAIL:
      return "the Jacobian is singular: a net with no capacitance and no flow path, a mass-less "
             "node, or a loop of imposed across values (DAE index > 1)";
    case IDA_RES_FAIL:
    case IDA_REP_RES_ERR:
      return "a residual could not be evaluated (see the component named above)";
    case IDA_NO_RECOVERY:
    case IDA_FIRST_RES_FAIL:
    case IDA_CONSTR_FAIL:
    case IDA_LINESEARCH_FAIL:
      return "no consistent initial state was found: check start values against the "
             "constraints (imposed pressures and motions, algebraic loops)";
    default:
      return "check the model's parameters and start values";
  }
}

}  // namespace

void Integrator::fail_chattering(double t, const std::vector<int>& found) {
  std::vector<std::string> crossings;
  for (std::size_t i = 0; i < found.size(); ++i) {
    if (found[i] != 0) crossings.push_back(system_.zero_crossing_name(static_cast<int>(i)));
  }
  const std::string names = fmt::format("{}", fmt::join(crossings, ", "));
  throw SimulationError(
      fmt::format(
          "simulation failed at t = {:.9g} s: more than {} events at one instant (chattering) in "
          "zero crossing(s) {}\nhint: add hysteresis to the switching component, or check that its "
          "mode change moves the zero-crossing function away from zero",
          t, kMaxEventsAtOneInstant, names),
      t, crossings);
}

void Integrator::fail(int flag, const std::string& stage) {
  sunrealtype t_now = settings_.t_start;
  IDAGetCurrentTime(ida_.get(), &t_now);
  if (data_.exception) {
    try {
      std::rethrow_exception(data_.exception);
    } catch (const ComponentError& error) {
      // The component names the time it was evaluated at; IDA's is the last step.
      throw SimulationError(
          fmt::format(
              "simulation failed during {}: {}\n  (the last accepted step was at t = {:.9g} s)",
              stage, error.what(), t_now),
          t_now, {});
    }
  }
  std::string text =
      fmt::format("simulation failed at t = {:.9g} s during {}: {}", t_now, stage, flag_name(flag));
  // A non-finite value is the cause whatever IDA's flag says: it goes first.
  std::vector<std::string> culprits;
  const auto& bad = system_.first_non_finite();
  if (bad) {
    culprits.push_back(bad->component);
    text +=
        bad->column.empty()
            ? fmt::format("\n  non-finite residual at t = {:.9g} s in component '{}' ({})",
                          bad->time, bad->component, bad->row)
            : fmt::format(
                  "\n  non-finite Jacobian entry at t = {:.9g} s in component '{}': d({})/d({})",
                  bad->time, bad->component, bad->row, bad->column);
  }
  if (!data_.last_ida_message.empty()) text += "\n  IDA: " + data_.last_ida_message;
  text += largest_errors(culprits);
  for (const RangeViolation& violation : range_checks_.violations())
    text += "\n  earlier, outside its physical range: " + violation.message();
  const std::vector<double> y(y_data(), y_data() + system_.size());
  const std::vector<double> yp(yp_data(), yp_data() + system_.size());
  const std::string unconnected = unconnected_ports();
  if (!unconnected.empty()) {
    text += "\n  ports connected to nothing (zero " + unconnected;
  }
  double step = 0.0;
  IDAGetCurrentStep(ida_.get(), &step);
  const double resolution = 1e3 * time_resolution(t_now);
  if (bad) {
    text +=
        "\nhint: a component computed a value that is not a number (a square root or power of "
        "a negative value, a division by zero): look at its parameters and at the state named "
        "above; a physical-range warning before the failure usually shows how it got there";
  } else if (const auto singular = singular_unknowns(system_, t_now, y, yp)) {
    text += "\n  " + *singular;
    text +=
        "\nhint: a net or circuit that has no storage and nothing imposing its value (a "
        "pressure no volume, tank or source holds; a velocity no mass or ground holds), or "
        "two components fixing the same unknown: add the missing element or remove the extra "
        "one";
  } else if ((flag == IDA_CONV_FAIL || flag == IDA_ERR_FAIL || flag == IDA_TOO_MUCH_WORK) &&
             step > 0.0 && step <= resolution) {
    text += fmt::format(
        "\nhint: at t = {:.6g} s a double resolves time only to about {:.3g} s, and the step "
        "the model needs ({:.3g} s) is below that: run over a shorter span, or start it "
        "nearer t = 0 (t_start)",
        t_now, time_resolution(t_now), step);
  } else if (flag == IDA_TOO_MUCH_WORK && step > 0.0 &&
             settings_.output_interval / step > 0.5 * static_cast<double>(settings_.max_steps)) {
    text += fmt::format(
        "\nhint: at the step size the model needs here ({:.3g} s) one output interval "
        "({:.3g} s) takes about {:.3g} steps, more than max_steps = {}: record more often "
        "(output_interval), or raise simulation.max_steps",
        step, settings_.output_interval, settings_.output_interval / step, settings_.max_steps);
  } else if (!unconnected.empty()) {
    text +=
        "\nhint: an open port carries no flow, force or torque; a component that needs one "
        "there (a spring whose far end moves with nothing, a cylinder chamber with no fluid "
        "path) leaves the DAE without a solution: connect the ports above, or declare the "
        "ones meant to stay open";
  } else {
    text += "\nhint: " + hint_for(flag);
  }
  throw SimulationError(text, t_now, culprits);
}

// "flow, force or torque): 'spring.b', 'cyl.rebound'", or "" when every port is connected.
std::string Integrator::unconnected_ports() const {
  std::string names;
  for (const UnconnectedPort& open : system_.unconnected_ports()) {
    names += fmt::format("{}'{}'", names.empty() ? "" : ", ",
                         system_.model().port_name(PortRef{open.component, open.port}));
  }
  return names.empty() ? names : "flow, force or torque): " + names;
}

// The variables with the largest weighted local error estimate.
std::string Integrator::largest_errors(std::vector<std::string>& culprits) {
  const int n = system_.size();
  const UniqueVector errors(new_serial_vector(n, context_.get()));
  std::string text;
  if (IDAGetErrWeights(ida_.get(), weights_.get()) == IDA_SUCCESS &&
      IDAGetEstLocalErrors(ida_.get(), errors.get()) == IDA_SUCCESS) {
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    auto weighted = [&](int i) {
      return std::fabs(N_VGetArrayPointer(errors.get())[i] * N_VGetArrayPointer(weights_.get())[i]);
    };
    std::sort(order.begin(), order.end(), [&](int a, int b) { return weighted(a) > weighted(b); });
    const int shown = std::min(n, 5);
    if (shown > 0 && weighted(order[0]) > 0) {
      text += "\n  largest weighted local errors:";
      for (int k = 0; k < shown && weighted(order[k]) > 0; ++k) {
        const int i = order[k];
        const std::string owner = system_.variable_owner(i);
        culprits.push_back(system_.variable_name(i));
        text += fmt::format("\n    {:.3g}  {}{} = {:.6g}", weighted(i), system_.variable_name(i),
                            owner.empty() ? "" : " (component '" + owner + "')", y_data()[i]);
      }
    }
  }
  return text;
}

}  // namespace hpsim::solvers_detail
