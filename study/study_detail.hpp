// What the kinds of study share, between study/study.cpp (comparisons, and the study file's
// common parts), study/sensitivity.cpp and study/optimize_study.cpp. Internal to the library (it
// exposes yaml-cpp).
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>
#include <vector>

#include "framework/core/model.hpp"
#include "framework/netlist/netlist.hpp"
#include "study/study.hpp"

namespace hpsim::study_detail {

// Where `node` is in `file`; a missing node has no mark (line 0).
SourceLocation located(const std::string& file, const YAML::Node& node);
[[noreturn]] void fail(const std::string& file, const YAML::Node& node, const std::string& message);
// The node's text; anything but a scalar is an error naming `what`.
std::string scalar(const std::string& file, const YAML::Node& node, const std::string& what);
// A `set:` map of parameter: value (empty when `node` is missing).
Overrides read_overrides(const std::string& file, const YAML::Node& node);
// Names that head a column (or row) of the summary: no ',', '"', '|' or control characters.
void check_column_name(const std::string& file, const YAML::Node& node, const std::string& what,
                       const std::string& name);
// Names that name a folder: not a path, not '.' or '..'.
void check_folder_name(const std::string& file, const YAML::Node& node, const std::string& what,
                       const std::string& name);
// The variant's model file exists; the error is located at `node` (its 'model:').
void check_model_exists(const std::string& file, const YAML::Node& node, const Study& study,
                        const VariantSpec& variant);
// Rank 0's last step of `batch` and `optimize`: runs `finish` (the summary and the files)
// and returns its exit status. An interruption or an error is reported on stderr and becomes
// the status (128 + the signal, or 1): under MPI the other ranks wait for it.
int closing_status(const std::function<int()>& finish);
// How the baseline variant's model loads: its overrides and the study's t_end.
LoadOptions baseline_options(const Study& study, const VariantSpec& baseline);
// The baseline variant's model, loaded to look up `names` (the parameters a sensitivity or
// optimization study changes) into `lookups`; a load error is located at `model_node`.
Model load_baseline(const std::string& file, const YAML::Node& model_node, const Study& study,
                    const VariantSpec& baseline, const std::vector<std::string>& names,
                    std::vector<ParameterLookup>& lookups);
// A metric of the study file's `metrics:` (or an optimization's objective or constraint):
// {output, statistic, name, period, velocity, better}.
MetricSpec read_metric(const std::string& file, const YAML::Node& entry);
// A folder-safe form of a parameter value: "20 ms" -> "20ms", "1/3" -> "1_3".
std::string slug(const std::string& text);
// "__seed_3": what a case's folder name gets for its repeat; "" without repeats.
std::string repeat_suffix(const Study& study, int repeat);
// A map of parameter: [values] (`sweep:`, `repeats:`), each value giving a case folder
// name of its own; `what` names the key in messages.
std::vector<std::pair<std::string, std::vector<std::string>>> read_lists(const std::string& file,
                                                                         const YAML::Node& node,
                                                                         const std::string& what);
// Numbers as the summaries and metrics.csv write them: 10 significant digits.
std::string format_value(double value);
// A summary cell: the value, or n/a for NaN.
std::string shown(double value);

// A sensitivity study's model, set and parameters from its file (study.cpp reads the
// rest: name, metrics, settings).
void read_sensitivity(const YAML::Node& root, const std::string& path, Study& study);

// An optimization study's model, set, variables, objective, constraints, robust repeats,
// algorithm and multistart (study.cpp reads the rest).
void read_optimization(const YAML::Node& root, const std::string& path, Study& study);

// The NLopt algorithms an optimization study can name: the derivative-free ones (a
// simulation gives no gradient).
struct NloptAlgorithm {
  std::string name;          // as the study file names it: cobyla
  std::string nlopt_name;    // as NLopt does: LN_COBYLA
  bool global = false;       // searches the whole box (needs max_evaluations)
  bool constraints = false;  // takes inequality constraints
  bool stochastic = false;   // draws random numbers (seeded)
  std::string description;
};
const std::vector<NloptAlgorithm>& nlopt_algorithms();
const NloptAlgorithm* find_nlopt_algorithm(const std::string& name);

// What load_model says of `--set name=...` for a name the model does not have (with the
// loader's "did you mean").
std::string unknown_parameter_message(const Study& study, const VariantSpec& baseline,
                                      const std::string& name);

// The cases' results read back from their folders.
struct StudyResults {
  int variants = 0;
  // Mean over the repeats of each metric, per sweep point and variant
  // ([point * variants + variant][metric]); NaN where no case has a result.
  std::vector<std::vector<double>> values;
  std::vector<std::string> units;     // per metric
  std::vector<std::string> problems;  // "case: not run", "case: failed: ..."
  std::vector<std::string> warned;    // "case: warning" of cases that completed

  double value(int point, int variant, std::size_t metric) const {
    return values[static_cast<std::size_t>(point * variants + variant)][metric];
  }
};

// Each case's first usable result under `directories`; the damaged ones' errors are added
// to `damaged` when given.
StudyResults collect_results(const Study& study, const std::vector<std::string>& directories,
                             std::vector<std::string>* damaged);
// The summary's closing sections: physical-range warnings and cases without results.
std::string notes_markdown(const StudyResults& results);
// summary.csv and summary.md in `output_directory`, both written out before either
// replaces an older one.
void write_summary_files(const std::string& output_directory, const std::string& csv,
                         const std::string& markdown);
// The sensitivity study's summary texts: {csv, markdown}.
std::pair<std::string, std::string> sensitivity_summary(const Study& study,
                                                        const StudyResults& results);

}  // namespace hpsim::study_detail
