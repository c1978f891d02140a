// hpsim._hpsim: the Python extension module over the library the CLI uses. Loading,
// simulation, linearization and studies run with the GIL released; the pure-Python
// package (hpsim/__init__.py) adds the pandas conversions. See docs/python.md.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/complex.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <complex>
#include <condition_variable>
#include <csignal>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <variant>
#include <vector>

#include "framework/assembly/system.hpp"
#include "framework/core/describe.hpp"
#include "framework/core/interruption.hpp"
#include "framework/core/plugin.hpp"
#include "framework/core/suggest.hpp"
#include "framework/core/units.hpp"
#include "framework/io/output_file.hpp"
#include "framework/netlist/model_library.hpp"
#include "framework/netlist/netlist.hpp"
#include "solvers/linearize.hpp"
#include "solvers/simulator.hpp"
#include "study/batch.hpp"
#include "study/case_metrics.hpp"
#include "study/study.hpp"

namespace py = pybind11;

namespace {

// The thread that imported the module: the only one Python delivers signals to.
std::thread::id python_main_thread;

// hpsim.HpsimError and its subclasses, created at import.
PyObject* hpsim_error = nullptr;
PyObject* netlist_error = nullptr;
PyObject* simulation_error = nullptr;
PyObject* plugin_error = nullptr;

// Raises `type(message)` with the attributes `attributes` set on the exception.
void raise_with(PyObject* type, const std::string& message, const py::dict& attributes) {
  py::object error = py::reinterpret_borrow<py::object>(type)(message);
  for (const auto& [name, value] : attributes) py::setattr(error, name, value);
  PyErr_SetObject(type, error.ptr());
}

void translate_exception(std::exception_ptr pending) {
  try {
    if (pending) std::rethrow_exception(pending);
  } catch (const hpsim::ModelError& error) {
    py::dict attributes;
    attributes["file"] = error.where().file;
    attributes["line"] = error.where().line;
    attributes["column"] = error.where().column;
    attributes["reason"] = error.message();
    raise_with(netlist_error, error.what(), attributes);
  } catch (const hpsim::SimulationError& error) {
    py::dict attributes;
    attributes["time"] =
        std::isnan(error.time()) ? py::none() : py::object(py::float_(error.time()));
    attributes["culprits"] = error.culprits();
    raise_with(simulation_error, error.what(), attributes);
  } catch (const hpsim::PluginError& error) {
    raise_with(plugin_error, error.what(), py::dict());
  } catch (const hpsim::InterruptedError& error) {
    PyErr_SetString(PyExc_KeyboardInterrupt, error.what());
  } catch (const hpsim::UnitError& error) {
    PyErr_SetString(PyExc_ValueError, error.what());
  } catch (const hpsim::OutputError& error) {
    PyErr_SetString(PyExc_OSError, error.what());
  } catch (const std::invalid_argument& error) {
    PyErr_SetString(PyExc_ValueError, error.what());
  } catch (const py::error_already_set&) {
    throw;
  } catch (const py::builtin_exception&) {
    throw;
  } catch (const std::exception& error) {
    raise_with(hpsim_error, error.what(), py::dict());
  }
}

// A time, length or any quantity given as a number in SI or as text with a unit ("5 s").
using QuantityArgument = std::variant<double, std::string>;

double in_si(const QuantityArgument& argument, const std::string& unit, const std::string& what) {
  if (const double* number = std::get_if<double>(&argument)) return *number;
  try {
    return hpsim::parse_value_as(std::get<std::string>(argument), unit);
  } catch (const hpsim::UnitError& error) {
    throw std::invalid_argument(fmt::format("{}: {}", what, error.what()));
  }
}

// `set=` values: text as the netlist writes it, or a number as its text (`--set seed=3`).
std::string netlist_text(const py::handle& value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value) || py::isinstance<py::float_>(value)) {
    return py::repr(value).cast<std::string>();
  }
  throw py::type_error(fmt::format("a set= value must be text or a number, not {}",
                                   py::repr(value.get_type()).cast<std::string>()));
}

hpsim::Overrides overrides_of(const std::optional<py::dict>& settings) {
  hpsim::Overrides overrides;
  if (!settings) return overrides;
  for (const auto& [name, value] : *settings) {
    overrides.emplace_back(name.cast<std::string>(), netlist_text(value));
  }
  return overrides;
}

// Keeps a run's outputs as one contiguous column each, handed to numpy without a copy.
// From the thread that imported hpsim it checks for Ctrl-C a few times a second, taking
// the GIL only for that: a KeyboardInterrupt stops the run like SIGINT stops `hpsim run`.
class ColumnRecorder final : public hpsim::OutputSink {
 public:
  ColumnRecorder(std::size_t outputs, std::size_t expected_rows)
      : columns_(outputs), watches_signals_(std::this_thread::get_id() == python_main_thread) {
    times_.reserve(expected_rows);
    for (std::vector<double>& column : columns_) column.reserve(expected_rows);
  }

