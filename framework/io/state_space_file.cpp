#include "framework/io/state_space_file.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <stdexcept>

#include "framework/core/model.hpp"
#include "framework/core/yaml_text.hpp"
#include "framework/io/output_file.hpp"

namespace hpsim {

namespace {

void emit_matrix(YAML::Emitter& out, const char* key, const Eigen::MatrixXd& matrix) {
  out << YAML::Key << key << YAML::Value << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < matrix.rows(); ++i) {
    out << YAML::Flow << YAML::BeginSeq;
    for (Eigen::Index j = 0; j < matrix.cols(); ++j) out << matrix(i, j);
    out << YAML::EndSeq;
  }
  out << YAML::EndSeq;
}

std::vector<std::string> default_names(const std::vector<std::string>& names, const char* stem,
                                       Eigen::Index count) {
  if (static_cast<Eigen::Index>(names.size()) == count) return names;
  std::vector<std::string> made;
  for (Eigen::Index i = 0; i < count; ++i) made.push_back(fmt::format("{}{}", stem, i + 1));
  return made;
}

}  // namespace

void write_state_space(const StateSpaceModel& model, const std::string& path) {
  model.check();
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  if (!model.source.empty()) out << YAML::Comment(model.source) << YAML::Newline;
  out << YAML::BeginMap;
  out << YAML::Key << "kind" << YAML::Value << (model.discrete ? "discrete" : "continuous");
  if (model.discrete) {
    out << YAML::Key << "sample_time" << YAML::Value << model.sample_time << YAML::Comment("s");
  }
  out << YAML::Key << "states" << YAML::Value << YAML::Flow
      << default_names(model.states, "x", model.num_states());
  out << YAML::Key << "inputs" << YAML::Value << YAML::Flow
      << default_names(model.inputs, "u", model.num_inputs());
  out << YAML::Key << "outputs" << YAML::Value << YAML::Flow
      << default_names(model.outputs, "y", model.num_outputs());
  if (static_cast<int>(model.input_units.size()) == model.num_inputs() && model.num_inputs() > 0)
    out << YAML::Key << "input_units" << YAML::Value << YAML::Flow << model.input_units;
  if (static_cast<int>(model.output_units.size()) == model.num_outputs() && model.num_outputs() > 0)
    out << YAML::Key << "output_units" << YAML::Value << YAML::Flow << model.output_units;
  emit_matrix(out, "A", model.A);
  emit_matrix(out, "B", model.B);
  emit_matrix(out, "C", model.C);
  emit_matrix(out, "D", model.D);
  if (model.K.size() > 0) emit_matrix(out, "K", model.K);
  if (model.fit_percent >= 0.0)
    out << YAML::Key << "fit_percent" << YAML::Value << model.fit_percent;
  out << YAML::EndMap;
  // Written whole or not at all: a half-written model must not be read by a controller.
  write_file_atomically(path, std::string(out.c_str()) + "\n");
}

namespace {

SourceLocation located(const std::string& path, const YAML::Node& node) {
  return SourceLocation{path, node.Mark().line + 1, node.Mark().column + 1};
}

Eigen::MatrixXd read_matrix(const std::string& path, const YAML::Node& root, const char* key,
                            bool required) {
  const YAML::Node node = root[key];
  if (!node) {
    if (required)
      throw ModelError(located(path, root), fmt::format("state-space model has no '{}:'", key));
    return {};
  }
  if (!node.IsSequence())
    throw ModelError(located(path, node), fmt::format("'{}' must be a list of rows", key));
  const auto rows = static_cast<Eigen::Index>(node.size());
  Eigen::Index cols = -1;
  Eigen::MatrixXd matrix;
  for (Eigen::Index i = 0; i < rows; ++i) {
    const YAML::Node row = node[static_cast<std::size_t>(i)];
    if (!row.IsSequence()) {
      throw ModelError(located(path, row),
                       fmt::format("row {} of '{}' must be a list of numbers", i + 1, key));
    }
    if (cols < 0) {
      cols = static_cast<Eigen::Index>(row.size());
      matrix.resize(rows, cols);
    } else if (static_cast<Eigen::Index>(row.size()) != cols) {
      throw ModelError(
          located(path, row),
          fmt::format("row {} of '{}' has {} entries, row 1 has {}", i + 1, key, row.size(), cols));
    }
    for (Eigen::Index j = 0; j < cols; ++j) {
      const YAML::Node entry = row[static_cast<std::size_t>(j)];
      try {
        matrix(i, j) = entry.as<double>();
      } catch (const YAML::Exception&) {
        throw ModelError(located(path, entry),
                         fmt::format("'{}' row {} entry {} must be a number, not '{}'", key, i + 1,
                                     j + 1, entry.IsScalar() ? entry.Scalar() : "a list"));
      }
      if (!std::isfinite(matrix(i, j))) {
        throw ModelError(located(path, entry),
                         fmt::format("'{}' row {} entry {} is not finite", key, i + 1, j + 1));
      }
    }
  }
  return matrix;
}

std::vector<std::string> read_names(const YAML::Node& root, const char* key) {
  std::vector<std::string> names;
  if (const YAML::Node node = root[key]; node && node.IsSequence()) {
    for (const YAML::Node& name : node) names.push_back(name.Scalar());
  }
  return names;
}

}  // namespace

StateSpaceModel read_state_space(const std::string& path) {
  const YAML::Node root = parse_yaml_file(path, "state-space model");
  if (!root.IsMap())
    throw ModelError(located(path, root), "a state-space model must be a YAML map");
  StateSpaceModel model;
  const std::string kind = root["kind"] ? root["kind"].Scalar() : "";
  if (kind != "discrete" && kind != "continuous") {
    throw ModelError(located(path, root["kind"] ? root["kind"] : root),
                     "'kind:' must be 'discrete' or 'continuous'");
  }
  model.discrete = kind == "discrete";
  if (model.discrete) {
    const YAML::Node period = root["sample_time"];
    if (!period || !period.IsScalar())
      throw ModelError(located(path, root), "a discrete model needs 'sample_time:' [s]");
    try {
      model.sample_time = period.as<double>();
    } catch (const YAML::Exception&) {
      throw ModelError(located(path, period), "'sample_time' must be a number of seconds");
    }
  }
  model.A = read_matrix(path, root, "A", true);
  model.B = read_matrix(path, root, "B", true);
  model.C = read_matrix(path, root, "C", true);
  model.D = read_matrix(path, root, "D", false);
  if (model.D.size() == 0) model.D = Eigen::MatrixXd::Zero(model.C.rows(), model.B.cols());
  model.K = read_matrix(path, root, "K", false);
  model.states = read_names(root, "states");
  model.inputs = read_names(root, "inputs");
  model.outputs = read_names(root, "outputs");
  model.input_units = read_names(root, "input_units");
  model.output_units = read_names(root, "output_units");
  if (root["fit_percent"]) model.fit_percent = root["fit_percent"].as<double>(-1.0);
  try {
    model.check();
  } catch (const std::invalid_argument& error) {
    throw ModelError(located(path, root), error.what());
  }
  return model;
}

}  // namespace hpsim
