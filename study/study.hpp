// Studies: many runs of models, their metrics, and a summary table like the paper's.
//
// A comparison study (the default kind) names variants (a model file plus parameter
// overrides), an optional sweep (every combination of the listed values), optional
// repeats (runs averaged together, e.g. over seeds), and the metrics to compute from
// recorded outputs. A sensitivity study (`kind: sensitivity`) names one model and the
// parameters to change one at a time to a low and a high value around it; its cases are
// variants too (the baseline, then each parameter's low and high side). An optimization
// study (`kind: optimize`) names one model, the variables to tune with their bounds, an
// objective, constraints and an NLopt algorithm; its cases are the points the algorithm
// asks for (study/optimize.hpp). Each case runs
// into its own folder; the summary is built from those folders only, so a study split
// across threads, MPI ranks or job-array shards gives the same bytes. See docs/studies.md.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "framework/core/model.hpp"

namespace hpsim {

using Overrides = std::vector<std::pair<std::string, std::string>>;

struct MetricSpec {
  std::string name;        // column name in the summary
  std::string output;      // recorded output it is computed from
  std::string statistic;   // rms mean min max peak_to_peak wk_rms wd_rms wk_vdv wd_vdv
                           // loop_energy loop_force_mode1..4 loop_hysteresis_rebound
                           // loop_hysteresis_compression
  double period = 0.0;     // loop metrics: the stroke period
  double velocity = 0.34;  // loop metrics: branch velocity
  bool lower_is_better = true;
};

struct VariantSpec {
  std::string name;
  std::string model;  // path, relative to the study file's folder when not absolute
  Overrides overrides;
};

enum class StudyKind { kComparison, kSensitivity, kOptimize };

// A design variable of an optimization study: a `--set` name, continuous between `min`
// and `max` (linearly or logarithmically scaled for the optimizer), or enumerated.
struct DesignVariable {
  std::string name;                          // as the study file names it: a column of history.csv
  std::vector<std::string> parameters;       // the `--set` names it sets together (default: name)
  double min = 0.0, max = 0.0, start = 0.0;  // SI
  bool log_scale = false;
  std::string unit;         // the study file's unit of min ("MPa"); "" for a plain number
  double unit_scale = 1.0;  // SI per unit
  // Enumerated (a choice, or whole numbers from min to max): the `--set` values, each the
  // subject of local optimizations of its own; empty for a continuous variable.
  std::vector<std::string> values;
  std::string model_text;  // the model's value, as the model writes it

  bool continuous() const { return values.empty(); }
  // The `--set` value of `si`, in the variable's unit to 10 significant digits (what a
  // case runs with, what history.csv and best.yaml show); the bounds themselves when `si`
  // is at or past one.
  std::string text(double si) const;
};

// An upper or lower limit on a metric of an optimization.
struct DesignConstraint {
  std::size_t metric = 0;  // index into Study::metrics
  bool upper = true;       // metric <= limit; false: metric >= limit
  double limit = 0.0;      // in the metric's unit (as metrics.csv writes it)
  std::string limit_text;  // as the study file gives it ("15 mm")
};

// What `kind: optimize` adds to a study: the variables, the goal and the NLopt algorithm.
// The cases are the evaluations the optimizer asks for; variants[0] is the baseline (the
// model with the study's `set:`), and `repeats` are the robust repeats averaged in each
// evaluation.
struct Optimization {
  std::vector<DesignVariable> variables;
  std::size_t objective = 0;  // index into Study::metrics
  bool maximize = false;
  std::vector<DesignConstraint> constraints;
  std::string algorithm = "cobyla";  // NLopt's, as the study file names it (lower case)
  std::string local_algorithm;       // auglag's subsidiary local algorithm
  int max_evaluations = 0;           // per local optimization
  double xtol_rel = 1e-4, ftol_rel = 0.0;
  double initial_step = 0.1;  // of each continuous variable's scaled range [0, 1]
  // A constraint holds when the metric is past its limit by at most this fraction of the
  // limit (NLopt's constraint tolerance, and what counts as feasible).
  double constraint_tolerance = 1e-4;
  int multistart = 1;
  unsigned seed = 1;  // of the stochastic algorithms; start k uses seed + k
};

// A parameter of a sensitivity study: changed alone to its low and to its high value.
struct Perturbation {
  std::string name;                     // as the study file names it; a row of the summary
  std::vector<std::string> parameters;  // the `--set` names it changes together
  Overrides low, high;                  // their values on each side, as `--set` takes them
  std::string nominal_text;             // the baseline value, as the summary shows it
  std::string low_text, high_text;      // the low and high values, as the summary shows them
  std::optional<double> change;         // the relative change when given as +-x % (0.1)
};

struct StudyCase {
  std::string name;  // folder name: variant, then sweep and repeat values
  int variant = 0;
  int point = 0;  // index of the sweep combination
  int repeat = 0;
  Overrides overrides;  // variant's, then the sweep's and the repeat's
};

struct Study {
  // Every case is a run and a folder: more than this is a mistake in the study file (a
  // sweep of 256^4 points), refused before any case list is built.
  static constexpr std::size_t kMaxCases = 100000;

