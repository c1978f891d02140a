// The component API: what a component declares and how it writes its equations.
//
// A component declares everything in its constructor through a Builder: parameters
// (with unit, default or required, bounds, description), ports, internal variables,
// observables, modes, zero crossings and a sample period. It then implements one
// residual routine, a template over the scalar type:
//
//   template <class S> void residual(Equations<S>& x) const;
//
// which reads port across values and internal variables, adds through contributions
// to its ports' nets and sets one residual per internal variable. hpsim evaluates it
// with double (residual) and with dual numbers (exact local Jacobian).
//
// Built-in and plugin components use exactly this API; see docs/writing-components.md.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "framework/core/domain.hpp"
#include "framework/core/dual.hpp"
#include "framework/core/fluid.hpp"

namespace hpsim {

struct ComponentType;

struct PortId {
  int index = -1;
};
struct VarId {
  int index = -1;
};
struct ObservableId {
  int index = -1;
};
struct ModeId {
  int index = -1;
};
struct ZeroCrossingId {
  int index = -1;
};
struct ObservedInputId {
  int index = -1;
};

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Admissible range of a numeric parameter.
struct Bounds {
  double lower = -kInfinity;
  double upper = kInfinity;
  bool lower_open = false;
  bool upper_open = false;

  static Bounds any() { return {}; }
  static Bounds positive() { return {0.0, kInfinity, true, false}; }
  static Bounds non_negative() { return {0.0, kInfinity, false, false}; }
  static Bounds at_least(double v) { return {v, kInfinity, false, false}; }
  static Bounds closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Bounds open_closed(double lo, double hi) { return {lo, hi, true, false}; }

  bool contains(double v) const;
  // "> 0", ">= 1", "in (0, 1]"; empty when unbounded. Values printed in `unit`.
  std::string to_string(std::string_view unit) const;
};

enum class ParameterKind { kReal, kInteger, kBoolean, kChoice, kText, kRealList };

struct ParameterSpec {
  std::string name;
  ParameterKind kind = ParameterKind::kReal;
  std::string unit;  // SI unit of reals and real lists; "" or "1" when dimensionless
  std::string description;
  bool required = false;
  std::string default_text;  // shown by `describe`
  Bounds bounds;
  std::vector<std::string> choices;  // kChoice
  std::string fluid_key;             // defaults to this property of the netlist's fluid
};

struct ParameterValue {
  double real = 0.0;
  long long integer = 0;
  bool boolean = false;
  std::string text;
  std::vector<double> list;
};

// Where a Builder's parameter values come from: the netlist loader, `describe`, tests.
class ParameterReader {
 public:
  virtual ~ParameterReader() = default;
  // The value the netlist gives for `spec`, converted to SI; std::nullopt if none.
  virtual std::optional<ParameterValue> read(const ParameterSpec& spec) = 0;
  virtual const Fluid& fluid() const = 0;
  // True while only collecting declarations (for `describe`): required parameters
  // then read as a placeholder and checks are skipped.
  virtual bool describing() const { return false; }
  // A file name as the netlist gives it, made usable: relative to the netlist file.
  virtual std::string resolve_path(const std::string& text) const { return text; }
  // Throws a located error about `parameter` (or the component when empty).
  [[noreturn]] virtual void fail(const std::string& parameter, const std::string& message) = 0;
};

enum class PortDirection { kAcausal, kInput, kOutput };

struct PortSpec {
  std::string name;
  Domain domain = Domain::kHydraulic;
  PortDirection direction = PortDirection::kAcausal;
  std::string description;
  bool derivative_used = false;  // the component reads d(across)/dt: the net is differential
  bool imposes_across = false;   // a source, ground or prescribed motion fixes the across value
  bool optional = false;         // may stay unconnected without a warning
  std::optional<double> start;   // start value (or guess) of the net's across variable
  double nominal = 0.0;          // typical magnitude; 0: the domain's
  bool unread = false;           // a signal input these parameters do not read
  // A signal output with no finite value under these parameters: why (see
  // Builder::unavailable_output); empty: available.
  std::string unavailable;
  // A signal's SI unit (Builder::signal_unit): what an output carries, what an input
  // expects. Empty: not declared, so not checked where the net joins ports.
  std::string unit;

