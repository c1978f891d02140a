#include "framework/io/schematic.hpp"

#include <fmt/format.h>

#include <map>
#include <set>
#include <sstream>
#include <vector>

namespace hpsim {

namespace {

struct NetStyle {
  const char* colour;
  const char* attributes;
  const char* legend;
};

NetStyle style_of(Domain domain) {
  switch (domain) {
    case Domain::kHydraulic:
      return {"#1f5fbf", "penwidth=2.2", "hydraulic"};
    case Domain::kTranslational:
      return {"#2e8b3a", "penwidth=1.4", "translational"};
    case Domain::kRotational:
      return {"#8b5a2b", "penwidth=1.4, style=dashed", "rotational"};
    case Domain::kSignal:
      return {"#777777", "penwidth=1.0, style=dotted", "signal"};
  }
  return {"black", "", "?"};
}

std::vector<std::string> split_name(const std::string& qualified) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t dot = qualified.find('.'); dot != std::string::npos;
       dot = qualified.find('.', start)) {
    parts.push_back(qualified.substr(start, dot - start));
    start = dot + 1;
  }
  parts.push_back(qualified.substr(start));
  return parts;
}

std::string joined(const std::vector<std::string>& parts, std::size_t count) {
  std::string text;
  for (std::size_t i = 0; i < count; ++i) text += (i ? "." : "") + parts[i];
  return text;
}

// Record labels give {, }, |, <, > and quotes a meaning of their own.
std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (std::string_view("{}|<>\"\\").find(c) != std::string_view::npos) out += '\\';
    out += c;
  }
  return out;
}

constexpr std::size_t kOutside = static_cast<std::size_t>(-1);  // not drawn

// A box of the drawing: one component, or a closed subsystem standing for several.
struct Box {
  std::string id;
  std::string label;
  std::vector<std::string> cluster;  // the open subsystems it sits in, outermost first
};

struct Cluster {
  std::map<std::string, Cluster> inner;
  std::vector<const Box*> boxes;
};

void write_cluster(std::ostringstream& out, const Cluster& cluster, const std::string& path,
                   int indent) {
  const std::string pad(static_cast<std::size_t>(indent) * 2, ' ');
  for (const Box* box : cluster.boxes)
    out << pad << box->id << " [label=\"" << box->label << "\"];\n";
  for (const auto& [name, inner] : cluster.inner) {
    const std::string inner_path = path.empty() ? name : path + "." + name;
    out << pad << "subgraph \"cluster_" << inner_path << "\" {\n"
        << pad << "  label=\"" << escaped(name) << "\"; style=rounded; color=\"#999999\";\n";
    write_cluster(out, inner, inner_path, indent + 1);
    out << pad << "}\n";
  }
}

}  // namespace