  // The case names of a sensitivity study: the baseline, and "<parameter>__low|high".
  static constexpr const char* kBaselineCase = "baseline";

  std::string name;
  std::string file;
  StudyKind kind = StudyKind::kComparison;
  // A sensitivity study's variants are its baseline, then each perturbation's low and
  // high side: variants[1 + 2 i] and variants[2 + 2 i] for perturbations[i].
  std::vector<VariantSpec> variants;
  std::vector<Perturbation> perturbations;
  Optimization optimization;  // kind: optimize
  int baseline = 0;
  std::vector<std::pair<std::string, std::vector<std::string>>> sweep;
  std::pair<std::string, std::vector<std::string>> repeats;  // empty name: none
  std::vector<MetricSpec> metrics;
  std::optional<double> t_end;
  double metrics_from = 0.0;
  double max_wall = 0.0;  // s of wall time per case; 0: no limit
  bool strict = false;    // `batch --strict`: a physical-range violation fails its case

  // Both throw std::length_error past kMaxCases (load_study refuses such studies).
  std::vector<StudyCase> cases() const;
  int points() const;
  // variants x sweep points x repeats.
  std::size_t case_count() const;
  std::string point_label(int point) const;  // "" without a sweep
  std::string model_path(const VariantSpec& variant) const;
};

// Throws ModelError (file:line:column) for any error in the study file: among others a
// duplicate key in any map, a variant or study name that is not a single folder name, two
// cases that would share a folder, or more than Study::kMaxCases cases. A sensitivity
// study's model is loaded (with the study's `set:`) to find the parameters' nominal
// values: a parameter the model does not have, a +-x % change of one without a numeric
// value, a change of zero width or a value of the wrong dimension are errors too.
Study load_study(const std::string& path);
// The same from text; model paths are relative to `path`, which need not exist.
Study load_study_from_string(const std::string& text, const std::string& path);

struct CaseResult {
  bool ok = false;
  // A result file cut short or altered (a killed run, a full disk): `error` says which
  // file, which line and what is wrong. The case has to run again.
  bool damaged = false;
  std::string error;
  std::vector<double> values;  // one per metric
  std::vector<std::string> units;
  // Physical-range violations and incidents of a run that completed (warnings.txt).
  std::vector<std::string> warnings;
};

// DIR/cases/<name>
std::string case_folder(const std::string& directory, const StudyCase& study_case);

// Loads each variant's model once, so that the plugins it names are loaded before cases
// run in parallel. A model that does not load is left to its cases to report.
void load_variant_plugins(const Study& study);

// Runs `study_case`, writing DIR/cases/<name>/{result.csv, result.units.csv, metrics.csv}
// (or error.txt). Never throws for a failing model or an unwritable folder: the failure is
// the result. Throws InterruptedError when stopped from outside.
CaseResult run_case(const Study& study, const StudyCase& study_case, const std::string& directory);
// A case's result read back from its folder; std::nullopt if it has not run.
std::optional<CaseResult> read_case(const Study& study, const StudyCase& study_case,
                                    const std::string& directory);
// summary.csv and summary.md from the case folders under each of `directories`: for a
// comparison the metrics per variant and the improvements over the baseline; for a
// sensitivity study each metric at every parameter's low and high value, and the changes
// from the baseline, sorted by their swing.
// Returns the number of cases missing, failed or damaged; the damaged ones' errors are
// added to `damaged` when given. Throws OutputError when the summary cannot be written.
int write_summary(const Study& study, const std::vector<std::string>& directories,
                  const std::string& output_directory, std::vector<std::string>* damaged = nullptr);

}  // namespace hpsim
