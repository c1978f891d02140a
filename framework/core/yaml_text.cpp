#include "framework/core/yaml_text.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <istream>
#include <map>
#include <optional>
#include <set>
#include <streambuf>
#include <vector>

#include "framework/core/interruption.hpp"
#include "framework/core/model.hpp"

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

constexpr std::size_t kPieceBytes = std::size_t{1} << 16;

std::string size_text(std::uintmax_t bytes) {
  return fmt::format("{:.3g} MiB", static_cast<double>(bytes) / (1 << 20));
}

// Serves the text to yaml-cpp a piece at a time, polling for SIGINT and SIGTERM between
// pieces: yaml-cpp builds its nodes as it reads, so this bounds how long a parse runs on
// after a signal.
class InterruptibleText final : public std::streambuf {
 public:
  InterruptibleText(const std::string& text, const std::string& path) : text_(text), path_(path) {
    next_piece();
  }

 protected:
  int_type underflow() override {
    if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
    if (served_ == text_.size()) return traits_type::eof();
    throw_if_interrupted("while parsing " + path_);
    next_piece();
    return traits_type::to_int_type(*gptr());
  }

 private:
  void next_piece() {
    const std::size_t size = std::min(piece_.size(), text_.size() - served_);
    std::copy_n(text_.begin() + static_cast<std::ptrdiff_t>(served_), size, piece_.begin());
    served_ += size;
    setg(piece_.data(), piece_.data(), piece_.data() + size);
  }

  const std::string& text_;
  const std::string& path_;
  std::size_t served_ = 0;
  std::array<char, kPieceBytes> piece_{};
};

// yaml-cpp reports its nesting limit as "bad file", which misleads: it is the only
// error with that message a parse from a stream can give.
bool is_nesting_limit(const YAML::Exception& error) {
  return error.msg == YAML::ErrorMsg::BAD_FILE;
}

}  // namespace

void reject_duplicate_keys(const YAML::Node& root, const std::string& path,
                           const std::string& what) {
  KeyCheck{path, {}}.visit(root, what, true);
}

namespace {

// The first tab in a line's indentation, up to `last_line` (1-based): YAML indents with
// spaces only, and yaml-cpp's own message for a tab ("illegal map value") does not say so.
std::optional<SourceLocation> tab_in_indentation(const std::string& text, const std::string& path,
                                                 int last_line) {
  int line = 1;
  std::size_t start = 0;
  while (start <= text.size() && line <= last_line) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    for (std::size_t i = start; i < end && (text[i] == ' ' || text[i] == '\t'); ++i) {
      if (text[i] == '\t') return SourceLocation{path, line, static_cast<int>(i - start) + 1};
    }
    start = end + 1;
    ++line;
  }
  return std::nullopt;
}

// Where the innermost '{' or '[' still open at line `last_line` was opened (quotes and
// comments skipped): yaml-cpp reports an unclosed flow collection where it gives up, often
// lines later.
std::optional<SourceLocation> unclosed_flow(const std::string& text, const std::string& path,
                                            int last_line) {
  std::vector<SourceLocation> open;
  int line = 1, column = 0;
  char quote = 0;
  bool comment = false;
  for (std::size_t i = 0; i < text.size() && line <= last_line; ++i) {
    const char c = text[i];
    ++column;
    if (c == '\n') {
      ++line;
      column = 0;
      comment = false;
      continue;
    }
    if (comment) continue;
    if (quote != 0) {
      if (c == quote) quote = 0;
      continue;
    }
    if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#' && (i == 0 || text[i - 1] == ' ' || text[i - 1] == '\t')) {
      comment = true;
    } else if (c == '{' || c == '[') {
      open.push_back(SourceLocation{path, line, column});
    } else if ((c == '}' || c == ']') && !open.empty()) {
      open.pop_back();
    }
  }
  if (open.empty()) return std::nullopt;
  return open.back();
}

}  // namespace

YAML::Node parse_yaml(const std::string& text, const std::string& path,
                      const std::string& context) {
  InterruptibleText buffer(text, path);
  std::istream input(&buffer);
  try {
    return YAML::Load(input);
  } catch (const YAML::Exception& error) {
    const SourceLocation where{path, error.mark.line + 1, error.mark.column + 1};
    if (is_nesting_limit(error)) {
      throw ModelError(
          where, fmt::format("YAML nested deeper than {} levels{}", kMaxYamlNesting, context));
    }
    if (const auto tab = tab_in_indentation(text, path, where.line)) {
      throw ModelError(*tab,
                       "malformed YAML: a tab in the indentation (YAML indents with "
                       "spaces only)" +
                           context);
    }
    if (error.msg.find("flow not found") != std::string::npos) {
      if (const auto opened = unclosed_flow(text, path, where.line)) {
        throw ModelError(
            *opened, fmt::format("malformed YAML: this '{}' is not closed (the parser gave "
                                 "up at line {}, column {}){}",
                                 error.msg.find("map") != std::string::npos ? "{" : "[", where.line,
                                 where.column, context));
      }
    }
    throw ModelError(where, "malformed YAML: " + error.msg + context);
  }
}

std::string read_yaml_text(const std::string& path, const std::string& what,
                           const SourceLocation& named_at) {
  // stat() first: opening a FIFO would block until a writer came, and /dev/zero would
  // never end.
  const auto cannot = [&](const char* verb) {
    return ModelError(named_at, fmt::format("cannot {} the {} file '{}'", verb, what, path));
  };
  struct stat status {};
  if (::stat(path.c_str(), &status) != 0) throw cannot("open");
  if (!S_ISREG(status.st_mode)) {
    throw ModelError(named_at, fmt::format("the {} file '{}' is not a regular file (a directory, "
                                           "a device or a FIFO)",
                                           what, path));
  }
  const auto too_large = [&](const std::string& how_large) {
    return ModelError(named_at, fmt::format("the {} file '{}' {} the limit of {} for a YAML file",
                                            what, path, how_large, size_text(kMaxYamlFileBytes)));
  };
  const auto stated_size = static_cast<std::uintmax_t>(status.st_size);
  if (stated_size > kMaxYamlFileBytes) {
    throw too_large(fmt::format("is {}, more than", size_text(stated_size)));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw cannot("open");
  // The size stat() gave can be wrong (a file still growing, a /proc file), so the limit
  // is kept while reading too.
  std::string text;
  text.reserve(static_cast<std::size_t>(stated_size));
  std::array<char, kPieceBytes> piece{};
  while (in) {
    throw_if_interrupted("while reading " + path);
    in.read(piece.data(), static_cast<std::streamsize>(piece.size()));
    text.append(piece.data(), static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxYamlFileBytes) throw too_large("grew while it was read past");
  }
  if (in.bad()) throw cannot("read");
  return text;
}

YAML::Node parse_yaml_file(const std::string& path, const std::string& what) {
  return parse_yaml(read_yaml_text(path, what, SourceLocation{path, 0, 0}), path);
}

}  // namespace hpsim
