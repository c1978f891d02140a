#include "framework/assembly/system.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <unordered_map>

#include "framework/core/interruption.hpp"
#include "framework/core/local_jacobian.hpp"

namespace hpsim {

// Every this many Jacobians a coloured component is evaluated in full once: a branch of
// its law that the structure's detection did not see can then hide in no colour's sum
// for long (an entry outside the structure that shares its colour's row with one inside
// would be added to that one).
constexpr int kColouredJacobiansPerFull = 32;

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
  for (int unknown : output_unknown_) {
    if (unknown >= 0 && unknown < num_nets() && nets_[unknown].driver >= 0)
      observed.push_back(nets_[unknown].driver);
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

void System::build_pattern() {
  for (std::size_t c = 0; c < slots_.size(); ++c) {
    detect_structure(c);
    if (c % 1024 == 1023) throw_if_interrupted("while finding the Jacobian's structure");
  }
  assemble_pattern();
}

void System::detect_structure(std::size_t slot_index) {
  Slot& slot = slots_[slot_index];
  const std::size_t num_vars = slot.global_var.size();
  const std::size_t num_rows = slot.global_row.size();
  slot.structure.assign(num_rows * num_vars, 0);
  const auto mark = [&](int row, int var, double value) {
    if (value != 0.0) slot.structure[static_cast<std::size_t>(row) * num_vars + var] = 1;
  };
  const double t = model_.settings.t_start;
  for (const std::vector<double>& modes : reachable_modes(slot_index)) {
    sample_structure(slot_index, t, modes.data(), mark);
  }
}

std::vector<std::vector<double>> System::reachable_modes(std::size_t slot_index) {
  // The start modes and those its switches lead to, firing each zero crossing of each
  // mode found so far (a tyre's contact, a valve open or shut), a few at most.
  constexpr std::size_t kMostModes = 8;
  const Slot& slot = slots_[slot_index];
  const Declaration& declaration = slot.component->declaration();
  const auto first = modes_.begin() + slot.mode_offset;
  std::vector<std::vector<double>> found{
      std::vector<double>(first, first + static_cast<std::ptrdiff_t>(declaration.modes.size()))};
  gather(slot, start_y_.data(), start_yp_.data());
  for (std::size_t k = 0; k < found.size() && found.size() < kMostModes; ++k) {
    for (std::size_t crossing = 0; crossing < declaration.zero_crossings.size(); ++crossing) {
      std::vector<double> next = found[k];
      const LocalState state(slot.layout, model_.settings.t_start, local_y_.data(),
                             local_yp_.data(), local_r_.data(), found[k].data(), nullptr);
      Modes modes(next);
      try {
        slot.component->on_zero_crossing(static_cast<int>(crossing), 1, state, modes);
      } catch (...) {
        continue;  // the run reports it if the switch ever happens
      }
      if (std::find(found.begin(), found.end(), next) == found.end() && found.size() < kMostModes)
        found.push_back(std::move(next));
    }
  }
  return found;
}

namespace {

// A small random engine (Steele, Lea and Flood's SplitMix64): one word of state, so one
// per component costs nothing to seed, unlike a Mersenne twister's 312.
class SplitMix64 {
 public:
  using result_type = std::uint64_t;
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }
  result_type operator()() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t state_;
};

}  // namespace

template <class Mark>
void System::sample_structure(std::size_t slot_index, double t, const double* modes, Mark& mark) {
  Slot& slot = slots_[slot_index];
  const std::size_t num_vars = slot.global_var.size();
  const Component& component = *slot.component;
  // The same states for every run of a model: the pattern, and so the factorization's
  // rounding, never differ between runs.
  SplitMix64 random(0x5eed + slot_index);
  std::normal_distribution<double> normal;
  // The start state, then states in mirrored pairs around it (start +- delta), so that a
  // law branching on a sign (a load clipped at 0) shows both branches; deltas of a tenth,
  // a half and twice the nominal values in turn, so that a law saturating near its nominal
  // value (a spool at its stroke) is seen inside and beyond; until a few pairs in a row
  // add nothing, so a law whose branches hide entries gets more states.
  constexpr int kQuietPairs = 3, kMostPairs = 16;
  constexpr std::array<double, 3> kSpreads = {0.1, 0.5, 2.0};
  std::vector<double> delta_y(num_vars, 0.0), delta_yp(num_vars, 0.0);
  int quiet = 0;
  for (int sample = 0; sample < 2 * kMostPairs + 1 && quiet < 2 * kQuietPairs; ++sample) {
    const auto before = std::count(slot.structure.begin(), slot.structure.end(), 1);
    const bool mirrored = sample % 2 == 0 && sample > 0;
    for (std::size_t j = 0; j < num_vars; ++j) {
      const int unknown = slot.global_var[j];
      if (sample > 0 && !mirrored) {
        const double spread = kSpreads[static_cast<std::size_t>(sample / 2) % kSpreads.size()];
        delta_y[j] = spread * nominal_[unknown] * normal(random);
        delta_yp[j] = spread * nominal_[unknown] * normal(random);
      }
      const double sign = mirrored ? -1.0 : 1.0;
      local_y_[j] = start_y_[unknown] + sign * delta_y[j];
      local_yp_[j] = start_yp_[unknown] + sign * delta_yp[j];
    }
    // An irrational-looking cj: dF/dy and cj dF/dy' do not cancel by accident.
    const double cj = sample == 0 ? 1.0 : 1.0 + 971.3 * std::fabs(normal(random));
    try {
      // With a settle's damping too: a component that damps itself then has entries more.
      if (num_vars <= 4) {
        evaluate_local_jacobian(component, slot.layout, t, local_y_.data(), local_yp_.data(), modes,
                                cj, small_y_, small_yp_, small_r_, mark, 1.0);
      } else {
        evaluate_local_jacobian(component, slot.layout, t, local_y_.data(), local_yp_.data(), modes,
                                cj, large_y_, large_yp_, large_r_, mark, 1.0);
      }
    } catch (const InterruptedError&) {
      throw;
    } catch (...) {
      // A state the component cannot take (a sqrt of a negative value it guards by
      // throwing) says nothing about the structure; the run finds any entry missed here.
    }
    quiet = std::count(slot.structure.begin(), slot.structure.end(), 1) > before ? 0 : quiet + 1;
  }
}

void System::assemble_pattern() {
  const std::size_t n = start_y_.size();
  std::vector<std::vector<std::int64_t>> rows_of_column(n);
  // The settle's damping goes on the diagonal of each damped velocity. No other entry is
  // added: an entry that is structurally there but always 0 (an imposer's equation on its
  // own flow) would let KLU's block-triangular ordering pivot on it.
  for (int var : damped_) rows_of_column[var].push_back(var);
  for (const Slot& slot : slots_) {
    const std::size_t num_vars = slot.global_var.size();
    for (std::size_t i = 0; i < slot.global_row.size(); ++i) {
      for (std::size_t j = 0; j < num_vars; ++j) {
        if (slot.structure[i * num_vars + j])
          rows_of_column[slot.global_var[j]].push_back(slot.global_row[i]);
      }
    }
  }
  column_starts_.assign(n + 1, 0);
  row_indices_.clear();
  for (std::size_t col = 0; col < n; ++col) {
    auto& rows = rows_of_column[col];
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    column_starts_[col + 1] = column_starts_[col] + static_cast<std::int64_t>(rows.size());
    row_indices_.insert(row_indices_.end(), rows.begin(), rows.end());
  }
  for (Slot& slot : slots_) {
    const std::size_t num_rows = slot.global_row.size();
    const std::size_t num_vars = slot.global_var.size();
    slot.jacobian_position.assign(num_rows * num_vars, -1);
    for (std::size_t i = 0; i < num_rows; ++i) {
      for (std::size_t j = 0; j < num_vars; ++j) {
        if (!slot.structure[i * num_vars + j]) continue;
        const int col = slot.global_var[j];
        const auto first = row_indices_.begin() + column_starts_[col];
        const auto last = row_indices_.begin() + column_starts_[col + 1];
        slot.jacobian_position[i * num_vars + j] =
            std::lower_bound(first, last, slot.global_row[i]) - row_indices_.begin();
      }
    }
  }
  damped_position_.clear();
  for (int var : damped_) damped_position_.push_back(diagonal_position(var));
  for (Slot& slot : slots_) colour_columns(slot);
}

// Greedy colouring, variables in order: each takes the first colour none of whose
// variables has an entry in one of its rows.
void System::colour_columns(Slot& slot) {
  const std::size_t num_rows = slot.global_row.size();
  const std::size_t num_vars = slot.global_var.size();
  std::vector<std::vector<char>> rows_taken;  // colour -> row -> taken
  slot.colour_of_var.assign(num_vars, -1);
  for (std::size_t j = 0; j < num_vars; ++j) {
    std::size_t colour = 0;
    for (; colour < rows_taken.size(); ++colour) {
      bool clash = false;
      for (std::size_t i = 0; i < num_rows && !clash; ++i)
        clash = slot.structure[i * num_vars + j] && rows_taken[colour][i];
      if (!clash) break;
    }
    if (colour == rows_taken.size()) rows_taken.emplace_back(num_rows, 0);
    for (std::size_t i = 0; i < num_rows; ++i)
      if (slot.structure[i * num_vars + j]) rows_taken[colour][i] = 1;
    slot.colour_of_var[j] = static_cast<int>(colour);
  }
  slot.num_colours = static_cast<int>(rows_taken.size());
  slot.var_of_row_colour.assign(num_rows * rows_taken.size(), -1);
  for (std::size_t i = 0; i < num_rows; ++i) {
    for (std::size_t j = 0; j < num_vars; ++j) {
      if (slot.structure[i * num_vars + j])
        slot.var_of_row_colour[i * rows_taken.size() + slot.colour_of_var[j]] = static_cast<int>(j);
    }
  }
  slot.coloured_jacobians = 0;
}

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
  const Slot& slot = slots_[source.component];
  switch (source.source) {
    case OutputSource::kAcross:
      return slot.port_net[source.index];
    case OutputSource::kVariable:
      return slot.global_var[slot.layout.num_port_vars + source.index];
    case OutputSource::kObservable:
      break;
  }
  return -1;
}

double System::output_value(const Output& source, double t, const double* y, const double* yp) {
  if (source.source == OutputSource::kObservable) {
    evaluate_observables(slots_[source.component], t, y, yp);
    return local_observed_[source.index];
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
}

}  // namespace hpsim
