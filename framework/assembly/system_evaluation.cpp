// System: the residual, the Jacobian, zero crossings and time events, and the outputs.

#include <algorithm>
#include <cmath>

#include "framework/assembly/system.hpp"
#include "framework/core/local_jacobian.hpp"

namespace hpsim {

// Every this many Jacobians a coloured component is evaluated in full once: a branch of
// its law that the structure's detection did not see can then hide in no colour's sum
// for long (an entry outside the structure that shares its colour's row with one inside
// would be added to that one).
constexpr int kColouredJacobiansPerFull = 32;

void System::find_damped_velocities() {
  for (int i = 0; i < size(); ++i) {
    const bool mechanical_net =
        i < num_nets() && differential_[i] > 0.5 &&
        (nets_[i].domain == Domain::kTranslational || nets_[i].domain == Domain::kRotational);
    if (!mechanical_net && !kinetic_[i]) continue;
    damped_.push_back(i);
  }
}

std::int64_t System::diagonal_position(int unknown) const {
  const auto first = row_indices_.begin() + column_starts_[unknown];
  const auto last = row_indices_.begin() + column_starts_[unknown + 1];
  return std::lower_bound(first, last, unknown) - row_indices_.begin();
}

void System::gather(const Slot& slot, const double* y, const double* yp) {
  for (std::size_t j = 0; j < slot.global_var.size(); ++j) {
    local_y_[j] = y[slot.global_var[j]];
    local_yp_[j] = yp[slot.global_var[j]];
  }
}

LocalState System::local_state(const Slot& slot, double t) {
  return LocalState(slot.layout, t, local_y_.data(), local_yp_.data(), local_r_.data(),
                    modes_.data() + slot.mode_offset, nullptr);
}

void System::replace_component(int index, std::unique_ptr<Component> component) {
  Slot& slot = slots_.at(index);
  const Declaration& old_declaration = slot.component->declaration();
  const Declaration& new_declaration = component->declaration();
  if (new_declaration.ports.size() != old_declaration.ports.size() ||
      new_declaration.variables.size() != old_declaration.variables.size() ||
      new_declaration.modes.size() != old_declaration.modes.size() ||
      new_declaration.zero_crossings.size() != old_declaration.zero_crossings.size() ||
      new_declaration.observables.size() != old_declaration.observables.size()) {
    throw std::logic_error("a replacement component must declare the interface it replaces");
  }
  replacements_.resize(slots_.size());
  slot.component = component.get();
  replacements_[index] = std::move(component);
  // Its Jacobian is evaluated in full next time: other parameter values can reach
  // entries outside the structure detected with the old ones.
  slot.coloured_jacobians = kColouredJacobiansPerFull;
}

void System::set_settling(bool on, double frozen_time, double damping) {
  settling_ = on;
  frozen_time_ = frozen_time;
  settling_damping_ = damping;
}

bool System::residual(double time, const double* y, const double* yp, double* r) {
  const double t = settling_ ? frozen_time_ : time;
  const std::size_t n = start_y_.size();
  std::fill(r, r + n, 0.0);
  // One handler for the whole loop (free while nothing throws); `current` names the culprit.
  const Slot* current = nullptr;
  try {
    for (const Slot& slot : slots_) {
      current = &slot;
      Equations<double> equations(slot.direct_layout, t, y, yp, r, modes_.data() + slot.mode_offset,
                                  nullptr);
      equations.set_settling_damping(settling_ ? settling_damping_ : 0.0);
      slot.component->evaluate(equations);
    }
  } catch (...) {
    component_failed(*current, "residual", t);
  }
  // After the components: a kinetic variable's own equation is set, not added to.
  if (settling_) {
    for (int var : damped_) r[var] += settling_damping_ * (y[var] - start_y_[var]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(r[i])) return residual_checked(t, y, yp, r);
  }
  return true;
}

bool System::residual_checked(double t, const double* y, const double* yp, double* r) {
  std::fill(r, r + start_y_.size(), 0.0);
  bool finite = true;
  for (const Slot& slot : slots_) {
    gather(slot, y, yp);
    const std::size_t num_rows = slot.global_row.size();
    std::fill(local_r_.begin(), local_r_.begin() + static_cast<std::ptrdiff_t>(num_rows), 0.0);
    Equations<double> equations(slot.layout, t, local_y_.data(), local_yp_.data(), local_r_.data(),
                                modes_.data() + slot.mode_offset, nullptr);
    equations.set_settling_damping(settling_ ? settling_damping_ : 0.0);
    try {
      slot.component->evaluate(equations);
    } catch (...) {
      component_failed(slot, "residual", t);
    }
    for (std::size_t i = 0; i < num_rows; ++i) {
      if (!std::isfinite(local_r_[i])) {
        if (finite && !first_non_finite_) {
          first_non_finite_ =
              NonFiniteResidual{t, slot.instance->name, row_name(slot.global_row[i]), ""};
        }
        finite = false;
      }
      r[slot.global_row[i]] += local_r_[i];
    }
  }
  return finite;
}

template <class D>
bool System::coloured_local_jacobian(Slot& slot, double t, double cj, std::vector<D>& ys,
                                     std::vector<D>& yps, std::vector<D>& rs, double* values) {
  const int num_colours = slot.num_colours;
  coloured_entries_.assign(slot.global_row.size() * num_colours, 0.0);
  evaluate_grouped_local_jacobian(
      *slot.component, slot.layout, t, local_y_.data(), local_yp_.data(),
      modes_.data() + slot.mode_offset, cj, slot.colour_of_var.data(), num_colours, ys, yps, rs,
      [&](int row, int colour, double value) {
        coloured_entries_[row * num_colours + colour] = value;
      },
      settling_ ? settling_damping_ : 0.0);
  for (std::size_t k = 0; k < coloured_entries_.size(); ++k) {
    if (slot.var_of_row_colour[k] < 0 && coloured_entries_[k] != 0.0) return false;
  }
  const int num_vars = slot.layout.num_vars();
  for (std::size_t k = 0; k < coloured_entries_.size(); ++k) {
    const int var = slot.var_of_row_colour[k];
    if (var < 0) continue;
    const auto row = static_cast<int>(k) / num_colours;
    values[slot.jacobian_position[row * num_vars + var]] += coloured_entries_[k];
  }
  return true;
}

template <class D>
void System::local_jacobian(std::size_t slot_index, double t, double cj, std::vector<D>& ys,
                            std::vector<D>& yps, std::vector<D>& rs, double* values) {
  Slot& slot = slots_[slot_index];
  const int num_vars = slot.layout.num_vars();
  constexpr int kWidth = static_cast<int>(std::tuple_size_v<decltype(D::derivative)>);
  const auto passes = [](int columns) { return (columns + kWidth - 1) / kWidth; };
  if (passes(slot.num_colours) < passes(num_vars) &&
      ++slot.coloured_jacobians < kColouredJacobiansPerFull &&
      coloured_local_jacobian(slot, t, cj, ys, yps, rs, values)) {
    return;
  }
  slot.coloured_jacobians = 0;
  const std::int64_t* positions = slot.jacobian_position.data();
  evaluate_local_jacobian(
      *slot.component, slot.layout, t, local_y_.data(), local_yp_.data(),
      modes_.data() + slot.mode_offset, cj, ys, yps, rs,
      [&](int row, int var, double value) {
        const std::int64_t position = positions[row * num_vars + var];
        if (position >= 0) {
          values[position] += value;
        } else if (value != 0.0) {
          grown_.push_back(LocalEntry{slot_index, row, var});
        }
      },
      settling_ ? settling_damping_ : 0.0);
}

bool System::jacobian(double time, const double* y, const double* yp, double cj,
                      std::vector<double>& values) {
  const double t = settling_ ? frozen_time_ : time;
  values.assign(row_indices_.size(), 0.0);
  const Slot* current = nullptr;
  try {
    for (std::size_t c = 0; c < slots_.size(); ++c) {
      current = &slots_[c];
      gather(slots_[c], y, yp);
      if (slots_[c].global_var.size() <= 4) {
        local_jacobian(c, t, cj, small_y_, small_yp_, small_r_, values.data());
      } else {
        local_jacobian(c, t, cj, large_y_, large_yp_, large_r_, values.data());
      }
    }
  } catch (...) {
    component_failed(*current, "Jacobian", t);
  }
  if (!grown_.empty()) {
    // A branch the structure's detection did not reach: take its entries into the pattern
    // and evaluate again in the grown one.
    for (const LocalEntry& entry : grown_) {
      Slot& slot = slots_[entry.slot];
      slot.structure[static_cast<std::size_t>(entry.row) * slot.global_var.size() + entry.var] = 1;
    }
    grown_.clear();
    assemble_pattern();
    ++pattern_version_;
    return jacobian(time, y, yp, cj, values);
  }
  if (settling_) {
    for (std::int64_t position : damped_position_) values[position] += settling_damping_;
  }
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k])) {
      locate_non_finite_jacobian(t, cj, y, yp);
      return false;
    }
  }
  return true;
}

