// Connections: the nets of `connections:`, merged across subsystem files, and the checks
// of what each net joins (domains, imposers, signal drivers).

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/domain.hpp"
#include "framework/core/suggest.hpp"
#include "framework/netlist/loader_detail.hpp"

namespace hpsim::netlist_detail {

std::vector<PortRef> Loader::resolve_ports(const YAML::Node& node, const Model& model,
                                           bool& direct) {
  if (!node.IsScalar()) fail(node, "expected a port reference 'component.port'");
  const std::string text = node.Scalar();
  const std::size_t dot = text.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == text.size()) {
    fail(node, fmt::format("'{}' is not a port reference of the form 'component.port'", text));
  }
  const std::string component = text.substr(0, dot);
  const std::string port = text.substr(dot + 1);
  if (auto sub = scope_.subsystems.find(component); sub != scope_.subsystems.end()) {
    direct = false;
    auto found = sub->second->ports.find(port);
    if (found == sub->second->ports.end()) {
      std::vector<std::string> ports;
      for (const auto& [name, refs] : sub->second->ports) ports.push_back(name);
      fail(node, fmt::format("subsystem '{}' ({}) has no port '{}'{} (ports: {})", component,
                             sub->second->file, port, did_you_mean(port, ports), join(ports)));
    }
    return found->second;
  }
  auto local = scope_.components.find(component);
  if (local == scope_.components.end()) {
    std::vector<std::string> names;
    for (const auto& [name, index] : scope_.components) names.push_back(name);
    for (const auto& [name, subsystem] : scope_.subsystems) names.push_back(name);
    fail(node, fmt::format("unknown component '{}' in '{}'{}", component, text,
                           did_you_mean(component, names)));
  }
  direct = true;
  const int index = local->second;
  const Declaration& declaration = model.components[index].component->declaration();
  const int port_index = declaration.find_port(port);
  if (port_index < 0) {
    std::vector<std::string> ports;
    for (const auto& spec : declaration.ports) ports.push_back(spec.name);
    fail(node, fmt::format("component '{}' ({}) has no port '{}'{} (ports: {})", component,
                           model.components[index].type->name, port, did_you_mean(port, ports),
                           join(ports)));
  }
  return {PortRef{index, port_index}};
}

void Loader::load_connections(const YAML::Node& node, Model& model) {
  if (!node) return;
  if (!node.IsSequence()) fail(node, "'connections:' must be a list of nets, e.g. - [a.p, b.p]");
  std::map<std::pair<int, int>, std::pair<SourceLocation, std::size_t>> used;  // -> where, net
  for (const YAML::Node& net_node : node) {
    stop_if_interrupted(file_);
    if (!net_node.IsSequence() || net_node.size() < 2) {
      fail(net_node, "a net must be a list of at least two ports, e.g. [orifice.b, volume.a]");
    }
    Net net;
    net.location = where(net_node);
    const PortSpec* first = nullptr;
    std::string first_name;
    const PortSpec* imposer = nullptr;
    std::string imposer_name;
    const PortSpec* driver = nullptr;
    std::string driver_name;
    for (const YAML::Node& port_node : net_node) {
      bool direct = true;
      for (const PortRef& ref : resolve_ports(port_node, model, direct)) {
        const std::string name = model.port_name(ref);
        // A subsystem's port may already be in one of its own nets: the nets merge (see
        // merge_nets_across_files). Only a port this file names twice is an error.
        if (direct) {
          auto [previous, inserted] =
              used.emplace(std::make_pair(ref.component, ref.port),
                           std::make_pair(where(port_node), model.nets.size()));
          if (!inserted && previous->second.second == model.nets.size()) {
            fail(port_node, fmt::format("port '{}' is listed twice in one net (also at {})", name,
                                        previous->second.first.to_string()));
          }
          if (!inserted) {
            fail(port_node, fmt::format("port '{}' is used in two nets (also at {}); list all its "
                                        "connections in one net",
                                        name, previous->second.first.to_string()));
          }
        }
        const PortSpec& spec =
            model.components[ref.component].component->declaration().ports[ref.port];
        if (first == nullptr) {
          first = &spec;
          first_name = name;
        } else if (first->domain != spec.domain) {
          fail(port_node, fmt::format("domain mismatch: '{}' is {} but '{}' is {}", name,
                                      domain_info(spec.domain).name, first_name,
                                      domain_info(first->domain).name));
        }
        if (spec.imposes_across) {
          if (imposer != nullptr) {
            fail(port_node, fmt::format("two components impose the {} of one net: '{}' and '{}'",
                                        domain_info(spec.domain).across_name, imposer_name, name));
          }
          imposer = &spec;
          imposer_name = name;
        }
        if (spec.direction == PortDirection::kOutput) {
          if (driver != nullptr) {
            fail(port_node,
                 fmt::format("signal net has two drivers: '{}' and '{}'", driver_name, name));
          }
          driver = &spec;
          driver_name = name;
        }
        net.ports.push_back(ref);
      }
    }
    if (first == nullptr) continue;  // only unused subsystem ports (`port: ~`)
    if (first->domain == Domain::kSignal && driver == nullptr) {
      fail(net_node, fmt::format("signal net of '{}' has no driver (no output port)", first_name));
    }
    model.nets.push_back(std::move(net));
  }
}

