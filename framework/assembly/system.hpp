// The assembled DAE F(t, y, y') = 0 of a model.
//
// Unknowns: one across variable per net (nets first), then every component's internal
// variables. Rows: one per net (the balance "sum of through = 0" of an acausal net, or
// the driver's equation of a signal net), then one per internal variable. The
// Jacobian dF/dy + cj dF/dy' is assembled in compressed sparse columns from each
// component's exact local block; its pattern is the union of those blocks.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/core/model.hpp"

namespace hpsim {

// A non-finite residual or Jacobian entry: where it first appeared.
struct NonFiniteResidual {
  double time = 0.0;
  std::string component;
  std::string row;
  std::string column;  // a Jacobian entry's unknown; empty for a residual
};

// A component's code threw (a residual, an event or sample handler): what() names the
// component, its type, the stage and the time, then the exception's own message.
class ComponentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One declared physical range of one component instance (see RangeSpec), as the
// simulator checks it.
struct RangeCheck {
  int component = -1;
  RangeSpec range;
  int unknown = -1;  // the unknown it reads directly; -1 for an observable
};

// A port that no connection names: its through variable is zero.
struct UnconnectedPort {
  int component = -1;
  int port = -1;
};

class System {
 public:
  // `model` must outlive the System.
  explicit System(const Model& model);

  int size() const { return static_cast<int>(start_y_.size()); }
  int num_nets() const { return static_cast<int>(nets_.size()); }
  const Model& model() const { return model_; }

  const std::vector<double>& start_y() const { return start_y_; }
  const std::vector<double>& start_yp() const { return start_yp_; }
  // 1 for differential unknowns, 0 for algebraic ones (IDA's id vector).
  const std::vector<double>& differential() const { return differential_; }
  const std::vector<double>& nominal() const { return nominal_; }
  // "pressure at [v1.a, o1.b]" or "body.x"; the component that owns it ("" for a net).
  std::string variable_name(int index) const;
  // The SI unit of unknown `index`: a net's across unit, or the variable's declared one.
  std::string variable_unit(int index) const;
  // "balance of pressure at [v1.a, o1.b]" or "equation of body.x": what row `row` says.
  std::string row_name(int row) const;
  // The domain of net `index` (index < num_nets()).
  Domain net_domain(int index) const { return nets_[index].domain; }
  // True for deflections the static-equilibrium solve may change.
  bool free_at_rest(int index) const { return free_at_rest_[index]; }
  // True for internal velocities whose equation is a force or torque balance.
  bool kinetic(int index) const { return kinetic_[index]; }
  std::string variable_owner(int index) const;

  // Residual at (t, y, y'). Returns false if a component produced a non-finite value;
  // first_non_finite() then says which.
  bool residual(double t, const double* y, const double* yp, double* r);
  // The residual component by component through local buffers, recording the first
  // non-finite value: the slow path that names the culprit.
  bool residual_checked(double t, const double* y, const double* yp, double* r);
  // CSC values of dF/dy + cj dF/dy' in the pattern below, into `values` (resized to
  // nonzeros()). Returns false if an entry is not finite; first_non_finite() then names
  // the component and the entry. An entry outside the pattern that turns out nonzero (a
  // branch of a component's law the detection did not see) grows the pattern, and
  // pattern_version() changes: a caller that keeps the pattern must take the new one.
  bool jacobian(double t, const double* y, const double* yp, double cj,
                std::vector<double>& values);
  // Changes whenever the pattern grows.
  int pattern_version() const { return pattern_version_; }
  const std::vector<std::int64_t>& column_starts() const { return column_starts_; }
  const std::vector<std::int64_t>& row_indices() const { return row_indices_; }
  std::size_t nonzeros() const { return row_indices_.size(); }
  const std::optional<NonFiniteResidual>& first_non_finite() const { return first_non_finite_; }
  // Forgets it: a failed attempt the solver recovered from by restarting.
  void clear_non_finite() { first_non_finite_.reset(); }