void System::locate_non_finite_jacobian(double t, double cj, const double* y, const double* yp) {
  if (first_non_finite_) return;
  for (const Slot& slot : slots_) {
    gather(slot, y, yp);
    const auto record = [&](int row, int var, double value) {
      if (std::isfinite(value) || first_non_finite_) return;
      first_non_finite_ = NonFiniteResidual{t, slot.instance->name, row_name(slot.global_row[row]),
                                            variable_name(slot.global_var[var])};
    };
    if (slot.global_var.size() <= 4) {
      evaluate_local_jacobian(*slot.component, slot.layout, t, local_y_.data(), local_yp_.data(),
                              modes_.data() + slot.mode_offset, cj, small_y_, small_yp_, small_r_,
                              record);
    } else {
      evaluate_local_jacobian(*slot.component, slot.layout, t, local_y_.data(), local_yp_.data(),
                              modes_.data() + slot.mode_offset, cj, large_y_, large_yp_, large_r_,
                              record);
    }
    if (first_non_finite_) return;
  }
}

std::string System::row_name(int row) const {
  return row < num_nets() ? "balance of " + variable_name(row)
                          : "equation of " + variable_name(row);
}

void System::zero_crossings(double t, const double* state, const double* yp, double* g) {
  const double* y = refresh_signals(zero_crossing_signal_drivers_, t, state, yp);
  for (const Slot& slot : slots_) {
    const auto count = slot.component->declaration().zero_crossings.size();
    if (count == 0) continue;
    gather(slot, y, yp);
    const LocalState state = local_state(slot, t);
    try {
      slot.component->zero_crossings(state,
                                     std::span<double>(g + slot.zero_crossing_offset, count));
    } catch (...) {
      component_failed(slot, "zero-crossing functions", t);
    }
  }
}

