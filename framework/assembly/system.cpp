// System: construction (nets, slots, sampled ranks, range checks). The Jacobian's
// structure is in system_structure.cpp, the evaluation (residual, Jacobian, events,
// outputs) in system_evaluation.cpp.
#include "framework/assembly/system.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <functional>
#include <map>
#include <numeric>
#include <unordered_map>

#include "framework/core/interruption.hpp"
#include "framework/core/local_jacobian.hpp"

namespace hpsim {

System::System(const Model& model) : model_(model) {
  build_nets();
  throw_if_interrupted("while assembling the system");
  build_slots();
  throw_if_interrupted("while assembling the system");
  find_damped_velocities();
  build_pattern();
  throw_if_interrupted("while assembling the system");
  rank_sampled_components();
  build_range_checks();
  find_unconnected_ports();
  std::vector<int> switching, observed;
  for (std::size_t c = 0; c < slots_.size(); ++c) {
    if (!slots_[c].component->declaration().zero_crossings.empty())
      switching.push_back(static_cast<int>(c));
  }
  zero_crossing_signal_drivers_ = signal_drivers_upstream_of(switching);
  observed = observed_components_;
  const auto observe = [&](const Output& item) {
    if (item.source == OutputSource::kObservable) {
      observed.push_back(item.component);
      return;
    }
    const int unknown = output_unknown(item);
    if (unknown >= 0 && unknown < num_nets() && nets_[unknown].driver >= 0)
      observed.push_back(nets_[unknown].driver);
  };
  for (const Output& output : model_.outputs) {
    if (output.source != OutputSource::kExpression) observe(output);
  }
  // An expression's items, through the expressions among them (a subsystem's output).
  std::vector<const Output*> pending;
  for (int o : expression_outputs_) pending.push_back(&model_.outputs[o]);
  while (!pending.empty()) {
    const Output* expression = pending.back();
    pending.pop_back();
    for (const Output& item : expression->operands) {
      if (item.source == OutputSource::kExpression) {
        pending.push_back(&item);
      } else {
        observe(item);
      }
    }
  }
  output_signal_drivers_ = signal_drivers_upstream_of(observed);
  std::vector<int> everyone(slots_.size());
  std::iota(everyone.begin(), everyone.end(), 0);
  all_signal_drivers_ = signal_drivers_upstream_of(everyone);
  refreshed_y_.resize(start_y_.size());
}

std::vector<int> System::signal_drivers_upstream_of(const std::vector<int>& readers) const {
  auto drives_signal = [&](int c) {
    const auto& ports = slots_[c].component->declaration().ports;
    return std::any_of(ports.begin(), ports.end(), [](const PortSpec& port) {
      return port.direction == PortDirection::kOutput;
    });
  };
  // The driver of what port p of component c reads, or -1.
  auto input_driver = [&](int c, std::size_t p) {
    const auto& ports = slots_[c].component->declaration().ports;
    if (ports[p].direction != PortDirection::kInput) return -1;
    const int net = slots_[c].port_net[p];
    return net >= 0 ? nets_[net].driver : -1;
  };
  // Depth first and iterative (signal chains can be long): a component is placed once
  // the drivers of all its inputs are; a cycle is cut where it closes.
  std::vector<int> order;
  std::vector<char> seen(slots_.size(), 0);
  struct Frame {
    int component;
    std::size_t next_port;
  };
  std::vector<Frame> stack;
  for (int reader : readers) {
    if (seen[reader]) continue;
    seen[reader] = 1;
    stack.push_back({reader, 0});
    while (!stack.empty()) {
      const int c = stack.back().component;
      const std::size_t count = slots_[c].port_net.size();
      int upstream = -1;
      while (upstream < 0 && stack.back().next_port < count) {
        const int driver = input_driver(c, stack.back().next_port++);
        if (driver >= 0 && !seen[driver]) upstream = driver;
      }
      if (upstream >= 0) {
        seen[upstream] = 1;
        stack.push_back({upstream, 0});
        continue;
      }
      if (drives_signal(c)) order.push_back(c);
      stack.pop_back();
    }
  }
  return order;
}

const double* System::refresh_signals(const std::vector<int>& drivers, double t, const double* y,
                                      const double* yp) {
  if (drivers.empty()) return y;
  std::copy(y, y + start_y_.size(), refreshed_y_.begin());
  for (int c : drivers) {
    const Slot& slot = slots_[c];
    gather(slot, refreshed_y_.data(), yp);
    std::fill(local_r_.begin(), local_r_.end(), 0.0);
    Equations<double> equations(slot.layout, t, local_y_.data(), local_yp_.data(), local_r_.data(),
                                modes_.data() + slot.mode_offset, nullptr);
    try {
      slot.component->evaluate(equations);
    } catch (...) {
      component_failed(slot, "residual", t);
    }
    const auto& ports = slot.component->declaration().ports;
    for (std::size_t p = 0; p < ports.size(); ++p) {
      if (ports[p].direction != PortDirection::kOutput) continue;
      // The driver's equation is y_net - value = 0: its residual is how far y_net is off.
      const int local = slot.layout.port_var[p];
      refreshed_y_[slot.global_var[local]] = local_y_[local] - local_r_[slot.layout.port_row[p]];
    }
  }
  return refreshed_y_.data();
}

void System::build_range_checks() {
  std::unordered_map<int, std::vector<const RangeSpec*>> across_checked;  // by unknown
  for (std::size_t c = 0; c < slots_.size(); ++c) {
    const Slot& slot = slots_[c];
    bool observed = false;
    for (const RangeSpec& range : slot.component->declaration().ranges) {
      RangeCheck check{static_cast<int>(c), range, -1};
      if (range.target == RangeSpec::Target::kPort) {
        check.unknown = slot.port_net[range.index];
        if (check.unknown < 0) continue;  // an unconnected optional input
        std::vector<const RangeSpec*>& on_this_net = across_checked[check.unknown];
        const bool repeated =
            std::any_of(on_this_net.begin(), on_this_net.end(), [&](const RangeSpec* other) {
              return other->bounds.lower == range.bounds.lower &&
                     other->bounds.upper == range.bounds.upper;
            });
        if (repeated) continue;
        on_this_net.push_back(&range);
      } else if (range.target == RangeSpec::Target::kVariable) {
        check.unknown = slot.global_var[slot.layout.num_port_vars + range.index];
      } else {
        observed = true;
      }
      range_checks_.push_back(check);
    }
    if (observed) observed_range_components_.push_back(static_cast<int>(c));
  }
}

void System::find_unconnected_ports() {
  std::vector<std::vector<bool>> named(model_.components.size());
  for (std::size_t c = 0; c < model_.components.size(); ++c) {
    named[c].assign(model_.components[c].component->declaration().ports.size(), false);
  }
  for (const Net& net : model_.nets) {
    for (const PortRef& ref : net.ports) named[ref.component][ref.port] = true;
  }
  for (std::size_t c = 0; c < model_.components.size(); ++c) {
    const auto& ports = model_.components[c].component->declaration().ports;
    for (std::size_t p = 0; p < ports.size(); ++p) {
      if (named[c][p] || ports[p].optional) continue;
      // A signal output nobody reads, or an imposer's port, changes nothing if left open.
      if (ports[p].direction == PortDirection::kOutput || ports[p].imposes_across) continue;
      unconnected_.push_back(UnconnectedPort{static_cast<int>(c), static_cast<int>(p)});
    }
  }
}

std::vector<std::string> System::unconnected_port_warnings() const {
  std::vector<std::string> warnings;
  for (const UnconnectedPort& open : unconnected_) {
    const ComponentInstance& instance = model_.components[open.component];
    const PortSpec& port = instance.component->declaration().ports[open.port];
    const std::string what =
        port.direction == PortDirection::kInput
            ? "it reads 0"
            : fmt::format("its {} is zero", domain_info(port.domain).through_name);
    warnings.push_back(fmt::format("{}: {}: port '{}' is connected to nothing ({})",
                                   instance.location.to_string(), component_label(open.component),
                                   port.name, what));
  }
  return warnings;
}

bool System::same_modes(int component, const std::vector<double>& modes) const {
  const Slot& slot = slots_[component];
  const auto count = static_cast<std::ptrdiff_t>(slot.component->declaration().modes.size());
  return std::equal(modes_.begin() + slot.mode_offset, modes_.begin() + slot.mode_offset + count,
                    modes.begin() + slot.mode_offset);
}

void System::range_values(double t, const double* y, const double* yp, double* values) {
  for (int c : observed_range_components_) {
    // Observables of several checks of one component come from one evaluation.
    evaluate_observables(slots_[c], t, y, yp);
    for (std::size_t k = 0; k < range_checks_.size(); ++k) {
      const RangeCheck& check = range_checks_[k];
      if (check.component == c && check.unknown < 0) values[k] = local_observed_[check.range.index];
    }
  }
  for (std::size_t k = 0; k < range_checks_.size(); ++k) {
    if (range_checks_[k].unknown >= 0) values[k] = y[range_checks_[k].unknown];
  }
}

std::string System::component_label(int component) const {
  const ComponentInstance& instance = model_.components[component];
  return fmt::format("component '{}' ({})", instance.name, instance.type->name);
}

std::vector<System::Incident> System::incidents() const {
  std::vector<Incident> found;
  for (std::size_t c = 0; c < slots_.size(); ++c) {
    const auto& modes = slots_[c].component->declaration().modes;
    for (std::size_t m = 0; m < modes.size(); ++m) {
      const double count = modes_[slots_[c].mode_offset + m];
      if (modes[m].incident_counter && count != 0.0)
        found.push_back(Incident{static_cast<int>(c), &modes[m], count});
    }
  }
  return found;
}

void System::component_failed(const Slot& slot, const char* stage, double t) const {
  std::string message;
  try {
    throw;
  } catch (const InterruptedError&) {
    throw;
  } catch (const ComponentError&) {
    throw;
  } catch (const std::bad_alloc&) {
    message = "out of memory (std::bad_alloc)";
  } catch (const std::exception& error) {
    message = error.what();
  } catch (...) {
    message = "it threw something that is not a std::exception";
  }
  throw ComponentError(fmt::format("component '{}' ({}) failed in its {} at t = {:.9g} s: {}",
                                   slot.instance->name, slot.instance->type->name, stage, t,
                                   message));
}

void System::rank_sampled_components() {
  const auto& components = model_.components;
  std::vector<std::vector<int>> readers(nets_.size()), driven(components.size());
  for (std::size_t c = 0; c < components.size(); ++c) {
    const auto& ports = components[c].component->declaration().ports;
    for (std::size_t p = 0; p < ports.size(); ++p) {
      const int net = port_nets_[c][p];
      if (net < 0) continue;
      if (ports[p].direction == PortDirection::kInput) readers[net].push_back(static_cast<int>(c));
      if (ports[p].direction == PortDirection::kOutput) driven[c].push_back(net);
    }
  }
  auto sampled = [&](int c) { return components[c].component->declaration().sample.period > 0; };
  // upstream[r]: the sampled components whose outputs reach sampled component r.
  std::vector<std::vector<int>> upstream(components.size());
  for (std::size_t s = 0; s < components.size(); ++s) {
    if (!sampled(static_cast<int>(s))) continue;
    std::vector<bool> seen(components.size(), false);
    std::vector<int> pending{static_cast<int>(s)};
    seen[s] = true;
    while (!pending.empty()) {
      const int c = pending.back();
      pending.pop_back();
      for (int net : driven[c]) {
        for (int reader : readers[net]) {
          if (seen[reader]) continue;
          seen[reader] = true;
          if (sampled(reader)) {
            upstream[reader].push_back(static_cast<int>(s));
          } else {
            pending.push_back(reader);
          }
        }
      }
    }
  }
  // Longest path from a source; an edge back into a component being ranked closes a
  // cycle and is ignored.
  sample_rank_.assign(components.size(), -1);
  std::vector<bool> on_path(components.size(), false);
  std::function<int(int)> rank_of = [&](int c) {
    if (sample_rank_[c] >= 0) return sample_rank_[c];
    on_path[c] = true;
    int rank = 0;
    for (int s : upstream[c]) {
      if (!on_path[s]) rank = std::max(rank, rank_of(s) + 1);
    }
    on_path[c] = false;
    return sample_rank_[c] = rank;
  };
  for (std::size_t c = 0; c < components.size(); ++c) rank_of(static_cast<int>(c));
}

void System::build_nets() {
  const auto& components = model_.components;
  port_nets_.resize(components.size());
  for (std::size_t c = 0; c < components.size(); ++c) {
    port_nets_[c].assign(components[c].component->declaration().ports.size(), -1);
  }
  auto add_net = [&](const std::vector<PortRef>& ports) {
    const int index = static_cast<int>(nets_.size());
    NetInfo net;
    net.ports = ports;
    for (const PortRef& ref : ports) {
      port_nets_[ref.component][ref.port] = index;
      const PortSpec& spec = components[ref.component].component->declaration().ports[ref.port];
      net.domain = spec.domain;
      if (spec.direction == PortDirection::kOutput) net.driver = ref.component;
    }
    nets_.push_back(std::move(net));
  };
  for (const Net& net : model_.nets) add_net(net.ports);
  // Ports a component joins internally share one net: merge theirs.
  for (std::size_t c = 0; c < components.size(); ++c) {
    for (const auto& [first, second] :
         components[c].component->declaration().internal_connections) {
      const int kept = port_nets_[c][first];
      const int merged = port_nets_[c][second];
      if (kept >= 0 && merged >= 0 && kept != merged) {
        for (const PortRef& ref : nets_[merged].ports) {
          nets_[kept].ports.push_back(ref);
          port_nets_[ref.component][ref.port] = kept;
        }
        nets_[merged].ports.clear();
      } else if (kept >= 0 && merged < 0) {
        nets_[kept].ports.push_back(PortRef{static_cast<int>(c), second});
        port_nets_[c][second] = kept;
      } else if (kept < 0 && merged >= 0) {
        nets_[merged].ports.push_back(PortRef{static_cast<int>(c), first});
        port_nets_[c][first] = merged;
      } else if (kept < 0 && merged < 0) {
        add_net({PortRef{static_cast<int>(c), first}, PortRef{static_cast<int>(c), second}});
      }
    }
  }
  remove_empty_nets();
  for (std::size_t c = 0; c < components.size(); ++c) {
    const auto& ports = components[c].component->declaration().ports;
    for (std::size_t p = 0; p < ports.size(); ++p) {
      if (port_nets_[c][p] >= 0) continue;
      if (ports[p].direction == PortDirection::kInput) continue;  // optional input, unconnected
      add_net({PortRef{static_cast<int>(c), static_cast<int>(p)}});
    }
  }

  for (std::size_t n = 0; n < nets_.size(); ++n) {
    const NetInfo& net = nets_[n];
    const DomainInfo& info = domain_info(net.domain);
    std::optional<double> start;
    PortRef start_port;
    bool start_imposed = false;
    double nominal = 0.0;
    bool derivative_used = false;
    bool imposed = false;
    for (const PortRef& ref : net.ports) {
      const PortSpec& spec = components[ref.component].component->declaration().ports[ref.port];
      // An imposer's start is the imposed value: it wins over the others' guesses.
      if (spec.start && spec.imposes_across) {
        start = spec.start;
        start_port = ref;
        start_imposed = true;
      } else if (spec.start && !start_imposed) {
        if (start && std::fabs(*start - *spec.start) > 1e-12 * std::max(1.0, std::fabs(*start))) {
          const SourceLocation where =
              n < model_.nets.size() ? model_.nets[n].location : components[ref.component].location;
          throw ModelError(where, fmt::format("conflicting start {} on one net: {:g} {} from '{}' "
                                              "and {:g} {} from '{}'",
                                              info.across_name, *start, info.across_unit,
                                              model_.port_name(start_port), *spec.start,
                                              info.across_unit, model_.port_name(ref)));
        }
        start = spec.start;
        start_port = ref;
      }
      nominal = std::max(nominal, spec.nominal);
      derivative_used = derivative_used || spec.derivative_used;
      imposed = imposed || spec.imposes_across;
    }
    start_y_.push_back(start.value_or(info.across_start));
    nominal_.push_back(nominal > 0.0 ? nominal : info.across_nominal);
    differential_.push_back(derivative_used && !imposed && net.domain != Domain::kSignal ? 1.0
                                                                                         : 0.0);
    variable_slot_.push_back(-1);
    free_at_rest_.push_back(false);
    kinetic_.push_back(false);
  }
}

std::string System::variable_name(int index) const {
  const int slot_index = variable_slot_.at(index);
  if (slot_index < 0) {
    std::string ports;
    for (const PortRef& ref : nets_[index].ports) {
      ports += (ports.empty() ? "" : ", ") + model_.port_name(ref);
    }
    return fmt::format("{} at {}", domain_info(nets_[index].domain).across_name, ports);
  }
  const Slot& slot = slots_[slot_index];
  const int local = index - slot.global_var[slot.layout.num_port_vars];
  return slot.instance->name + "." + slot.component->declaration().variables[local].name;
}

std::string System::variable_unit(int index) const {
  const int slot_index = variable_slot_.at(index);
  if (slot_index < 0) {
    // A signal net carries its driver's unit.
    for (const PortRef& ref : nets_[index].ports) {
      const PortSpec& port =
          model_.components[ref.component].component->declaration().ports[ref.port];
      if (port.direction == PortDirection::kOutput) return port.across_unit();
    }
    return std::string(domain_info(nets_[index].domain).across_unit);
  }
  const Slot& slot = slots_[slot_index];
  const int local = index - slot.global_var[slot.layout.num_port_vars];
  return slot.component->declaration().variables[local].unit;
}

std::string System::variable_owner(int index) const {
  const int slot_index = variable_slot_.at(index);
  return slot_index < 0 ? std::string() : slots_[slot_index].instance->name;
}

void System::remove_empty_nets() {
  std::vector<int> renumbered(nets_.size(), -1);
  std::vector<NetInfo> kept;
  for (std::size_t n = 0; n < nets_.size(); ++n) {
    if (nets_[n].ports.empty()) continue;
    renumbered[n] = static_cast<int>(kept.size());
    kept.push_back(std::move(nets_[n]));
  }
  nets_ = std::move(kept);
  for (auto& ports : port_nets_) {
    for (int& net : ports) {
      if (net >= 0) net = renumbered[net];
    }
  }
}

void System::build_slots() {
  const auto& components = model_.components;
  std::map<std::pair<double, double>, int> sample_group_index;
  std::size_t max_vars = 0;
  std::size_t max_rows = 0;
  std::size_t max_observables = 0;
  outputs_by_component_.resize(components.size());
  for (std::size_t c = 0; c < components.size(); ++c) {
    const ComponentInstance& instance = components[c];
    const Declaration& declaration = instance.component->declaration();
    Slot slot;
    slot.instance = &instance;
    slot.component = instance.component.get();
    slot.port_net = port_nets_[c];
    slot.layout.port_var.assign(declaration.ports.size(), -1);
    slot.layout.port_row.assign(declaration.ports.size(), -1);
    // A component has a handful of ports: a linear search for repeated nets is cheapest.
    auto slot_of = [](std::vector<int>& nets, int net) {
      const auto found = std::find(nets.begin(), nets.end(), net);
      if (found != nets.end()) return static_cast<int>(found - nets.begin());
      nets.push_back(net);
      return static_cast<int>(nets.size()) - 1;
    };
    std::vector<int> row_nets;
    for (std::size_t p = 0; p < declaration.ports.size(); ++p) {
      const int net = slot.port_net[p];
      if (net < 0) continue;
      slot.layout.port_var[p] = slot_of(slot.global_var, net);
      if (declaration.ports[p].direction == PortDirection::kInput) continue;
      slot.layout.port_row[p] = slot_of(row_nets, net);
    }
    slot.layout.num_port_vars = static_cast<int>(slot.global_var.size());
    slot.layout.num_port_rows = static_cast<int>(row_nets.size());
    slot.layout.num_internal = static_cast<int>(declaration.variables.size());
    slot.global_row = row_nets;
    for (const VariableSpec& variable : declaration.variables) {
      const int index = static_cast<int>(start_y_.size());
      slot.global_var.push_back(index);
      slot.global_row.push_back(index);
      start_y_.push_back(variable.start);
      nominal_.push_back(variable.nominal > 0.0 ? variable.nominal : 1.0);
      differential_.push_back(variable.differential ? 1.0 : 0.0);
      variable_slot_.push_back(static_cast<int>(c));
      free_at_rest_.push_back(variable.free_at_rest);
      kinetic_.push_back(variable.kinetic);
    }
    slot.direct_layout = slot.layout;
    for (std::size_t p = 0; p < declaration.ports.size(); ++p) {
      const int var = slot.layout.port_var[p];
      const int row = slot.layout.port_row[p];
      slot.direct_layout.port_var[p] = var >= 0 ? slot.global_var[var] : -1;
      slot.direct_layout.port_row[p] = row >= 0 ? slot.global_row[row] : -1;
    }
    const bool has_internal = slot.layout.num_internal > 0;
    slot.direct_layout.num_port_vars =
        has_internal ? slot.global_var[slot.layout.num_port_vars] : 0;
    slot.direct_layout.num_port_rows =
        has_internal ? slot.global_row[slot.layout.num_port_rows] : 0;
    if (declaration.time_events) timed_components_.push_back(static_cast<int>(c));
    slot.mode_offset = static_cast<int>(modes_.size());
    for (const ModeSpec& mode : declaration.modes) modes_.push_back(mode.initial);
    slot.zero_crossing_offset = num_zero_crossings_;
    num_zero_crossings_ += static_cast<int>(declaration.zero_crossings.size());
    zero_crossing_owner_.resize(num_zero_crossings_, static_cast<int>(c));
    if (declaration.sample.period > 0.0) {
      const auto key = std::make_pair(declaration.sample.period, declaration.sample.offset);
      auto [group, inserted] =
          sample_group_index.emplace(key, static_cast<int>(sample_groups_.size()));
      if (inserted) sample_groups_.push_back(SampleGroup{key.first, key.second, {}});
      sample_groups_[group->second].components.push_back(static_cast<int>(c));
    }
    max_vars = std::max(max_vars, slot.global_var.size());
    max_rows = std::max(max_rows, slot.global_row.size());
    max_observables = std::max(max_observables, declaration.observables.size());
    slots_.push_back(std::move(slot));
  }
  output_unknown_.assign(model_.outputs.size(), -1);
  for (std::size_t o = 0; o < model_.outputs.size(); ++o) {
    const Output& output = model_.outputs[o];
    if (output.source == OutputSource::kExpression) {
      expression_outputs_.push_back(static_cast<int>(o));
      continue;
    }
    const Slot& slot = slots_[output.component];
    if (output.source == OutputSource::kObservable) {
      if (outputs_by_component_[output.component].empty()) {
        observed_components_.push_back(output.component);
      }
      outputs_by_component_[output.component].push_back(static_cast<int>(o));
    } else if (output.source == OutputSource::kAcross) {
      output_unknown_[o] = slot.port_net[output.index];
    } else {
      output_unknown_[o] = slot.global_var[slot.layout.num_port_vars + output.index];
    }
  }
  start_yp_.assign(start_y_.size(), 0.0);
  local_y_.resize(max_vars);
  local_yp_.resize(max_vars);
  local_r_.resize(std::max(max_rows, max_vars));
  local_observed_.resize(max_observables);
  small_y_.resize(max_vars);
  small_yp_.resize(max_vars);
  small_r_.resize(max_rows);
  large_y_.resize(max_vars);
  large_yp_.resize(max_vars);
  large_r_.resize(max_rows);
}

}  // namespace hpsim