  // The SI unit of the across value: the domain's, a signal's declared unit, or "1".
  std::string across_unit() const;
};

struct VariableSpec {
  std::string name;
  std::string unit;
  std::string description;
  bool differential = true;
  double start = 0.0;         // fixed start of a differential variable, guess of an algebraic one
  double nominal = 1.0;       // typical magnitude: scales the absolute tolerance
  bool free_at_rest = false;  // a deflection the static-equilibrium solve may change
  bool kinetic = false;       // a velocity whose equation is a force or torque balance
};

struct NamedSpec {
  std::string name;
  std::string unit;
  std::string description;
};

struct ModeSpec {
  std::string name;
  double initial = 0.0;
  std::string description;
  // A count of incidents (failed solves, clipped commands) that the run summary reports
  // when it is non-zero: see Builder::incident_counter.
  bool incident_counter = false;
};

// A physical range that a port's across value, an internal variable or an observable
// must stay in, like Modelica's assert: an absolute pressure above 0, a tyre load >= 0,
// a stroke within its end stops. The simulator checks every declared range at every
// accepted step; simulation.on_violation says whether leaving it warns or stops the run.
struct RangeSpec {
  enum class Target { kPort, kVariable, kObservable };
  Target target = Target::kObservable;
  int index = -1;  // the port, variable or observable
  Bounds bounds;
  // How far past a bound still counts as inside, in the target's SI unit: what root
  // finding and integration error may leave (a tyre's load at its lift-off event).
  double tolerance = 0.0;
  std::string description;  // why the range exists: "absolute pressure must stay positive"
  // The bounds as `describe` shows them when they depend on parameters ("|z| <= L/2 +
  // stop_tolerance"); empty: the bounds themselves.
  std::string bounds_text;
};

struct SamplePeriod {
  double period = 0.0;  // 0: not sampled
  double offset = 0.0;
};

// Everything a component declared.
struct Declaration {
  std::vector<ParameterSpec> parameters;
  // The value each parameter took (given or its default), in `parameters` order: what a
  // component is rebuilt from when a trim changes one of them (framework/assembly/trim.hpp).
  std::vector<ParameterValue> parameter_values;
  std::vector<PortSpec> ports;
  std::vector<VariableSpec> variables;
  std::vector<NamedSpec> observables;
  std::vector<ModeSpec> modes;
  std::vector<std::string> zero_crossings;
  SamplePeriod sample;
  bool time_events = false;  // next_time_event() may return a finite time
  // Text parameters naming what another component shows ("body.az"): the values a sampled
  // component reads at its sample hits (see Builder::observed_input).
  std::vector<std::string> observed_inputs;
  // Pairs of ports that are one node inside the component (a chamber's many ports).
  std::vector<std::pair<int, int>> internal_connections;
  std::vector<RangeSpec> ranges;

  // What a range is about, for messages and `describe`: "p at port a", "gas_volume".
  std::string range_subject(const RangeSpec& range) const;
  std::string range_unit(const RangeSpec& range) const;

  int find_port(std::string_view name) const;
  int find_variable(std::string_view name) const;
  int find_observable(std::string_view name) const;
  int find_parameter(std::string_view name) const;
};

// Declares a component's interface; passed to its constructor.
class Builder {
 public:
  Builder(ParameterReader& reader, Declaration& declaration)
      : reader_(reader), declaration_(declaration) {}