void System::handle_zero_crossings(double t, const double* y, const double* yp, const int* found) {
  for (const Slot& slot : slots_) {
    const Declaration& declaration = slot.component->declaration();
    const auto count = declaration.zero_crossings.size();
    if (count == 0) continue;
    gather(slot, y, yp);
    const LocalState state = local_state(slot, t);
    Modes modes(std::span<double>(modes_.data() + slot.mode_offset, declaration.modes.size()));
    for (std::size_t k = 0; k < count; ++k) {
      const int direction = found[slot.zero_crossing_offset + static_cast<int>(k)];
      if (direction == 0) continue;
      try {
        slot.component->on_zero_crossing(static_cast<int>(k), direction, state, modes);
      } catch (...) {
        component_failed(slot, "zero-crossing handler", t);
      }
    }
  }
}

bool System::initialize_modes(double t, const double* y, const double* yp) {
  const std::vector<double> before = modes_;
  for (const Slot& slot : slots_) {
    const Declaration& declaration = slot.component->declaration();
    if (declaration.modes.empty()) continue;
    gather(slot, y, yp);
    const LocalState state = local_state(slot, t);
    Modes modes(std::span<double>(modes_.data() + slot.mode_offset, declaration.modes.size()));
    try {
      slot.component->initialize_modes(state, modes);
    } catch (...) {
      component_failed(slot, "mode initialization", t);
    }
  }
  return modes_ != before;
}