  // Discrete state and events.
  std::vector<double>& modes() { return modes_; }
  int num_zero_crossings() const { return num_zero_crossings_; }
  void zero_crossings(double t, const double* y, const double* yp, double* g);
  // `found[i]` is +1/-1 for a zero crossing that rose/fell, 0 otherwise.
  void handle_zero_crossings(double t, const double* y, const double* yp, const int* found);
  // Lets every component set its modes from the initial state; true if any changed.
  bool initialize_modes(double t, const double* y, const double* yp);
  // The name of zero crossing `index` ("relay.upper"), for diagnostics.
  std::string zero_crossing_name(int index) const;
  // The component that owns zero crossing `index`.
  int zero_crossing_component(int index) const { return zero_crossing_owner_[index]; }
  // True when component `c` has the same modes in `modes` (a copy of modes()) as now.
  bool same_modes(int component, const std::vector<double>& modes) const;

  // Physical ranges: one check per declared range (a range on a net's across value that
  // another component already declares the same is checked once).
  const std::vector<RangeCheck>& range_checks() const { return range_checks_; }
  // The value each check reads at (t, y, y'), in range_checks() order.
  void range_values(double t, const double* y, const double* yp, double* values);
  // "component 'tyre' (vehicle.tyre_vertical)"
  std::string component_label(int component) const;

  // Ports that no connection names and that are not optional (see Builder::optional_port).
  const std::vector<UnconnectedPort>& unconnected_ports() const { return unconnected_; }
  // One warning per unconnected port: "file:line:col: component 'spring' (translational.
  // spring): port 'b' is connected to nothing (its force is zero)".
  std::vector<std::string> unconnected_port_warnings() const;
  // Incident counters (Builder::incident_counter) and their values now.
  struct Incident {
    int component = -1;
    const ModeSpec* spec = nullptr;
    double count = 0.0;
  };
  std::vector<Incident> incidents() const;

  struct SampleGroup {
    double period = 0.0;
    double offset = 0.0;
    std::vector<int> components;  // in netlist order
  };
  const std::vector<SampleGroup>& sample_groups() const { return sample_groups_; }
  // The order of sampled components at one instant: a component reading (through
  // continuous signal blocks) what another sampled component outputs has a higher rank,
  // and runs after the solver has made the signals consistent with the lower ranks'
  // new outputs. In a cycle of sampled components the first in netlist order runs first.
  int sample_rank(int component) const { return sample_rank_[component]; }
  // Runs on_sample() of `components`, in the given order, with their observed inputs.
  void run_samples(const std::vector<int>& components, double t, const double* y, const double* yp);
  // `y` with every signal net re-evaluated from its driver at (t, y, y'), in signal-flow
  // order: what the signals are right after a change of held values, before the solver
  // has taken a step. The pointer stays valid until the next call of a refreshing method.
  const double* with_signals_refreshed(double t, const double* y, const double* yp) {
    return refresh_signals(all_signal_drivers_, t, y, yp);
  }
  double next_time_event(double t) const;

  // Settling (a pseudo-transient towards rest): while on, every component sees the time
  // `frozen_time`, and each mechanical velocity (a mechanical net's, a kinetic variable's)
  // gets an extra damping `damping` [N s/m or N m s/rad] towards its start value (a
  // vehicle keeps its forward speed) in its force balance.
  void set_settling(bool on, double frozen_time = 0.0, double damping = 0.0);
  bool settling() const { return settling_; }
  // Unknowns the settling damps: the mechanical velocities.
  const std::vector<int>& damped_velocities() const { return damped_; }