  void record(double t, std::span<const double> values) override {
    times_.push_back(t);
    for (std::size_t j = 0; j < columns_.size(); ++j) columns_[j].push_back(values[j]);
    if (watches_signals_) check_signals(t);
  }

  std::vector<double>& times() { return times_; }
  std::vector<std::vector<double>>& columns() { return columns_; }

 private:
  void check_signals(double t) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_check_ < std::chrono::milliseconds(100)) return;
    last_check_ = now;
    bool interrupted = false;
    {
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;
        PyErr_Clear();
      }
    }
    if (interrupted) {
      throw hpsim::InterruptedError(
          fmt::format("interrupted (KeyboardInterrupt) at t = {:.9g} s", t));
    }
  }

  std::vector<double> times_;
  std::vector<std::vector<double>> columns_;
  bool watches_signals_;
  std::chrono::steady_clock::time_point last_check_ = std::chrono::steady_clock::now();
};

// A vector moved into a read-only numpy array that owns it.
py::array_t<double> numpy_owning(std::vector<double>&& values) {
  auto* owned = new std::vector<double>(std::move(values));
  py::capsule free_when_done(
      owned, [](void* pointer) { delete static_cast<std::vector<double>*>(pointer); });
  py::array_t<double> array(static_cast<py::ssize_t>(owned->size()), owned->data(), free_when_done);
  array.attr("flags").attr("writeable") = false;
  return array;
}

py::array_t<double> numpy_matrix(const Eigen::MatrixXd& matrix) {
  py::array_t<double> array({matrix.rows(), matrix.cols()});
  auto view = array.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < matrix.rows(); ++i) {
    for (Eigen::Index j = 0; j < matrix.cols(); ++j) view(i, j) = matrix(i, j);
  }
  return array;
}

// A parameter of a loaded model: one of its netlist's (and subsystem instances') own
// parameters, or a parameter of one of its components.
struct Parameter {
  std::string name;  // as set= names it: "k_s", "damper.precharge", "body.mass"
  py::object value;  // SI float; int, bool, str or list for other kinds; None for a word
  std::string unit;  // SI unit; "" for text, words and dimensionless values
  std::string text;  // a netlist parameter's as written (or given by set=); else the value
  std::string description;
  std::string kind;   // "model" (a netlist parameter) or "component"
  py::object bounds;  // (lower, upper) in SI for a component's numeric parameter, else None
};

py::object parameter_value(const hpsim::ParameterSpec& spec, const hpsim::ParameterValue& value) {
  switch (spec.kind) {
    case hpsim::ParameterKind::kReal:
      return py::float_(value.real);
    case hpsim::ParameterKind::kInteger:
      return py::int_(value.integer);
    case hpsim::ParameterKind::kBoolean:
      return py::bool_(value.boolean);
    case hpsim::ParameterKind::kRealList:
      return py::cast(value.list);
    case hpsim::ParameterKind::kChoice:
    case hpsim::ParameterKind::kText:
      break;
  }
  return py::str(value.text);
}

std::vector<Parameter> parameters_of(const hpsim::Model& model) {
  std::vector<Parameter> parameters;
  for (const hpsim::ModelParameter& parameter : model.parameters) {
    const std::string unit = parameter.value && !parameter.value->dimension.dimensionless()
                                 ? parameter.value->dimension.name()
                                 : "";
    parameters.push_back({parameter.name,
                          parameter.value ? py::object(py::float_(parameter.value->value))
                                          : py::object(py::str(parameter.text)),
                          unit, parameter.text, parameter.comment, "model", py::none()});
  }
  for (const hpsim::ComponentInstance& instance : model.components) {
    const hpsim::Declaration& declaration = instance.component->declaration();
    for (std::size_t i = 0; i < declaration.parameters.size(); ++i) {
      const hpsim::ParameterSpec& spec = declaration.parameters[i];
      const bool numeric = spec.kind == hpsim::ParameterKind::kReal ||
                           spec.kind == hpsim::ParameterKind::kInteger ||
                           spec.kind == hpsim::ParameterKind::kRealList;
      const std::string unit = numeric && spec.unit != "1" ? spec.unit : "";
      const hpsim::ParameterValue& value = declaration.parameter_values.at(i);
      parameters.push_back(
          {instance.name + "." + spec.name, parameter_value(spec, value), unit,
           spec.kind == hpsim::ParameterKind::kReal ? fmt::format("{}", value.real) : value.text,
           spec.description, "component",
           numeric ? py::object(py::make_tuple(spec.bounds.lower, spec.bounds.upper))
                   : py::none()});
    }
  }
  return parameters;
}