  // A real parameter in SI. `default_value` empty: required.
  double real(const std::string& name, const std::string& unit, std::optional<double> default_value,
              Bounds bounds, const std::string& description);
  // A real parameter whose default is the netlist fluid's property `fluid_key`.
  double fluid_real(const std::string& name, const std::string& fluid_key, const std::string& unit,
                    Bounds bounds, const std::string& description);
  long long integer(const std::string& name, std::optional<long long> default_value, Bounds bounds,
                    const std::string& description);
  bool boolean(const std::string& name, bool default_value, const std::string& description);
  // One of `choices`; returns the chosen text.
  std::string choice(const std::string& name, const std::vector<std::string>& choices,
                     std::optional<std::string> default_value, const std::string& description);
  std::string text(const std::string& name, std::optional<std::string> default_value,
                   const std::string& description);
  // A text parameter that names a unit ("m", "mm", "bar", "N*m"), checked to be one;
  // "none" (the default) returns "".
  std::string unit_name(const std::string& name, const std::string& description);
  // A required file name, relative to the netlist file that gives it (absolute kept).
  std::string file_path(const std::string& name, const std::string& description);
  // A list of reals in `unit`; empty default allowed.
  std::vector<double> real_list(const std::string& name, const std::string& unit,
                                std::optional<std::vector<double>> default_value, Bounds bounds,
                                const std::string& description);

  PortId port(const std::string& name, Domain domain, const std::string& description);
  PortId signal_input(const std::string& name, const std::string& description,
                      bool optional = false);
  PortId signal_output(const std::string& name, const std::string& description);
  // Port options, applied after declaration.
  // The unit of a signal port's value, any unit of its dimension ("mm" declares m): a net
  // from an output that declares one to an input that declares another dimension is a
  // load-time error, and the port records in it. Empty: none (the default).
  void signal_unit(PortId port, const std::string& unit);
  void uses_across_derivative(PortId port);
  void imposes_across(PortId port);
  void across_start(PortId port, double start);
  void across_nominal(PortId port, double nominal);
  // Ports `a` and `b` are the same node: their nets are merged.
  void connect_internally(PortId a, PortId b);
  // An acausal port that is often left unconnected on purpose (an attachment axis that
  // nothing holds): no "unconnected port" warning for it.
  void optional_port(PortId port) { declaration_.ports.at(port.index).optional = true; }
  // A signal output that has no finite value under these parameters (the rate of a signal
  // that steps): a net that carries it to an input that reads it is a load-time error
  // giving `reason`, which names the parameters to change. Recording it is allowed.
  void unavailable_output(PortId port, const std::string& reason) {
    declaration_.ports.at(port.index).unavailable = reason;
  }
  // A signal input (optional) that these parameters do not read: it may be connected to
  // anything, an unavailable output too.
  void unread_input(PortId port) { declaration_.ports.at(port.index).unread = true; }

  VarId differential(const std::string& name, const std::string& unit, double start, double nominal,
                     const std::string& description);
  VarId algebraic(const std::string& name, const std::string& unit, double guess, double nominal,
                  const std::string& description);
  // Marks a deflection (a spring's extension, a tyre's compression) that the
  // static-equilibrium solve sets so the model starts at rest under its loads.
  void free_at_rest(VarId var) { declaration_.variables.at(var.index).free_at_rest = true; }
  // Marks a velocity whose equation is a force (torque) balance, like a mass's net: the
  // static-equilibrium solve holds it and enforces that balance.
  void kinetic(VarId var) { declaration_.variables.at(var.index).kinetic = true; }
  ObservableId observable(const std::string& name, const std::string& unit,
                          const std::string& description);
  ModeId mode(const std::string& name, double initial, const std::string& description);
  // A mode that counts incidents the component handled but the user should know of (an
  // infeasible QP whose last command was held): starts at 0, raised with
  // Modes::increment in the event and sample handlers, and reported by the run summary
  // (component, name, count, description) when non-zero at the end.
  ModeId incident_counter(const std::string& name, const std::string& description);
  ZeroCrossingId zero_crossing(const std::string& name);
  void sample_period(double period, double offset = 0.0);
  // The usual way to be sampled: parameters `period` (required) and `offset` (0), then
  // sample_period(period, offset). Returns the period.
  double sampled(const std::string& period_description = "sample period");
  // A required text parameter `name` naming an observable, port or variable of another
  // component ("body.az", "front.damper.p_rebound"), resolved like an output when the
  // netlist loads. Its value at each sample hit is Equations::observed_input(id) in
  // on_sample(); only sampled components may declare one.
  ObservedInputId observed_input(const std::string& name, const std::string& description);
  // The physical range of a port's across value, a variable or an observable (see
  // RangeSpec): checked at every accepted step of a run.
  // `bounds_text` is how `describe` shows bounds that depend on parameters.
  void range(PortId port, Bounds bounds, double tolerance, const std::string& description,
             const std::string& bounds_text = "");
  void range(VarId var, Bounds bounds, double tolerance, const std::string& description,
             const std::string& bounds_text = "");
  void range(ObservableId observable, Bounds bounds, double tolerance,
             const std::string& description, const std::string& bounds_text = "");
  // Declares that next_time_event() reports discontinuities in time (steps, tables).
  void time_events() { declaration_.time_events = true; }

