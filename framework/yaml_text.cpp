#include "framework/yaml_text.hpp"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <istream>
#include <streambuf>

#include "framework/interruption.hpp"
#include "framework/model.hpp"

namespace hpsim {

namespace {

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