py::dict statistics_dict(const hpsim::SolverStatistics& stats, double wall_time) {
  py::dict values;
  values["steps"] = stats.steps;
  values["residual_evaluations"] = stats.residual_evaluations;
  values["jacobian_evaluations"] = stats.jacobian_evaluations;
  values["nonlinear_iterations"] = stats.nonlinear_iterations;
  values["error_test_failures"] = stats.error_test_failures;
  values["convergence_failures"] = stats.convergence_failures;
  values["events"] = stats.zero_crossing_events;
  values["sample_hits"] = stats.sample_hits;
  values["restarts"] = stats.restarts;
  values["unknowns"] = stats.unknowns;
  values["nonzeros"] = stats.nonzeros;
  values["linear_solver"] = stats.linear_solver;
  values["wall_time"] = wall_time;
  py::dict trimmed;
  for (const hpsim::TrimmedValue& value : stats.trimmed) trimmed[py::str(value.name)] = value.value;
  values["trimmed"] = trimmed;
  values["warnings"] = hpsim::summarize_warnings(stats);
  return values;
}

// A finished run: the model it ran (for its metrics), the outputs and the statistics.
struct Result {
  std::shared_ptr<const hpsim::Model> model;
  py::array_t<double> time;
  std::vector<std::string> names;
  std::vector<std::string> units;
  std::vector<py::array_t<double>> columns;
  py::dict stats;

  const py::array_t<double>& column(const std::string& name) const {
    for (std::size_t j = 0; j < names.size(); ++j) {
      if (names[j] == name) return columns[j];
    }
    if (name == "time") return time;
    throw py::key_error(fmt::format("'{}' is not an output of {}{} (outputs: {})", name,
                                    model->name, hpsim::did_you_mean(name, names),
                                    fmt::join(names, ", ")));
  }

  // "rms:sprung_acc" -> (statistic, output); "iso2631" is the Wk-weighted RMS.
  static hpsim::MetricSpec metric_spec(const std::string& text) {
    const std::size_t colon = text.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
      throw std::invalid_argument(fmt::format(
          "metric '{}' is not of the form statistic:output (e.g. rms:sprung_acc)", text));
    }
    hpsim::MetricSpec metric;
    metric.name = text;
    metric.statistic = text.substr(0, colon);
    metric.output = text.substr(colon + 1);
    if (metric.statistic == "iso2631") metric.statistic = "wk_rms";
    if (!hpsim::study_detail::computes_statistic(metric.statistic)) {
      throw std::invalid_argument(fmt::format(
          "metric '{}': unknown statistic '{}' (rms, mean, min, max, peak_to_peak, absmax, "
          "crest_factor, p1..p99, wk_rms or iso2631, wd_rms, wk_vdv, wd_vdv, loop_*)",
          text, metric.statistic));
    }
    return metric;
  }

  // The metrics as a study computes them (study/case_metrics.hpp), from the recorded rows.
  std::vector<std::tuple<std::string, double, std::string>> metrics(
      const std::vector<std::string>& specs, const std::optional<QuantityArgument>& from,
      double period, double velocity) const {
    hpsim::Study study;
    study.name = model->name;
    study.metrics_from = from ? in_si(*from, "s", "from") : model->settings.t_start;
    for (const std::string& text : specs) {
      hpsim::MetricSpec metric = metric_spec(text);
      metric.period = period;
      metric.velocity = velocity;
      if (metric.statistic.starts_with("loop_") && !(period > 0.0)) {
        throw std::invalid_argument(
            fmt::format("metric '{}': loop statistics need period= (the stroke period)", text));
      }
      study.metrics.push_back(metric);
    }
    hpsim::study_detail::check_metrics_before_run(study, *model);
    hpsim::study_detail::CaseMetrics case_metrics(study, *model, nullptr);
    const auto times = time.unchecked<1>();
    std::vector<const double*> data;
    for (const py::array_t<double>& column : columns) data.push_back(column.data());
    std::vector<double> row(columns.size());
    for (py::ssize_t i = 0; i < times.shape(0); ++i) {
      for (std::size_t j = 0; j < data.size(); ++j) row[j] = data[j][i];
      case_metrics.record(times(i), row);
    }
    std::vector<std::tuple<std::string, double, std::string>> values;
    for (std::size_t k = 0; k < study.metrics.size(); ++k) {
      values.emplace_back(specs[k], case_metrics.value(k), case_metrics.unit(k));
    }
    return values;
  }
};

// A mode of the linearization.
struct ModeInfo {
  std::complex<double> eigenvalue;
  double frequency = 0.0;
  double damping_ratio = 0.0;
  std::vector<std::pair<std::string, double>> participation;
};

struct Linearization {
  double time = 0.0;
  std::vector<ModeInfo> modes;
  py::array_t<double> A, B, C, D;
  std::vector<std::string> states, inputs, outputs;
  bool discrete = false;
  double sample_time = 0.0;
};

