// The YAML a netlist is read from: locations of its nodes, checks of its keys, and the
// files a load reads, each parsed once.

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "framework/core/suggest.hpp"
#include "framework/core/yaml_text.hpp"
#include "framework/netlist/loader_detail.hpp"

namespace hpsim::netlist_detail {

namespace {

const std::set<std::string> kTopLevelKeys = {
    "model",      "description", "plugins", "include_parameters", "parameters", "fluid",
    "components", "connections", "outputs", "simulation",         "trim"};

}  // namespace

SourceLocation location_of(const std::string& file, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return SourceLocation{file, 0, 0};
  return SourceLocation{file, mark.line + 1, mark.column + 1};
}

SourceLocation at_offset(SourceLocation where, std::size_t offset) {
  if (where.line > 0) where.column += static_cast<int>(offset);
  return where;
}

std::string file_identity(const std::string& path) {
  std::error_code error;
  const std::filesystem::path resolved = std::filesystem::weakly_canonical(path, error);
  return error ? path : resolved.string();
}

std::shared_ptr<const std::vector<std::string>> lines_of(const std::string& text) {
  auto lines = std::make_shared<std::vector<std::string>>();
  std::istringstream stream(text);
  for (std::string line; std::getline(stream, line);) lines->push_back(line);
  return lines;
}

std::string comment_at(const std::vector<std::string>& lines, const SourceLocation& where) {
  const int line = where.line - 1;
  if (line < 0 || line >= static_cast<int>(lines.size())) return "";
  const std::string& text = lines[line];
  const std::size_t hash = text.find(" #", static_cast<std::size_t>(std::max(where.column - 1, 0)));
  if (hash == std::string::npos) return "";
  const std::size_t start = text.find_first_not_of(' ', hash + 2);
  return start == std::string::npos ? "" : text.substr(start);
}

ValueSource Loader::value_source(const YAML::Node& node) const {
  ValueSource source{node.IsScalar() ? node.Scalar() : "", where(node), node};
  const int line = source.where.line - 1;
  const int column = source.where.column - 1;
  const std::vector<std::string>& lines = *lines_;
  if (line >= 0 && line < static_cast<int>(lines.size()) &&
      column < static_cast<int>(lines[line].size())) {
    const char first = lines[line][column];
    if (first == '"' || first == '\'') source.where.column += 1;
  }
  return source;
}

void Loader::check_map_keys(const YAML::Node& map, const std::string& what) {
  std::map<std::string, SourceLocation> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar()) fail(it->first, fmt::format("{}: keys must be names", what));
    const std::string key = it->first.Scalar();
    auto [previous, inserted] = seen.emplace(key, where(it->first));
    if (!inserted) {
      fail(it->first, fmt::format("{}: duplicate name '{}' (first defined at {})", what, key,
                                  previous->second.to_string()));
    }
  }
}

void Loader::check_top_level_keys(const YAML::Node& root) {
  if (!root.IsMap())
    fail(root, "a netlist must be a YAML map with 'components:' and 'connections:'");
  check_map_keys(root, "netlist");
  for (auto it = root.begin(); it != root.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (kTopLevelKeys.count(key) == 0) {
      fail(it->first,
           fmt::format("unknown top-level key '{}'{} (expected one of: model, description, "
                       "plugins, include_parameters, parameters, fluid, components, "
                       "connections, outputs, simulation, trim)",
                       key, did_you_mean(key, {kTopLevelKeys.begin(), kTopLevelKeys.end()})));
    }
  }
}

const ParsedFile& Loader::parsed_file(const std::string& path, const std::string& what,
                                      const SourceLocation& named_at,
                                      const std::string& context_text) {
  const std::string key = file_identity(path);
  if (auto found = context_.parsed_files.find(key); found != context_.parsed_files.end()) {
    return found->second;
  }
  const std::string text = read_yaml_text(path, what, named_at);
  ParsedFile parsed{parse_yaml(text, path, context_text), lines_of(text)};
  return context_.parsed_files.emplace(key, std::move(parsed)).first->second;
}

}  // namespace hpsim::netlist_detail
