#include "framework/yaml_text.hpp"

#include <fmt/format.h>

#include <map>
#include <set>

#include "framework/model.hpp"

namespace hpsim {

namespace {

SourceLocation mark_of(const std::string& path, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? SourceLocation{path, 0, 0}
                        : SourceLocation{path, mark.line + 1, mark.column + 1};
}

struct KeyCheck {
  const std::string& path;
  // Offsets of the maps and lists already checked: an alias repeats its anchor's node,
  // and nested aliases would otherwise be walked exponentially often.
  std::set<std::size_t> checked;

  // `where` names the node for messages: the document at the root, then the keys and
  // list entries leading to it ("'variants:' entry 2, 'set:'").
  void visit(const YAML::Node& node, const std::string& where, bool root) {
    if (!node.IsMap() && !node.IsSequence()) return;
    const YAML::Mark mark = node.Mark();
    if (!mark.is_null() && !checked.insert(static_cast<std::size_t>(mark.pos)).second) return;
    if (node.IsSequence()) {
      std::size_t index = 0;
      for (const YAML::Node& element : node) {
        visit(element, fmt::format("{} entry {}", where, ++index), false);
      }
      return;
    }
    std::map<std::string, SourceLocation> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) {
        throw ModelError(mark_of(path, it->first), fmt::format("{}: keys must be names", where));
      }
      const std::string key = it->first.Scalar();
      const auto [first, inserted] = seen.emplace(key, mark_of(path, it->first));
      if (!inserted) {
        throw ModelError(mark_of(path, it->first),
                         fmt::format("{}: duplicate key '{}' (first defined at {})", where, key,
                                     first->second.to_string()));
      }
      visit(it->second, root ? fmt::format("'{}:'", key) : fmt::format("{}, '{}:'", where, key),
            false);
    }
  }
};

}  // namespace

void reject_duplicate_keys(const YAML::Node& root, const std::string& path,
                           const std::string& what) {
  KeyCheck{path, {}}.visit(root, what, true);
}

YAML::Node parse_yaml(const std::string& text, const std::string& path,
                      const std::string& context) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& error) {
    throw ModelError(SourceLocation{path, error.mark.line + 1, error.mark.column + 1},
                     "malformed YAML: " + error.msg + context);
  }
}

YAML::Node parse_yaml_file(const std::string& path, const std::string& what) {
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ModelError(SourceLocation{path, 0, 0}, "cannot open the " + what + " file");
  } catch (const YAML::Exception& error) {
    throw ModelError(SourceLocation{path, error.mark.line + 1, error.mark.column + 1},
                     "malformed YAML: " + error.msg);
  }
}

}  // namespace hpsim