// The run options of hpsim.load() and Model.run(), added to `options`.
void apply_run_options(hpsim::LoadOptions& options, const std::optional<QuantityArgument>& t_end,
                       const std::optional<QuantityArgument>& output_interval,
                       const std::optional<QuantityArgument>& max_wall, std::optional<bool> strict,
                       const std::optional<py::dict>& set) {
  if (t_end) options.t_end = in_si(*t_end, "s", "t_end");
  if (output_interval) {
    const double interval = in_si(*output_interval, "s", "output_interval");
    if (!(interval > 0.0)) throw std::invalid_argument("output_interval must be > 0");
    options.output_interval = interval;
  }
  if (max_wall) {
    const double limit = in_si(*max_wall, "s", "max_wall");
    if (!(limit > 0.0)) throw std::invalid_argument("max_wall must be > 0");
    options.max_wall = limit;
  }
  if (strict) options.strict = *strict;
  for (auto& override : overrides_of(set)) options.overrides.push_back(std::move(override));
}

// A loaded netlist. Each run loads it again (components keep caches that serve one
// simulation at a time), so runs of one Model in several threads share nothing.
class ModelHandle {
 public:
  ModelHandle(std::string path, std::optional<std::string> text, hpsim::LoadOptions options)
      : path_(std::move(path)), text_(std::move(text)), options_(std::move(options)) {
    model_ = std::make_shared<const hpsim::Model>(load(options_));
  }

  const hpsim::Model& model() const { return *model_; }
  const std::string& path() const { return path_; }

  hpsim::Model load(const hpsim::LoadOptions& options) const {
    return text_ ? hpsim::load_model_from_string(*text_, path_, options)
                 : hpsim::load_model(path_, options);
  }

  hpsim::LoadOptions options_with(const std::optional<QuantityArgument>& t_end,
                                  const std::optional<QuantityArgument>& output_interval,
                                  const std::optional<QuantityArgument>& max_wall,
                                  std::optional<bool> strict,
                                  const std::optional<py::dict>& set) const {
    hpsim::LoadOptions options = options_;
    apply_run_options(options, t_end, output_interval, max_wall, strict, set);
    return options;
  }

  Result run(const hpsim::LoadOptions& options) const {
    const auto start = std::chrono::steady_clock::now();
    std::shared_ptr<const hpsim::Model> model;
    std::vector<double> times;
    std::vector<std::vector<double>> columns;
    hpsim::SolverStatistics stats;
    {
      py::gil_scoped_release released;
      auto loaded = std::make_shared<hpsim::Model>(load(options));
      hpsim::System system(*loaded);
      const hpsim::SimulationSettings& settings = loaded->settings;
      const double rows = (settings.t_end - settings.t_start) / settings.output_interval + 2.0;
      ColumnRecorder recorder(loaded->outputs.size(), static_cast<std::size_t>(rows));
      stats = hpsim::simulate(system, settings, recorder);
      times = std::move(recorder.times());
      columns = std::move(recorder.columns());
      model = std::move(loaded);
    }
    Result result;
    result.model = model;
    result.time = numpy_owning(std::move(times));
    for (std::size_t j = 0; j < columns.size(); ++j) {
      result.names.push_back(model->outputs[j].name);
      result.units.push_back(model->outputs[j].unit);
      result.columns.push_back(numpy_owning(std::move(columns[j])));
    }
    result.stats = statistics_dict(
        stats, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return result;
  }

  Linearization linearize(const hpsim::LoadOptions& options, const std::vector<std::string>& inputs,
                          const std::vector<std::string>& outputs,
                          const std::optional<QuantityArgument>& discrete) const {
    std::optional<double> period;
    if (discrete) {
      period = in_si(*discrete, "s", "discrete");
      if (!(*period > 0.0)) throw std::invalid_argument("discrete: the sample time must be > 0");
    }
    Linearization result;
    hpsim::StateSpaceModel linear;
    std::vector<hpsim::Mode> modes;
    {
      py::gil_scoped_release released;
      const hpsim::Model model = load(options);
      hpsim::System system(model);
      std::vector<double> y, yp;
      hpsim::start_state(system, model.settings, y, yp);
      result.time = model.settings.t_start;
      modes = hpsim::linear_modes(system, result.time, y, yp);
      std::vector<int> input_nets;
      for (const std::string& reference : inputs)
        input_nets.push_back(hpsim::driven_signal_net(system, reference));
      linear = hpsim::linear_state_space(system, result.time, y, yp, input_nets,
                                         hpsim::outputs_named(model, outputs));
      if (period) linear = hpsim::discretize(linear, *period);
    }
    for (const hpsim::Mode& mode : modes) {
      result.modes.push_back(
          {mode.eigenvalue, mode.frequency, mode.damping_ratio, mode.participation});
    }
    result.A = numpy_matrix(linear.A);
    result.B = numpy_matrix(linear.B);
    result.C = numpy_matrix(linear.C);
    result.D = numpy_matrix(linear.D);
    result.states = linear.states;
    result.inputs = linear.inputs;
    result.outputs = linear.outputs;
    result.discrete = linear.discrete;
    result.sample_time = linear.sample_time;
    return result;
  }

 private:
  std::string path_;
  std::optional<std::string> text_;
  hpsim::LoadOptions options_;
  std::shared_ptr<const hpsim::Model> model_;
};

std::shared_ptr<ModelHandle> load_handle(std::string path, std::optional<std::string> text,
                                         hpsim::LoadOptions options) {
  py::gil_scoped_release released;
  return std::make_shared<ModelHandle>(std::move(path), std::move(text), std::move(options));
}

// A study file, loaded (and checked) once.
struct StudyHandle {
  std::string path;
  hpsim::Study study;
};

// The Python callables a batch reports to, called from its threads with the GIL taken
// for the call. An exception in one stops the batch; run_batch_interruptibly() raises it.
class BatchCallbacks {
 public:
  BatchCallbacks(std::optional<py::function> progress, std::optional<py::function> message)
      : progress_(std::move(progress)), message_(std::move(message)) {}