  // Puts `component` in the place of component `index`: the same type rebuilt with other
  // parameter values (by a trim, framework/assembly/trim.hpp), so with the same interface.
  void replace_component(int index, std::unique_ptr<Component> component);
  // The global unknowns of component `index` (its ports' nets, then its variables) and the
  // rows of its equations.
  const std::vector<int>& component_unknowns(int index) const { return slots_[index].global_var; }
  const std::vector<int>& component_rows(int index) const { return slots_[index].global_row; }
  // The parameter values the start procedure's trim solved, once it has run.
  const std::vector<TrimmedValue>& trimmed() const { return trimmed_; }
  void set_trimmed(std::vector<TrimmedValue> values) { trimmed_ = std::move(values); }

  // Values of the model's outputs at (t, y, y').
  void outputs(double t, const double* y, const double* yp, double* values);
  // Zero-crossing functions and outputs are often asked for at a state that IDA
  // interpolated within a step, where it carries algebraic unknowns without error
  // control: a road height between two steps of a wheel in free flight can be far off
  // while every step point is exact. Both therefore read the signals they depend on
  // re-evaluated from their drivers (in signal-flow order) at that state.
  // The value of one output (or observed input) at (t, y, y'), in SI.
  double output_value(const Output& source, double t, const double* y, const double* yp);
  // The unknown behind an across or variable output; -1 for an observable, an expression
  // (or an unconnected optional input).
  int output_unknown(const Output& source) const;

 private:
  struct Slot {
    const ComponentInstance* instance = nullptr;
    const Component* component = nullptr;  // the instance's, or its replacement
    LocalLayout layout;
    // The same ports and variables addressed by global index: the residual evaluates
    // straight into the global vectors (a component's internal unknowns are consecutive).
    LocalLayout direct_layout;
    std::vector<int> global_var;  // local variable -> global unknown
    std::vector<int> global_row;  // local row -> global row
    std::vector<int> port_net;    // port -> net index (-1: unconnected optional input)
    int mode_offset = 0;
    int zero_crossing_offset = 0;
    // Local (row, var), row-major: 1 where the component's Jacobian can be nonzero.
    std::vector<char> structure;
    // Local (row, var), row-major -> CSC slot; -1 outside the structure.
    std::vector<std::int64_t> jacobian_position;
    // A colouring of the structure's columns: variables of one colour share no row, so
    // one dual lane gives all their entries (see evaluate_grouped_local_jacobian).
    std::vector<int> colour_of_var;
    int num_colours = 0;
    std::vector<int> var_of_row_colour;  // row * num_colours + colour -> var; -1: none
    int coloured_jacobians = 0;          // since the last full one
  };

  void build_nets();
  void remove_empty_nets();
  void build_slots();
  // The structurally nonzero entries of each component's local Jacobian (see
  // detect_structure), then the global pattern: their union, and the diagonal entries
  // the settle's damping needs.
  void build_pattern();
  // The entries of `slot`'s local Jacobian that can be nonzero: those nonzero, or not a
  // number, at the start state and at random states around it, in its start modes.
  void detect_structure(std::size_t slot_index);
  // The component's start modes and the modes its switches lead to.
  std::vector<std::vector<double>> reachable_modes(std::size_t slot_index);
  // Marks the entries nonzero at the start state and random states around it, in `modes`.
  template <class Mark>
  void sample_structure(std::size_t slot_index, double t, const double* modes, Mark& mark);
  void assemble_pattern();
  std::int64_t diagonal_position(int unknown) const;
  void find_damped_velocities();
  void rank_sampled_components();
  // Evaluates the component in `slot` at (t, y, y') with its observables recorded into
  // local_observed_.
  void evaluate_observables(const Slot& slot, double t, const double* y, const double* yp);