  // What `describe` shows as the default of `parameter` when that default is another
  // parameter's value ("precharge") rather than a number of its own.
  void default_shown_as(const std::string& parameter, const std::string& text);

  // A check across parameters ("cracking below saturation pressure"); throws a
  // located error naming `parameter` when `condition` is false.
  void require(bool condition, const std::string& parameter, const std::string& message);

  const Fluid& fluid() const { return reader_.fluid(); }
  bool describing() const { return reader_.describing(); }

 private:
  ParameterValue read_or_default(ParameterSpec spec, const std::optional<ParameterValue>& fallback);
  void check_name_free(const std::string& name);
  void check_bounds(const ParameterSpec& spec, double value);

  ParameterReader& reader_;
  Declaration& declaration_;
};

// Where each port and variable of a component sits in its local vectors. Local
// variables: one per distinct net its ports touch, then its internal variables.
// Local rows: one per distinct net it contributes to (acausal balances and the
// signal outputs it drives), then one per internal variable.
struct LocalLayout {
  std::vector<int> port_var;  // -1: unconnected optional input
  std::vector<int> port_row;  // -1: a signal input (contributes no equation)
  int num_port_vars = 0;
  int num_port_rows = 0;
  int num_internal = 0;
  int num_vars() const { return num_port_vars + num_internal; }
  int num_rows() const { return num_port_rows + num_internal; }
};

// The view of local values a component's residual reads and writes.
template <class S>
class Equations {
 public:
  Equations(const LocalLayout& layout, double time, const S* y, const S* yp, S* residual,
            const double* modes, double* observed)
      : layout_(layout),
        time_(time),
        y_(y),
        yp_(yp),
        residual_(residual),
        modes_(modes),
        observed_(observed) {}

  double time() const { return time_; }
  // The damping `start: settle` adds to each mechanical velocity, 0 outside the settle: a
  // component whose velocity must settle to something else than its start value damps it
  // itself (see vehicle.rigid_body) instead of declaring it kinetic.
  double settling_damping() const { return settling_damping_; }
  void set_settling_damping(double damping) { settling_damping_ = damping; }

  // Across value (pressure, velocity, angular velocity) of the net at `port`.
  const S& across(PortId port) const { return y_[layout_.port_var[port.index]]; }
  const S& across_derivative(PortId port) const { return yp_[layout_.port_var[port.index]]; }
  // Adds what flows from the net into this component at `port` (flow, force, torque).
  void add_through(PortId port, const S& through) {
    residual_[layout_.port_row[port.index]] += through;
  }

  bool connected(PortId port) const { return port.index >= 0 && layout_.port_var[port.index] >= 0; }
  const S& signal(PortId port) const { return y_[layout_.port_var[port.index]]; }
  // Drives the signal at output `port`.
  void set_output(PortId port, const S& value) {
    const int slot = layout_.port_var[port.index];
    residual_[layout_.port_row[port.index]] = y_[slot] - value;
  }