std::string schematic_dot(const Model& model, int depth, const std::string& within) {
  const std::size_t within_levels = within.empty() ? 0 : split_name(within).size();
  const auto inside = [&](const std::string& name) {
    return within.empty() || name.rfind(within + ".", 0) == 0;
  };
  bool any_inside = false;
  std::vector<Box> boxes;
  std::map<std::string, std::size_t> closed_boxes;  // closed subsystem -> its box
  std::map<std::string, int> closed_counts;
  std::vector<std::size_t> box_of(model.components.size());
  std::vector<bool> drawn_ports(model.components.size());
  for (std::size_t i = 0; i < model.components.size(); ++i) {
    const ComponentInstance& instance = model.components[i];
    if (!inside(instance.name)) {
      box_of[i] = kOutside;
      continue;
    }
    any_inside = true;
    const std::vector<std::string> parts = split_name(instance.name);
    const auto first = parts.begin() + static_cast<std::ptrdiff_t>(within_levels);
    const std::size_t levels = parts.size() - 1 - within_levels;
    if (depth >= 0 && levels > static_cast<std::size_t>(depth)) {
      const std::string closed = joined(parts, within_levels + static_cast<std::size_t>(depth) + 1);
      ++closed_counts[closed];
      auto [found, added] = closed_boxes.emplace(closed, boxes.size());
      if (added) {
        boxes.push_back({fmt::format("b{}", boxes.size()), "", {first, first + depth}});
      }
      box_of[i] = found->second;
      continue;
    }
    // Signal inputs on the left and outputs on the right; of the other ports the first
    // half on the left: a two-port's a and b then sit on either side, and the circuit
    // reads from left to right.
    const auto& ports = instance.component->declaration().ports;
    const std::size_t left_count = ports.size() / 2;
    std::string left, right;
    for (std::size_t p = 0; p < ports.size(); ++p) {
      const bool on_left = ports[p].direction == PortDirection::kAcausal
                               ? p < left_count
                               : ports[p].direction == PortDirection::kInput;
      std::string& side = on_left ? left : right;
      side += fmt::format("{}<p{}> {}", side.empty() ? "" : "|", p, escaped(ports[p].name));
    }
    std::string label =
        escaped(parts.back()) + "\\n" + escaped(instance.type ? instance.type->name : "");
    // Under rankdir=LR a record's top level stacks vertically, each brace level flips it.
    if (!left.empty()) label = "{" + left + "}|" + label;
    if (!right.empty()) label += "|{" + right + "}";
    boxes.push_back(
        {fmt::format("b{}", boxes.size()), "{" + label + "}", {first, parts.end() - 1}});
    box_of[i] = boxes.size() - 1;
    drawn_ports[i] = true;
  }
  if (!any_inside) {
    throw ModelError({model.file, 0, 0},
                     fmt::format("no component of {} is inside '{}'", model.name, within));
  }
  for (const auto& [closed, index] : closed_boxes) {
    boxes[index].label = fmt::format("{{{}\\n(subsystem, {} components)}}",
                                     escaped(split_name(closed).back()), closed_counts[closed]);
  }

  Cluster top;
  for (const Box& box : boxes) {
    Cluster* cluster = &top;
    for (const std::string& name : box.cluster) cluster = &cluster->inner[name];
    cluster->boxes.push_back(&box);
  }

  std::ostringstream out;
  out << "digraph \"" << escaped(model.name) << "\" {\n"
      << "  rankdir=LR; compound=true; fontname=Helvetica; fontsize=11;\n"
      << "  node [shape=record, fontname=Helvetica, fontsize=10];\n"
      << "  edge [arrowhead=none];\n";
  write_cluster(out, top, "", 1);

  int junctions = 0;
  std::set<Domain> domains;
  for (const Net& net : model.nets) {
    struct End {
      std::string anchor;
      PortDirection direction;
    };
    std::vector<End> ends;
    std::set<std::string> seen;
    Domain domain = Domain::kHydraulic;
    for (const PortRef& ref : net.ports) {
      if (box_of[ref.component] == kOutside) continue;
      const PortSpec& port =
          model.components[ref.component].component->declaration().ports[ref.port];
      domain = port.domain;
      const std::string& box = boxes[box_of[ref.component]].id;
      const std::string anchor =
          drawn_ports[ref.component] ? fmt::format("{}:p{}", box, ref.port) : box;
      if (seen.insert(anchor).second) ends.push_back({anchor, port.direction});
    }
    if (ends.size() < 2) continue;
    domains.insert(domain);
    const NetStyle style = style_of(domain);
    const std::string attributes = fmt::format("color=\"{}\", {}", style.colour, style.attributes);
    if (domain == Domain::kSignal) {
      const End* source = &ends.front();
      for (const End& end : ends) {
        if (end.direction == PortDirection::kOutput) source = &end;
      }
      for (const End& end : ends) {
        if (&end == source) continue;
        out << fmt::format("  {} -> {} [{}, arrowhead=normal];\n", source->anchor, end.anchor,
                           attributes);
      }
    } else if (ends.size() == 2) {
      out << fmt::format("  {} -> {} [{}];\n", ends[0].anchor, ends[1].anchor, attributes);
    } else {
      const std::string junction = fmt::format("j{}", junctions++);
      out << fmt::format("  {} [shape=point, width=0.08, color=\"{}\"];\n", junction, style.colour);
      for (const End& end : ends) {
        out << fmt::format("  {} -> {} [{}];\n", end.anchor, junction, attributes);
      }
    }
  }

  out << "  subgraph cluster_legend {\n    label=\"nets\"; style=dashed; color=\"#bbbbbb\";\n";
  int legend = 0;
  for (Domain domain : domains) {
    const NetStyle style = style_of(domain);
    out << fmt::format(
        "    legend{0}a [shape=point, width=0.02]; legend{0}b [shape=plaintext, label=\"{1}\"];\n"
        "    legend{0}a -> legend{0}b [color=\"{2}\", {3}{4}];\n",
        legend, style.legend, style.colour, style.attributes,
        domain == Domain::kSignal ? ", arrowhead=normal" : "");
    ++legend;
  }
  out << "  }\n}\n";
  return out.str();
}

}  // namespace hpsim