  void attach(hpsim::BatchOptions& options) {
    if (progress_) {
      options.on_progress = [this](const hpsim::BatchProgress& progress) {
        call(*progress_, [&] {
          py::dict state;
          state["done"] = progress.done;
          state["failed"] = progress.failed;
          state["total"] = progress.total;
          state["elapsed"] = progress.elapsed;
          state["eta"] =
              std::isnan(progress.eta) ? py::none() : py::object(py::float_(progress.eta));
          return state;
        });
      };
    }
    if (message_) {
      options.on_message = [this](const std::string& line) {
        call(*message_, [&] { return py::str(line); });
      };
    }
  }

  // Raises the first exception a callable raised, if any (with the GIL held).
  void raise_failure() {
    if (!failure_) return;
    PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(failure_.ptr())), failure_.ptr());
    throw py::error_already_set();
  }
  bool failed() const { return failed_; }

 private:
  template <class Argument>
  void call(const py::function& function, Argument&& argument) {
    py::gil_scoped_acquire gil;
    if (failure_) return;
    try {
      function(argument());
    } catch (py::error_already_set& error) {
      failure_ = error.value();
      failed_ = true;
      hpsim::request_interruption(SIGINT);
    }
  }

  std::optional<py::function> progress_, message_;
  py::object failure_;  // touched with the GIL held only
  std::atomic<bool> failed_{false};
};

// `hpsim batch` from Python: runs in a thread of its own while this one waits with the GIL
// released, waking a few times a second to let Python see Ctrl-C, which stops the batch
// as SIGINT stops `hpsim batch` (finished cases stay for resume=True).
int run_batch_interruptibly(hpsim::BatchOptions options, BatchCallbacks& callbacks) {
  callbacks.attach(options);
  std::exception_ptr failure;
  int status = 0;
  bool finished = false;
  std::mutex mutex;
  std::condition_variable done;
  std::thread batch([&] {
    try {
      status = hpsim::run_batch(options);
    } catch (...) {
      failure = std::current_exception();
    }
    const std::lock_guard lock(mutex);
    finished = true;
    done.notify_all();
  });
  bool interrupted = false;
  for (;;) {
    {
      py::gil_scoped_release released;
      std::unique_lock lock(mutex);
      if (done.wait_for(lock, std::chrono::milliseconds(100), [&] { return finished; })) break;
    }
    if (!interrupted && PyErr_CheckSignals() != 0) {
      PyErr_Clear();
      interrupted = true;
      hpsim::request_interruption(SIGINT);
    }
  }
  {
    py::gil_scoped_release released;
    batch.join();
  }
  if (interrupted || callbacks.failed()) hpsim::clear_interruption();
  callbacks.raise_failure();
  if (interrupted) {
    throw hpsim::InterruptedError(
        "interrupted (KeyboardInterrupt); the finished cases are kept (resume=True goes on)");
  }
  if (failure) std::rethrow_exception(failure);
  return status;
}

}  // namespace