  const S& value(VarId var) const { return y_[layout_.num_port_vars + var.index]; }
  const S& derivative(VarId var) const { return yp_[layout_.num_port_vars + var.index]; }
  // The equation that belongs to internal variable `var`: residual = 0.
  void set_residual(VarId var, const S& residual) {
    residual_[layout_.num_port_rows + var.index] = residual;
  }

  double mode(ModeId mode) const { return modes_[mode.index]; }

  // The value of an observed input (Builder::observed_input) at this sample hit.
  double observed_input(ObservedInputId id) const { return observed_inputs_[id.index]; }
  void set_observed_inputs(const double* values) { observed_inputs_ = values; }

  // True when observables are being recorded: guards the ones that cost extra work.
  bool observing() const { return observed_ != nullptr; }
  // Records an observable; free when not recording.
  void observe(ObservableId id, const S& value) {
    if (observed_ != nullptr) observed_[id.index] = value_of(value);
  }

 private:
  const LocalLayout& layout_;
  double time_;
  const S* y_;
  const S* yp_;
  S* residual_;
  const double* modes_;
  double* observed_;
  const double* observed_inputs_ = nullptr;
  double settling_damping_ = 0.0;
};

using LocalState = Equations<double>;

// Discrete state a component may change in its event and sample handlers.
class Modes {
 public:
  explicit Modes(std::span<double> values) : values_(values) {}
  double operator[](ModeId id) const { return values_[id.index]; }
  void set(ModeId id, double value) { values_[id.index] = value; }
  void increment(ModeId id) { values_[id.index] += 1.0; }

 private:
  std::span<double> values_;
};

// Dual widths the framework evaluates: one pass for small components, chunks of 16
// for larger ones.
using DualSmall = Dual<4>;
using DualLarge = Dual<16>;

class Component {
 public:
  virtual ~Component() = default;

  virtual void evaluate(Equations<double>& x) const = 0;
  virtual void evaluate(Equations<DualSmall>& x) const = 0;
  virtual void evaluate(Equations<DualLarge>& x) const = 0;

  // Values of the declared zero-crossing functions. Each is negative while the component's
  // current modes hold and rises through zero where they must change (a closed valve:
  // dp - p_crack; the same valve open: p_close - dp). hpsim calls on_zero_crossing where
  // IDA finds the rise between steps, and at once after any restart (a sample hit, a time
  // event, another event) that leaves a function positive, until none is: a mode is then
  // never out of step with the state, even when a jump carried the state across.
  virtual void zero_crossings(const LocalState& /*x*/, std::span<double> /*g*/) const {}
  // Called when zero crossing `index` has risen through zero (`direction` is +1).
  virtual void on_zero_crossing(int /*index*/, int /*direction*/, const LocalState& /*x*/,
                                Modes& /*modes*/) const {}
  // Called once at the start, with consistent initial values: sets the modes that
  // depend on the initial state (a valve that starts open).
  virtual void initialize_modes(const LocalState& /*x*/, Modes& /*modes*/) const {}
  // Called at each sample hit of the declared sample period.
  virtual void on_sample(const LocalState& /*x*/, Modes& /*modes*/) const {}
  // The first time after `t` at which the component's equations jump (a step input,
  // a table breakpoint); the solver stops and restarts there. Only called for
  // components that declared Builder::time_events().
  virtual double next_time_event(double /*t*/) const { return kInfinity; }

  const Declaration& declaration() const { return declaration_; }

 private:
  friend std::unique_ptr<Component> construct_component(const ComponentType&, ParameterReader&);
  Declaration declaration_;
};

// Implements the virtual evaluate() overloads from Derived::residual<S>().
template <class Derived>
class ComponentBase : public Component {
 public:
  void evaluate(Equations<double>& x) const final { derived().residual(x); }
  void evaluate(Equations<DualSmall>& x) const final { derived().residual(x); }
  void evaluate(Equations<DualLarge>& x) const final { derived().residual(x); }

 private:
  const Derived& derived() const { return static_cast<const Derived&>(*this); }
};

}  // namespace hpsim
