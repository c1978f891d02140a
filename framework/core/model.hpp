// A loaded netlist: component instances, nets, outputs and simulation settings.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "framework/core/component.hpp"
#include "framework/core/expression.hpp"
#include "framework/core/registry.hpp"
#include "framework/core/units.hpp"

namespace hpsim {

struct SourceLocation {
  std::string file;
  int line = 0;                   // 1-based; 0: unknown
  int column = 0;                 // 1-based
  std::string to_string() const;  // "file:line:column"
};

// A user-facing error in a model: bad netlist, bad parameter, bad connection.
// what() is the whole message, starting with the location.
class ModelError : public std::runtime_error {
 public:
  ModelError(const SourceLocation& where, const std::string& message);
  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

// What an output reads: a port's across value, an observable, an internal variable, or an
// expression over such items (an output's `value:`).
enum class OutputSource { kAcross, kObservable, kVariable, kExpression };

struct Output {
  std::string name;
  std::string unit;    // as recorded: the SI unit, or the display unit the netlist asked for
  int component = -1;  // -1 for an expression
  OutputSource source = OutputSource::kObservable;
  int index = -1;  // port, observable or variable index
  SourceLocation location;
  double scale = 1.0;  // the SI value of one `unit`: a recorded value is SI / scale
  // kExpression: the expression, and the item behind each of its items() in that order.
  std::shared_ptr<const ItemExpression> expression{};
  std::vector<Output> operands{};
};

struct ComponentInstance {
  std::string name;  // qualified: "front_left.damper"
  const ComponentType* type = nullptr;
  std::unique_ptr<Component> component;
  SourceLocation location;
  // What each of its Declaration::observed_inputs names, resolved by the loader.
  std::vector<Output> observed_inputs;
};

struct PortRef {
  int component = -1;
  int port = -1;
};

struct Net {
  std::vector<PortRef> ports;
  SourceLocation location;
};

// What a run does when a variable leaves its component's physical range.
enum class ViolationPolicy {
  kWarn,   // report each variable once when it first leaves, go on, summarize at the end
  kError,  // stop with that message (no output kept)
};

struct SimulationSettings {
  double t_start = 0.0;
  double t_end = 1.0;
  double output_interval = 0.0;  // 0: (t_end - t_start) / 500
  double rtol = 1e-6;
  double atol = 1e-6;                  // relative to each variable's nominal magnitude
  double max_step = 0.0;               // 0: no limit
  double initial_step = 0.0;           // 0: chosen by IDA
  long long max_steps = 100000;        // per output interval
  double max_wall = 0.0;               // s of wall time for the run; 0: no limit
  std::string linear_solver = "auto";  // auto | klu | dense
  int klu_ordering = 0;                // KLU's fill-reducing ordering: 0 AMD, 1 COLAMD, 2 natural
  bool start_at_equilibrium = false;   // start: equilibrium -> static solve before t_start
  bool start_settled = false;          // start: settle -> damped pseudo-transient first
  double settle_time = 1000.0;         // s of pseudo-time at most (steps grow as it settles)
  double settle_damping = 1e5;         // N s/m (N m s/rad) added to every mechanical velocity
  ViolationPolicy on_violation = ViolationPolicy::kWarn;  // physical-range violations
  double max_rows = 1e8;  // output rows a run may write; more is refused before it starts
};

// A `trim:` section (docs/netlist-format.md): parameters the start procedure solves so
// that the model rests with the named states (or observables) at the given values.
struct TrimEffect {
  int component = -1;
  int parameter = -1;  // index into the component's declared parameters (a real one)
  double slope = 0.0;  // d parameter / d unknown, both in SI
};

struct TrimUnknown {
  std::string name;    // qualified like a --set name: "truck.level_a", "spring.preload"
  std::string unit;    // the unit its value is shown in ("m", "N", "1")
  double value = 0.0;  // as loaded (SI): the solve's first guess
  SourceLocation location;
  // The component parameters it acts on; each is linear in the unknowns.
  std::vector<TrimEffect> effects;
};

struct TrimTarget {
  std::string name;  // as written, qualified: "truck.body.pitch"
  Output source;     // the state, port or observable held at `value`
  double value = 0.0;
  SourceLocation location;
};

// What a trim solved: an unknown's name, value (SI) and unit.
struct TrimmedValue {
  std::string name;
  double value = 0.0;
  std::string unit;
};

// A signal held at a value while the trim is solved: a vehicle trimmed on level ground
// holds the roads under its wheels at 0.
struct TrimHold {
  std::string name;  // as written, qualified: "truck.corner1.wheel.road.y"
  Output source;     // a signal output port
  double value = 0.0;
  SourceLocation location;
};

struct Trim {
  std::vector<TrimUnknown> unknowns;
  std::vector<TrimTarget> targets;
  std::vector<TrimHold> holds;
  SourceLocation location;  // of the first `trim:` section
  bool empty() const { return unknowns.empty(); }
};

// A subsystem instance as loaded: what `hpsim check -v` shows of the flattened model.
struct SubsystemInstance {
  std::string name;  // qualified: "front_left.damper"
  std::string file;
  SourceLocation location;  // its entry in the instantiating file
  // Its parameters: Model::parameters[first_parameter, first_parameter + parameter_count).
  std::size_t first_parameter = 0;
  std::size_t parameter_count = 0;
  // Each port and the component ports it stands for.
  std::vector<std::pair<std::string, std::vector<PortRef>>> ports;
};

// A parameter of the netlist (its `parameters:` and `include_parameters:` files) or of a
// subsystem instance's file, under the name `--set` replaces it by.
struct ModelParameter {
  std::string name;               // qualified: "k_s", "damper.precharge"
  std::string text;               // as written, or as --set or the instance gave it
  std::optional<Quantity> value;  // SI; empty for a word ("filtered_noise")
  std::string comment;            // what the file says of it on its line ("sprung mass")
  SourceLocation location;        // where its value comes from
};

struct Model {
  std::string name;
  std::string file;
  Fluid fluid;
  std::vector<ComponentInstance> components;
  std::vector<Net> nets;  // declared connections; unconnected ports get their own net
  std::vector<Output> outputs;
  SimulationSettings settings;
  Trim trim;
  std::vector<SubsystemInstance> subsystems;  // in load order, outer before inner
  // In load order: the top level's first, then each subsystem instance's.
  std::vector<ModelParameter> parameters;

  // Index of the component called `name`, or -1.
  int find_component(const std::string& name) const;
  // "body.p" for diagnostics.
  std::string port_name(const PortRef& ref) const;

 private:
  mutable std::unordered_map<std::string, int> component_index_;  // rebuilt when stale
};

}  // namespace hpsim
