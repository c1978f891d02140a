#include "framework/netlist/model_library.hpp"

#include <dlfcn.h>
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "framework/core/model.hpp"
#include "framework/core/yaml_text.hpp"

namespace hpsim {

namespace {

namespace fs = std::filesystem;

// <prefix>/share/hpsim/models beside the installed library, found from this library's own
// file (<prefix>/lib/libhpsim_netlist.so); the source tree's models/ in a build tree.
std::string installed_library() {
  Dl_info info{};
  if (::dladdr(reinterpret_cast<void*>(&model_library_folders), &info) != 0 &&
      info.dli_fname != nullptr) {
    std::error_code error;
    const fs::path library = fs::canonical(info.dli_fname, error);
    if (!error) {
      const fs::path installed = library.parent_path().parent_path() / "share/hpsim/models";
      if (fs::is_directory(installed, error)) return installed.string();
    }
  }
  return HPSIM_BUILD_MODEL_LIBRARY;
}

bool is_subsystem_file(const fs::path& path) {
  try {
    const YAML::Node root = YAML::LoadFile(path.string());
    return root.IsMap() && root["subsystem"];
  } catch (const YAML::Exception&) {
    return false;
  }
}

std::string comment_after(const std::string& text, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return "";
  const std::size_t line_end = text.find('\n', static_cast<std::size_t>(mark.pos));
  const std::string rest =
      text.substr(static_cast<std::size_t>(mark.pos),
                  line_end == std::string::npos ? std::string::npos : line_end - mark.pos);
  const std::size_t hash = rest.find(" #");
  if (hash == std::string::npos) return "";
  std::string comment = rest.substr(hash + 2);
  comment.erase(0, comment.find_first_not_of(' '));
  return comment;
}

}  // namespace

std::vector<std::string> model_library_folders() {
  std::vector<std::string> folders;
  if (const char* path = std::getenv("HPSIM_PATH")) {
    std::string entries = path;
    std::size_t start = 0;
    while (start <= entries.size()) {
      const std::size_t end = std::min(entries.find(':', start), entries.size());
      if (end > start) folders.push_back(entries.substr(start, end - start));
      start = end + 1;
    }
  }
  folders.push_back(installed_library());
  return folders;
}

std::string find_model_file(const std::string& relative, const std::string& netlist_file,
                            std::vector<std::string>* searched) {
  const fs::path given(relative);
  std::vector<fs::path> candidates = {fs::path(netlist_file).parent_path() / given};
  if (given.is_relative()) {
    for (const std::string& folder : model_library_folders())
      candidates.push_back(fs::path(folder) / given);
  }
  for (const fs::path& candidate : candidates) {
    std::error_code error;
    if (fs::is_regular_file(candidate, error)) return candidate.lexically_normal().string();
    if (searched != nullptr) searched->push_back(candidate.lexically_normal().string());
  }
  return "";
}

std::vector<std::string> library_subsystems() {
  std::set<std::string> found;
  for (const std::string& folder : model_library_folders()) {
    std::error_code error;
    if (!fs::is_directory(folder, error)) continue;
    for (auto entry = fs::recursive_directory_iterator(folder, error);
         entry != fs::recursive_directory_iterator(); entry.increment(error)) {
      if (error) break;
      if (entry->path().extension() != ".yaml" || !entry->is_regular_file()) continue;
      if (is_subsystem_file(entry->path())) {
        found.insert(fs::relative(entry->path(), folder).string());
      }
    }
  }
  return {found.begin(), found.end()};
}

namespace {

// An entry as the file writes it: a value, ~, or an output's {of or value: ..., unit: U}
// as "body.x - wheel.x [mm]".
std::string shown_entry(const YAML::Node& entry) {
  if (entry.IsScalar()) return entry.Scalar();
  if (entry.IsNull()) return "~";
  const YAML::Node what = entry.IsMap() ? (entry["of"] ? entry["of"] : entry["value"]) : entry;
  if (!entry.IsMap() || !what.IsScalar()) return "(map)";
  const YAML::Node unit = entry["unit"];
  return unit && unit.IsScalar() ? fmt::format("{} [{}]", what.Scalar(), unit.Scalar())
                                 : what.Scalar();
}

}  // namespace

std::string describe_subsystem_file(const std::string& path) {
  const std::string text = read_yaml_text(path, "subsystem", SourceLocation{path, 0, 0});
  const YAML::Node root = parse_yaml(text, path);
  if (!root.IsMap() || !root["subsystem"]) {
    throw ModelError(SourceLocation{path, 0, 0},
                     "not a subsystem file: it has no top-level 'subsystem:' key (`hpsim "
                     "describe` takes a component type or a subsystem file)");
  }
  std::string out = fmt::format("subsystem {} ({})\n", root["subsystem"].Scalar(), path);
  const auto section = [&](const std::string& source, const YAML::Node& node,
                           const std::string& title, bool values) {
    if (!node || !node.IsMap() || node.size() == 0) return;
    out += fmt::format("\n{}:\n", title);
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string value = shown_entry(it->second);
      const std::string comment =
          comment_after(source, it->second.IsNull() ? it->first : it->second);
      out += fmt::format("  {:<28} {}{}\n", it->first.Scalar(), values ? value : "-> " + value,
                         comment.empty() ? "" : "  # " + comment);
    }
  };
  section(text, root["ports"], "ports (name -> what it connects to; ~: optional, left open)",
          false);
  section(text, root["parameters"], "parameters (defaults as written; set them on the instance)",
          true);
  if (const YAML::Node included = root["include_parameters"]; included && included.IsScalar()) {
    const std::string file = (fs::path(path).parent_path() / included.Scalar()).string();
    const std::string included_text = read_yaml_text(file, "parameter", SourceLocation{path, 0, 0});
    section(included_text, parse_yaml(included_text, file),
            fmt::format("parameters of {} (defaults; set them on the instance)", included.Scalar()),
            true);
  }
  section(text, root["outputs"], "outputs", false);
  return out;
}

}  // namespace hpsim