void Loader::merge_nets_across_files(Model& model) {
  // Nets that share a port (a subsystem's port connected inside and outside it) are
  // one net: union-find over the nets, by port.
  std::vector<int> parent(model.nets.size());
  std::iota(parent.begin(), parent.end(), 0);
  // Iterative, with path compression: a chain of subsystems links their nets one after
  // another into a tree as deep as the chain, which a recursive find would follow on the
  // call stack.
  const auto root = [&](int n) {
    int top = n;
    while (parent[top] != top) top = parent[top];
    while (parent[n] != top) n = std::exchange(parent[n], top);
    return top;
  };
  std::map<std::pair<int, int>, int> net_of_port;
  for (std::size_t n = 0; n < model.nets.size(); ++n) {
    for (const PortRef& ref : model.nets[n].ports) {
      auto [found, inserted] = net_of_port.emplace(std::make_pair(ref.component, ref.port), n);
      if (!inserted) parent[root(static_cast<int>(n))] = root(found->second);
    }
  }
  std::map<int, Net> merged;
  std::vector<int> order;
  for (std::size_t n = 0; n < model.nets.size(); ++n) {
    const int r = root(static_cast<int>(n));
    auto [target, inserted] = merged.emplace(r, Net{{}, model.nets[n].location});
    if (inserted) order.push_back(r);
    for (const PortRef& ref : model.nets[n].ports) {
      if (std::find_if(target->second.ports.begin(), target->second.ports.end(),
                       [&](const PortRef& p) {
                         return p.component == ref.component && p.port == ref.port;
                       }) == target->second.ports.end()) {
        target->second.ports.push_back(ref);
      }
    }
  }
  if (order.size() == model.nets.size()) return;
  std::vector<Net> nets;
  for (int r : order) {
    Net& net = merged[r];
    // The rules each file checked on its nets, again on the merged ones.
    int imposers = 0, drivers = 0;
    std::string names;
    for (const PortRef& ref : net.ports) {
      const PortSpec& spec =
          model.components[ref.component].component->declaration().ports[ref.port];
      const PortSpec& first = model.components[net.ports[0].component]
                                  .component->declaration()
                                  .ports[net.ports[0].port];
      names += (names.empty() ? "" : ", ") + model.port_name(ref);
      if (spec.domain != first.domain) {
        throw ModelError(net.location,
                         fmt::format("domain mismatch in the net of '{}' and '{}'",
                                     model.port_name(net.ports[0]), model.port_name(ref)));
      }
      imposers += spec.imposes_across ? 1 : 0;
      drivers += spec.direction == PortDirection::kOutput ? 1 : 0;
    }
    if (imposers > 1) {
      throw ModelError(net.location,
                       fmt::format("two components impose the value of one net: {}", names));
    }
    if (drivers > 1)
      throw ModelError(net.location, fmt::format("signal net has two drivers: {}", names));
    nets.push_back(std::move(net));
  }
  model.nets = std::move(nets);
}

void Loader::check_signal_inputs(const Model& model) {
  std::set<std::pair<int, int>> connected;
  for (const Net& net : model.nets) {
    for (const PortRef& ref : net.ports) connected.emplace(ref.component, ref.port);
    check_unavailable_driver(model, net);
    check_signal_units(model, net);
  }
  for (std::size_t c = 0; c < model.components.size(); ++c) {
    const auto& ports = model.components[c].component->declaration().ports;
    for (std::size_t p = 0; p < ports.size(); ++p) {
      if (ports[p].direction != PortDirection::kInput || ports[p].optional) continue;
      if (connected.count({static_cast<int>(c), static_cast<int>(p)}) == 0) {
        throw ModelError(model.components[c].location,
                         fmt::format("signal input '{}.{}' has no driver: connect it to a signal "
                                     "output",
                                     model.components[c].name, ports[p].name));
      }
    }
  }
}

// A signal output without a finite value under its component's parameters (the rate of a
// road that steps) may feed only inputs that do not read it.
void Loader::check_unavailable_driver(const Model& model, const Net& net) {
  const auto spec = [&](const PortRef& ref) -> const PortSpec& {
    return model.components[ref.component].component->declaration().ports[ref.port];
  };
  const auto driver = std::find_if(net.ports.begin(), net.ports.end(), [&](const PortRef& ref) {
    return spec(ref).direction == PortDirection::kOutput;
  });
  if (driver == net.ports.end() || spec(*driver).unavailable.empty()) return;
  for (const PortRef& ref : net.ports) {
    if (spec(ref).direction != PortDirection::kInput || spec(ref).unread) continue;
    const ComponentInstance& source = model.components[driver->component];
    throw ModelError(net.location,
                     fmt::format("'{}' feeds '{}', but component '{}' ({}) has no value for "
                                 "output '{}': {}",
                                 model.port_name(*driver), model.port_name(ref), source.name,
                                 source.type->name, spec(*driver).name, spec(*driver).unavailable));
  }
}

// A signal output that declares a unit may feed an input that declares one only of its
// dimension; a port that declares none (a gain, a filter, a source without `unit:`) is
// not checked.
void Loader::check_signal_units(const Model& model, const Net& net) {
  const auto spec = [&](const PortRef& ref) -> const PortSpec& {
    return model.components[ref.component].component->declaration().ports[ref.port];
  };
  const auto driver = std::find_if(net.ports.begin(), net.ports.end(), [&](const PortRef& ref) {
    return spec(ref).direction == PortDirection::kOutput;
  });
  if (driver == net.ports.end() || spec(*driver).unit.empty()) return;
  const std::string& carried = spec(*driver).unit;
  const Dimension dimension = parse_unit(carried).dimension;
  for (const PortRef& ref : net.ports) {
    const std::string& expected = spec(ref).unit;
    if (spec(ref).direction != PortDirection::kInput || expected.empty()) continue;
    const Dimension wanted = parse_unit(expected).dimension;
    if (wanted == dimension) continue;
    throw ModelError(
        net.location,
        fmt::format("'{}' carries {} but '{}' expects {}, of another dimension "
                    "(a signal.gain between them converts)",
                    model.port_name(*driver), carried, model.port_name(ref), expected));
  }
}

}  // namespace hpsim::netlist_detail