PYBIND11_MODULE(_hpsim, module) {
  python_main_thread = std::this_thread::get_id();
  module.doc() = "hpsim's library: load, run, linearize and study netlists (see docs/python.md)";

  hpsim_error = PyErr_NewExceptionWithDoc("hpsim.HpsimError",
                                          "An error of hpsim; str() is the message the CLI prints.",
                                          PyExc_RuntimeError, nullptr);
  netlist_error = PyErr_NewExceptionWithDoc(
      "hpsim.NetlistError",
      "An error in a netlist, a study file or a set= value: file, line and column (1-based; 0 "
      "when unknown) locate it, reason is the message without the location.",
      hpsim_error, nullptr);
  simulation_error = PyErr_NewExceptionWithDoc(
      "hpsim.SimulationError",
      "A run that failed: time (s, or None) is where, culprits names the unknowns or "
      "components the message blames.",
      hpsim_error, nullptr);
  plugin_error = PyErr_NewExceptionWithDoc(
      "hpsim.PluginError", "A plugin that could not be loaded (missing, not a plugin, wrong ABI).",
      hpsim_error, nullptr);
  module.add_object("HpsimError", py::handle(hpsim_error));
  module.add_object("NetlistError", py::handle(netlist_error));
  module.add_object("SimulationError", py::handle(simulation_error));
  module.add_object("PluginError", py::handle(plugin_error));
  py::register_exception_translator(translate_exception);

  py::class_<Parameter>(module, "Parameter", "A parameter of a loaded model.")
      .def_readonly("name", &Parameter::name, "The name set= takes: 'k_s', 'body.mass'.")
      .def_readonly("value", &Parameter::value,
                    "The value in SI (float), or an int, bool, str or list for other kinds.")
      .def_readonly("unit", &Parameter::unit, "The SI unit of value; '' when dimensionless.")
      .def_readonly("text", &Parameter::text,
                    "A netlist parameter's value as written (or as set= gave it); a component "
                    "parameter's value as text.")
      .def_readonly("description", &Parameter::description,
                    "A component parameter's description, or the comment on a netlist "
                    "parameter's line.")
      .def_readonly("kind", &Parameter::kind,
                    "'model' (the netlist's or a subsystem instance's) or 'component'.")
      .def_readonly("bounds", &Parameter::bounds,
                    "(lower, upper) in SI for a numeric component parameter, else None.")
      .def("__repr__", [](const Parameter& p) {
        return fmt::format("Parameter({}={}{})", p.name, py::repr(p.value).cast<std::string>(),
                           p.unit.empty() ? "" : " " + p.unit);
      });

  py::class_<Result>(module, "Result",
                     "The outputs of a run: time and one array per output, in SI or the unit "
                     "the netlist asked for (units).")
      .def_readonly("time", &Result::time, "Output times [s], a read-only float64 array.")
      .def_readonly("names", &Result::names, "The output names, in the netlist's order.")
      .def_property_readonly(
          "units",
          [](const Result& r) {
            py::dict units;
            for (std::size_t j = 0; j < r.names.size(); ++j)
              units[py::str(r.names[j])] = r.units[j];
            return units;
          },
          "Unit of each output, by name.")
      .def_readonly("stats", &Result::stats,
                    "Solver statistics: steps, residual_evaluations, jacobian_evaluations, "
                    "events, restarts, unknowns, wall_time [s], trimmed, warnings, ...")
      .def_property_readonly(
          "model_name", [](const Result& r) { return r.model->name; }, "The model's name.")
      .def(
          "__getitem__", [](const Result& r, const std::string& name) { return r.column(name); },
          py::arg("name"),
          "The output `name` (or 'time') as a read-only float64 array, without a copy.")
      .def("__contains__",
           [](const Result& r, const std::string& name) {
             return name == "time" ||
                    std::find(r.names.begin(), r.names.end(), name) != r.names.end();
           })
      .def(
          "__len__", [](const Result& r) { return r.time.shape(0); }, "The number of rows.")
      .def("_metrics", &Result::metrics, py::arg("specs"), py::arg("from_") = py::none(),
           py::arg("period") = 0.0, py::arg("velocity") = 0.34);

  py::class_<ModeInfo>(module, "Mode", "A mode of the linearized model.")
      .def_readonly("eigenvalue", &ModeInfo::eigenvalue, "The eigenvalue [1/s] (Im >= 0).")
      .def_readonly("frequency", &ModeInfo::frequency, "Undamped natural frequency [Hz].")
      .def_readonly("damping_ratio", &ModeInfo::damping_ratio, "Damping ratio -Re(s)/|s|.")
      .def_readonly("participation", &ModeInfo::participation,
                    "(unknown, relative amplitude) of every differential unknown, largest first.")
      .def("__repr__", [](const ModeInfo& m) {
        return fmt::format("Mode({:.4g} Hz, damping {:.4g})", m.frequency, m.damping_ratio);
      });

  py::class_<Linearization>(module, "Linearization",
                            "Small motions about the start state: modes and A, B, C, D.")
      .def_readonly("time", &Linearization::time, "The time linearized at [s] (t_start).")
      .def_readonly("modes", &Linearization::modes, "Modes sorted by frequency.")
      .def_readonly("A", &Linearization::A)
      .def_readonly("B", &Linearization::B)
      .def_readonly("C", &Linearization::C)
      .def_readonly("D", &Linearization::D)
      .def_readonly("states", &Linearization::states, "Names of the states x.")
      .def_readonly("inputs", &Linearization::inputs, "Names of the inputs u.")
      .def_readonly("outputs", &Linearization::outputs, "Names of the outputs y.")
      .def_readonly("discrete", &Linearization::discrete)
      .def_readonly("sample_time", &Linearization::sample_time, "[s], discrete models only.");

  py::class_<ModelHandle, std::shared_ptr<ModelHandle>>(
      module, "Model",
      "A loaded netlist (hpsim.load). Every run loads it anew: runs in several "
      "threads share nothing.")
      .def_property_readonly(
          "name", [](const ModelHandle& m) { return m.model().name; }, "The model's name.")
      .def_property_readonly(
          "file", [](const ModelHandle& m) { return m.path(); }, "The netlist file.")
      .def_property_readonly(
          "parameters",
          [](const ModelHandle& m) {
            py::dict parameters;
            for (Parameter& p : parameters_of(m.model())) parameters[py::str(p.name)] = p;
            return parameters;
          },
          "The parameters by name (see Parameter): the netlist's and its subsystem instances' "
          "('k_s', 'damper.precharge'), then every component's ('body.mass').")
      .def_property_readonly(
          "outputs",
          [](const ModelHandle& m) {
            py::dict outputs;
            for (const hpsim::Output& output : m.model().outputs)
              outputs[py::str(output.name)] = output.unit;
            return outputs;
          },
          "The recorded outputs and their units, in order.")
      .def_property_readonly(
          "settings",
          [](const ModelHandle& m) {
            const hpsim::SimulationSettings& s = m.model().settings;
            py::dict settings;
            settings["t_start"] = s.t_start;
            settings["t_end"] = s.t_end;
            settings["output_interval"] = s.output_interval;
            settings["rtol"] = s.rtol;
            settings["atol"] = s.atol;
            settings["max_wall"] = s.max_wall;
            settings["linear_solver"] = s.linear_solver;
            settings["strict"] = s.on_violation == hpsim::ViolationPolicy::kError;
            return settings;
          },
          "The simulation settings as loaded (SI).")
      .def_property_readonly(
          "components",
          [](const ModelHandle& m) {
            py::dict components;
            for (const hpsim::ComponentInstance& c : m.model().components)
              components[py::str(c.name)] = c.type->name;
            return components;
          },
          "Component instances and their types.")
      .def(
          "run",
          [](const ModelHandle& m, std::optional<QuantityArgument> t_end,
             std::optional<QuantityArgument> output_interval,
             std::optional<QuantityArgument> max_wall, std::optional<bool> strict,
             std::optional<py::dict> set) {
            return m.run(m.options_with(t_end, output_interval, max_wall, strict, set));
          },
          py::kw_only(), py::arg("t_end") = py::none(), py::arg("output_interval") = py::none(),
          py::arg("max_wall") = py::none(), py::arg("strict") = py::none(),
          py::arg("set") = py::none(),
          R"(Simulates the model and returns its Result.

t_end, output_interval and max_wall take seconds or text with a unit ("5 s", "1 ms");
strict=True stops the run when a variable leaves its physical range (hpsim run --strict);
set= adds parameter overrides for this run only. The GIL is released while the model
loads and IDA integrates, so runs in several threads go in parallel. Raises
SimulationError (with time and culprits) when the integration fails, NetlistError for a
bad set= value, KeyboardInterrupt on Ctrl-C.)")
      .def(
          "linearize",
          [](const ModelHandle& m, std::vector<std::string> inputs,
             std::vector<std::string> outputs, std::optional<QuantityArgument> discrete,
             std::optional<py::dict> set) {
            return m.linearize(m.options_with({}, {}, {}, {}, set), inputs, outputs, discrete);
          },
          py::kw_only(), py::arg("inputs") = std::vector<std::string>(),
          py::arg("outputs") = std::vector<std::string>(), py::arg("discrete") = py::none(),
          py::arg("set") = py::none(),
          R"(Linearizes about the start state (after the netlist's start: equilibrium or
settle), as `hpsim linearize`: the modes, and A, B, C, D with the algebraic unknowns
eliminated. inputs: signal outputs 'component.port' that drive an input u; outputs: names
of the model's outputs (default all); discrete: a zero-order-hold sample time.)");

  module.def(
      "_load",
      [](std::string path, std::optional<py::dict> set, std::optional<QuantityArgument> t_end,
         std::optional<QuantityArgument> output_interval, std::optional<QuantityArgument> max_wall,
         bool strict) {
        hpsim::LoadOptions options;
        apply_run_options(options, t_end, output_interval, max_wall, strict, set);
        return load_handle(std::move(path), std::nullopt, std::move(options));
      },
      py::arg("path"), py::arg("set") = py::none(), py::arg("t_end") = py::none(),
      py::arg("output_interval") = py::none(), py::arg("max_wall") = py::none(),
      py::arg("strict") = false);
  module.def(
      "_load_string",
      [](std::string text, std::string path, std::optional<py::dict> set,
         std::optional<QuantityArgument> t_end, std::optional<QuantityArgument> output_interval,
         std::optional<QuantityArgument> max_wall, bool strict) {
        hpsim::LoadOptions options;
        apply_run_options(options, t_end, output_interval, max_wall, strict, set);
        return load_handle(std::move(path), std::move(text), std::move(options));
      },
      py::arg("text"), py::arg("path"), py::arg("set") = py::none(), py::arg("t_end") = py::none(),
      py::arg("output_interval") = py::none(), py::arg("max_wall") = py::none(),
      py::arg("strict") = false);

  module.def(
      "load_plugin",
      [](const std::string& path) {
        py::gil_scoped_release released;
        return hpsim::load_plugin(path);
      },
      py::arg("path"),
      "Loads a component plugin (.so) once, as `hpsim --plugin`; returns its component types. "
      "Raises PluginError.");
  module.def(
      "list_components",
      []() {
        py::dict types;
        for (const hpsim::ComponentType* type : hpsim::Registry::instance().all()) {
          types[py::str(type->name)] = hpsim::first_sentence(type->description);
        }
        return types;
      },
      "Every component type (plugins' too) and the first sentence of its description, as "
      "`hpsim list`.");
  module.def(
      "describe",
      [](const std::string& name, bool markdown) {
        if (std::filesystem::path(name).extension() == ".yaml") {
          std::vector<std::string> searched;
          const std::string file = hpsim::find_model_file(
              name, (std::filesystem::current_path() / "-").string(), &searched);
          if (file.empty()) {
            throw std::invalid_argument(fmt::format("no subsystem file '{}' (looked for {})", name,
                                                    fmt::join(searched, ", ")));
          }
          return hpsim::describe_subsystem_file(file);
        }
        const hpsim::ComponentType* type = hpsim::Registry::instance().find(name);
        if (type == nullptr) {
          std::vector<std::string> names;
          for (const hpsim::ComponentType* known : hpsim::Registry::instance().all())
            names.push_back(known->name);
          throw py::key_error(fmt::format("unknown component type '{}'{} (see list_components())",
                                          name, hpsim::did_you_mean(name, names)));
        }
        return markdown ? hpsim::describe_markdown(*type) : hpsim::describe_text(*type);
      },
      py::arg("name"), py::arg("markdown") = false,
      "The ports, parameters and equations of a component type, or a subsystem file's ports, "
      "parameters and outputs: the text of `hpsim describe`.");

  py::class_<StudyHandle>(module, "_Study")
      .def(py::init([](const std::string& path) {
             py::gil_scoped_release released;
             return StudyHandle{path, hpsim::load_study(path)};
           }),
           py::arg("path"))
      .def_property_readonly("name", [](const StudyHandle& s) { return s.study.name; })
      .def_property_readonly("file", [](const StudyHandle& s) { return s.path; })
      .def_property_readonly("cases",
                             [](const StudyHandle& s) {
                               std::vector<std::string> names;
                               for (const hpsim::StudyCase& c : s.study.cases())
                                 names.push_back(c.name);
                               return names;
                             })
      .def_property_readonly("variants",
                             [](const StudyHandle& s) {
                               std::vector<std::string> names;
                               for (const hpsim::VariantSpec& v : s.study.variants)
                                 names.push_back(v.name);
                               return names;
                             })
      .def_property_readonly("metrics",
                             [](const StudyHandle& s) {
                               std::vector<std::string> names;
                               for (const hpsim::MetricSpec& m : s.study.metrics)
                                 names.push_back(m.name);
                               return names;
                             })
      .def(
          "_run",
          [](const StudyHandle& s, const std::string& output, int jobs, bool resume, bool strict,
             std::optional<QuantityArgument> max_wall, bool quiet,
             std::optional<py::function> progress, std::optional<py::function> message) {
            hpsim::BatchOptions options;
            options.study = s.path;
            options.output_directory = output;
            options.jobs = jobs;
            options.resume = resume;
            options.strict = strict;
            options.quiet = quiet;
            if (max_wall) options.max_wall = in_si(*max_wall, "s", "max_wall");
            BatchCallbacks callbacks(std::move(progress), std::move(message));
            return run_batch_interruptibly(options, callbacks);
          },
          py::arg("output"), py::arg("jobs"), py::arg("resume"), py::arg("strict"),
          py::arg("max_wall"), py::arg("quiet"), py::arg("progress"), py::arg("message"));
}