std::string System::zero_crossing_name(int index) const {
  for (const Slot& slot : slots_) {
    const auto& names = slot.component->declaration().zero_crossings;
    if (index >= slot.zero_crossing_offset &&
        index < slot.zero_crossing_offset + static_cast<int>(names.size())) {
      return slot.instance->name + "." + names[index - slot.zero_crossing_offset];
    }
  }
  return "?";
}

void System::run_samples(const std::vector<int>& components, double t, const double* y,
                         const double* yp) {
  for (int c : components) {
    const Slot& slot = slots_[c];
    const auto& sources = slot.instance->observed_inputs;
    observed_inputs_.resize(sources.size());
    for (std::size_t i = 0; i < sources.size(); ++i)
      observed_inputs_[i] = output_value(sources[i], t, y, yp);
    gather(slot, y, yp);
    LocalState state = local_state(slot, t);
    state.set_observed_inputs(observed_inputs_.data());
    Modes modes(std::span<double>(modes_.data() + slot.mode_offset,
                                  slot.component->declaration().modes.size()));
    try {
      slot.component->on_sample(state, modes);
    } catch (...) {
      component_failed(slot, "sample handler", t);
    }
  }
}

int System::output_unknown(const Output& source) const {
  switch (source.source) {
    case OutputSource::kAcross:
      return slots_[source.component].port_net[source.index];
    case OutputSource::kVariable: {
      const Slot& slot = slots_[source.component];
      return slot.global_var[slot.layout.num_port_vars + source.index];
    }
    case OutputSource::kObservable:
    case OutputSource::kExpression:
      break;
  }
  return -1;
}

double System::output_value(const Output& source, double t, const double* y, const double* yp) {
  if (source.source == OutputSource::kObservable) {
    evaluate_observables(slots_[source.component], t, y, yp);
    return local_observed_[source.index];
  }
  if (source.source == OutputSource::kExpression) {
    std::vector<double> items;
    items.reserve(source.operands.size());
    for (const Output& item : source.operands) items.push_back(output_value(item, t, y, yp));
    return source.expression->evaluate(items);
  }
  const int unknown = output_unknown(source);
  return unknown >= 0 ? y[unknown] : 0.0;  // an unconnected optional input reads 0
}

void System::evaluate_observables(const Slot& slot, double t, const double* y, const double* yp) {
  std::fill(local_observed_.begin(), local_observed_.end(), std::nan(""));
  std::fill(local_r_.begin(), local_r_.end(), 0.0);
  gather(slot, y, yp);
  Equations<double> equations(slot.layout, t, local_y_.data(), local_yp_.data(), local_r_.data(),
                              modes_.data() + slot.mode_offset, local_observed_.data());
  try {
    slot.component->evaluate(equations);
  } catch (...) {
    component_failed(slot, "observables", t);
  }
}

double System::next_time_event(double t) const {
  double next = kInfinity;
  for (int c : timed_components_) {
    try {
      next = std::min(next, slots_[c].component->next_time_event(t));
    } catch (...) {
      component_failed(slots_[c], "time events", t);
    }
  }
  return next;
}

void System::outputs(double t, const double* state, const double* yp, double* values) {
  const double* y = refresh_signals(output_signal_drivers_, t, state, yp);
  for (std::size_t o = 0; o < output_unknown_.size(); ++o) {
    if (model_.outputs[o].source != OutputSource::kObservable) {
      values[o] = output_unknown_[o] >= 0 ? y[output_unknown_[o]] : std::nan("");
    }
  }
  for (int c : observed_components_) {
    evaluate_observables(slots_[c], t, y, yp);
    for (int o : outputs_by_component_[c]) values[o] = local_observed_[model_.outputs[o].index];
  }
  for (int o : expression_outputs_) values[o] = output_value(model_.outputs[o], t, y, yp);
  for (std::size_t o = 0; o < output_unknown_.size(); ++o) {
    if (model_.outputs[o].scale != 1.0) values[o] /= model_.outputs[o].scale;
  }
}

}  // namespace hpsim