  void gather(const Slot& slot, const double* y, const double* yp);
  void build_range_checks();
  // The drivers of the signal nets that `readers` read, directly or through other signal
  // blocks, ordered so that each comes after the drivers of its own inputs.
  std::vector<int> signal_drivers_upstream_of(const std::vector<int>& readers) const;
  // `y` with the signal nets driven by `drivers` re-evaluated at (t, y, y'): refreshed_y_.
  const double* refresh_signals(const std::vector<int>& drivers, double t, const double* y,
                                const double* yp);
  void find_unconnected_ports();
  // Inside a catch block: rethrows what component `slot` threw as a ComponentError that
  // names it, the stage ("residual") and the time; InterruptedError passes unchanged.
  [[noreturn]] void component_failed(const Slot& slot, const char* stage, double t) const;
  // Finds the first non-finite local Jacobian entry (the slow path that names it).
  void locate_non_finite_jacobian(double t, double cj, const double* y, const double* yp);
  LocalState local_state(const Slot& slot, double t);
  template <class D>
  void local_jacobian(std::size_t slot_index, double t, double cj, std::vector<D>& ys,
                      std::vector<D>& yps, std::vector<D>& rs, double* values);
  // The local Jacobian by colours into `values`; false (and nothing added) if an entry
  // outside the structure came out nonzero: the full evaluation must find which.
  template <class D>
  bool coloured_local_jacobian(Slot& slot, double t, double cj, std::vector<D>& ys,
                               std::vector<D>& yps, std::vector<D>& rs, double* values);
  void colour_columns(Slot& slot);

  const Model& model_;
  struct NetInfo {
    std::vector<PortRef> ports;
    Domain domain = Domain::kHydraulic;
    int driver = -1;  // component driving a signal net
  };
  std::vector<NetInfo> nets_;
  std::vector<std::vector<int>> port_nets_;  // [component][port] -> net
  std::vector<Slot> slots_;
  std::vector<double> start_y_, start_yp_, differential_, nominal_;
  std::vector<int> variable_slot_;  // owning component of each unknown; -1 for a net
  std::vector<bool> free_at_rest_;
  std::vector<bool> kinetic_;
  bool settling_ = false;
  double frozen_time_ = 0.0;
  double settling_damping_ = 0.0;
  std::vector<int> damped_;                    // velocities the settling damps
  std::vector<std::int64_t> damped_position_;  // their diagonal's place in the CSC values
  std::vector<std::int64_t> column_starts_, row_indices_;
  int pattern_version_ = 0;
  struct LocalEntry {
    std::size_t slot;
    int row, var;
  };
  std::vector<LocalEntry> grown_;  // nonzero entries found outside the pattern
  std::vector<double> modes_;
  std::vector<int> sample_rank_;         // per component; 0 for those not sampled
  std::vector<double> observed_inputs_;  // one sampled component's, at its hit
  int num_zero_crossings_ = 0;
  std::vector<SampleGroup> sample_groups_;
  std::vector<std::vector<int>> outputs_by_component_;
  std::vector<int> observed_components_;  // components with observable outputs
  std::vector<int> output_unknown_;       // unknown of each across/variable output, or -1
  std::vector<int> expression_outputs_;   // outputs that are expressions over items
  std::vector<int> timed_components_;     // components that declared time events
  std::optional<NonFiniteResidual> first_non_finite_;
  std::vector<int> zero_crossing_owner_;  // component of each zero crossing
  std::vector<RangeCheck> range_checks_;
  std::vector<int> observed_range_components_;  // components with observable ranges
  std::vector<UnconnectedPort> unconnected_;
  std::vector<int> zero_crossing_signal_drivers_, output_signal_drivers_, all_signal_drivers_;
  std::vector<double> refreshed_y_;
  std::vector<std::unique_ptr<Component>> replacements_;  // by component; null: none
  std::vector<TrimmedValue> trimmed_;

  // Scratch for local evaluation, sized for the largest component.
  std::vector<double> local_y_, local_yp_, local_r_, local_observed_;
  std::vector<double> coloured_entries_;  // row * num_colours + colour, one slot's
  std::vector<DualSmall> small_y_, small_yp_, small_r_;
  std::vector<DualLarge> large_y_, large_yp_, large_r_;
};

}  // namespace hpsim
