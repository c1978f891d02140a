// The load of a netlist: its sections in the order they depend on each other. Each section's
// reader is in its own file of framework/netlist/ (see loader_detail.hpp).
#include "framework/netlist/netlist.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/yaml_text.hpp"
#include "framework/netlist/loader_detail.hpp"

namespace hpsim {

namespace netlist_detail {

void Loader::load(const YAML::Node& root) {
  check_top_level_keys(root);
  Model& model = context_.model;
  model.file = file_;
  model.name = root["model"] ? root["model"].as<std::string>()
                             : std::filesystem::path(file_).stem().string();
  load_plugins(root["plugins"]);
  include_parameters(root["include_parameters"]);
  load_parameters(root["parameters"]);
  apply_parameter_overrides();
  parameters_.evaluate_all();
  record_parameter_lookups();
  record_model_parameters();
  load_fluid(root["fluid"], model);
  if (!root["components"]) fail(root, "the netlist has no 'components:' section");
  load_components(root["components"], model);
  load_connections(root["connections"], model);
  resolve_observed_inputs(model);
  merge_nets_across_files(model);
  check_overrides_consumed(model);
  check_signal_inputs(model);
  load_outputs(root["outputs"], model);
  load_trim(root["trim"], model);
  load_simulation(root["simulation"], model);
}

Model load_parsed(ParsedNetlist& netlist, const LoadOptions& options,
                  std::map<std::string, ParameterLookup>* lookups) {
  Model model;
  LoadContext context{options,
                      model,
                      {},
                      {},
                      {netlist.path},
                      {file_identity(netlist.path)},
                      0,
                      std::move(netlist.files),
                      lookups};
  Loader loader(netlist.path, netlist.lines, context, "");
  try {
    loader.load(netlist.root);
  } catch (const YAML::Exception& error) {
    netlist.files = std::move(context.parsed_files);
    throw ModelError(SourceLocation{netlist.path, error.mark.line + 1, error.mark.column + 1},
                     "unexpected YAML structure: " + error.msg);
  } catch (...) {
    netlist.files = std::move(context.parsed_files);
    throw;
  }
  netlist.files = std::move(context.parsed_files);
  return model;
}

}  // namespace netlist_detail

namespace {

Model load_with_lookups(const std::string& text, const std::string& path,
                        const LoadOptions& options,
                        std::map<std::string, ParameterLookup>* lookups) {
  netlist_detail::ParsedNetlist netlist{
      path, parse_yaml(text, path), netlist_detail::lines_of(text), {}};
  Model model = netlist_detail::load_parsed(netlist, options, lookups);
  if (!model.trim.empty()) netlist_detail::find_trim_effects(netlist, options, model);
  return model;
}

std::string netlist_text(const std::string& path) {
  return read_yaml_text(path, "netlist", SourceLocation{path, 0, 0});
}

}  // namespace

Model load_model_from_string(const std::string& text, const std::string& path,
                             const LoadOptions& options) {
  return load_with_lookups(text, path, options, nullptr);
}

Model load_model(const std::string& path, const LoadOptions& options) {
  return load_model_from_string(netlist_text(path), path, options);
}

Model load_model_with_lookups(const std::string& path, const LoadOptions& options,
                              const std::vector<std::string>& names,
                              std::vector<ParameterLookup>& lookups) {
  std::map<std::string, ParameterLookup> by_name;
  for (const std::string& name : names) by_name.emplace(name, ParameterLookup{});
  Model model = load_with_lookups(netlist_text(path), path, options, &by_name);
  lookups.clear();
  for (const std::string& name : names) lookups.push_back(by_name.at(name));
  return model;
}

}  // namespace hpsim
