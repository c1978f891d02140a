// hpsim command line: run, check, graph, list, describe, batch and the analysis tools.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <span>
#include <string_view>

#include "framework/analysis/damper_loop.hpp"
#include "framework/analysis/metrics.hpp"
#include "framework/assembly/system.hpp"
#include "framework/core/describe.hpp"
#include "framework/core/plugin.hpp"
#include "framework/core/suggest.hpp"
#include "framework/core/units.hpp"
#include "framework/io/csv_table.hpp"
#include "framework/io/output_file.hpp"
#include "framework/io/png_image.hpp"
#include "framework/io/recorder.hpp"
#include "framework/io/schematic.hpp"
#include "framework/io/state_space_file.hpp"
#include "framework/netlist/model_library.hpp"
#include "framework/netlist/netlist.hpp"
#include "framework/netlist/set_file.hpp"
#include "framework/numerics/identify.hpp"
#include "framework/numerics/state_space.hpp"
#include "solvers/linearize.hpp"
#include "solvers/simulator.hpp"
#include "study/batch.hpp"
#include "study/optimize.hpp"

namespace {

using hpsim::LoadOptions;

// Parses repeated "--set name=value" arguments.
std::vector<std::pair<std::string, std::string>> parse_overrides(
    const std::vector<std::string>& settings) {
  std::vector<std::pair<std::string, std::string>> overrides;
  for (const std::string& setting : settings) {
    const std::size_t equals = setting.find('=');
    if (equals == std::string::npos || equals == 0 || equals + 1 == setting.size()) {
      throw CLI::ValidationError("--set",
                                 fmt::format("'{}' is not of the form name=value", setting));
    }
    overrides.emplace_back(setting.substr(0, equals), setting.substr(equals + 1));
  }
  return overrides;
}

// The whole number `text` is, strictly: nothing before or after it ("2x", "1.5", " 2").
std::optional<int> whole_number(std::string_view text) {
  int value = 0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || stop != end) return std::nullopt;
  return value;
}

// An integer option read strictly and range-checked, with an error in plain words (CLI11
// takes "2x" as 2 and words a range as "Value 0 not in range 0.000000 to 1.797e308").
CLI::Option* add_whole_number_option(CLI::App* command, const std::string& flags, int& target,
                                     int lowest, int highest, const std::string& description) {
  const std::string name = flags.substr(0, flags.find(','));
  const auto set = [&target, name, lowest, highest](const std::string& text) {
    const std::optional<int> value = whole_number(text);
    if (!value || *value < lowest || *value > highest) {
      throw CLI::ValidationError(fmt::format("{} must be a whole number from {} to {} (got '{}')",
                                             name, lowest, highest, text));
    }
    target = *value;
  };
  return command->add_option_function<std::string>(flags, set, description)->type_name("INT");
}

// --shard k/N: whole numbers with 1 <= k <= N.
void parse_shard(const std::string& text, hpsim::BatchOptions& options) {
  const std::string_view whole(text);
  const std::size_t slash = whole.find('/');
  // 0 for a part that is no whole number: refused below like any k < 1.
  const int index = whole_number(whole.substr(0, slash)).value_or(0);
  const int count =
      slash == std::string_view::npos ? 0 : whole_number(whole.substr(slash + 1)).value_or(0);
  if (index < 1 || index > count) {
    throw CLI::ValidationError(
        fmt::format("--shard must be k/N with whole numbers 1 ≤ k ≤ N, e.g. 2/8 (got '{}')", text));
  }
  options.shard_index = index;
  options.shard_count = count;
}

// "30 s" -> seconds, for the --max-wall options.
double wall_limit(const std::string& text) {
  try {
    const double seconds = hpsim::parse_value_as(text, "s");
    if (seconds > 0.0) return seconds;
  } catch (const hpsim::UnitError& error) {
    throw CLI::ValidationError("--max-wall", error.what());
  }
  throw CLI::ValidationError("--max-wall", "the limit must be > 0");
}

// --set-file's overrides, then --set's (which win over them).
LoadOptions make_options(const std::vector<std::string>& settings, const std::string& t_end,
                         const std::string& max_wall = "", const std::string& set_file = "") {
  LoadOptions options;
  if (!set_file.empty()) options.overrides = hpsim::read_set_file(set_file);
  const auto given = parse_overrides(settings);
  options.overrides.insert(options.overrides.end(), given.begin(), given.end());
  if (!max_wall.empty()) options.max_wall = wall_limit(max_wall);
  if (!t_end.empty()) {
    try {
      options.t_end = hpsim::parse_value_as(t_end, "s");
    } catch (const hpsim::UnitError& error) {
      throw CLI::ValidationError("--t-end", error.what());
    }
  }
  return options;
}

void warn(const std::string& message) { std::cerr << "hpsim: warning: " << message << "\n"; }

// One line on a terminal's stderr that says where a long command is: redrawn at most four
// times a second, cleared before anything else goes to stderr and at the end; nothing at
// all when not shown (off a terminal, or -q). Callers serialize their calls.
class StatusLine {
 public:
  explicit StatusLine(bool shown) : shown_(shown) {}
  StatusLine(const StatusLine&) = delete;
  StatusLine& operator=(const StatusLine&) = delete;
  ~StatusLine() { clear(); }

  // Shown on a terminal's stderr unless `quiet`.
  static bool wanted(bool quiet) { return !quiet && ::isatty(STDERR_FILENO) != 0; }

  // Draws the line `text()` gives, unless it was drawn less than 250 ms ago.
  void draw(const std::function<std::string()>& text) {
    if (!shown_) return;
    const auto now = std::chrono::steady_clock::now();
    if (drawn_ && now - last_drawn_ < std::chrono::milliseconds(250)) return;
    last_drawn_ = now;
    std::cerr << "\r\033[Khpsim: " << text() << std::flush;
    drawn_ = true;
  }
  // A line of its own on stderr, above the status line (which the next draw() redraws).
  void print(const std::string& line) {
    clear();
    std::cerr << line << "\n" << std::flush;
  }
  // Before anything else goes to stderr, and at the end.
  void clear() {
    if (!drawn_) return;
    std::cerr << "\r\033[K" << std::flush;
    drawn_ = false;
  }

 private:
  bool shown_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_drawn_;
};

// "12 s", "3 min" or "2.5 h" of time left; "" when it is not known yet.
std::string time_left(double seconds) {
  if (!std::isfinite(seconds)) return "";
  if (seconds < 120.0) return fmt::format("{:.0f} s", seconds);
  if (seconds < 7200.0) return fmt::format("{:.0f} min", seconds / 60.0);
  return fmt::format("{:.1f} h", seconds / 3600.0);
}

// A run's progress on its StatusLine: simulated time against t_end, the real-time factor
// and the time left. A sink in the outputs' chain (it passes every record on to `next`):
// it sees the run's time at each output, which is all it needs.
class ProgressLine final : public hpsim::OutputSink {
 public:
  ProgressLine(double t_start, double t_end, bool shown, hpsim::OutputSink* next)
      : t_start_(t_start), t_end_(t_end), line_(shown), next_(next) {}

  void record(double t, std::span<const double> values) override {
    if (next_ != nullptr) next_->record(t, values);
    line_.draw([&] {
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count();
      const double done = std::clamp((t - t_start_) / (t_end_ - t_start_), 0.0, 1.0);
      const std::string rate =
          done > 0.0 && wall > 0.0 ? fmt::format(", {:.3g}x real time", (t - t_start_) / wall) : "";
      const std::string left =
          done > 0.0 ? fmt::format(", {:.0f} s left", wall * (1.0 - done) / done) : "";
      return fmt::format("t = {:.4g} / {:g} s ({:.0f} %){}{}", t, t_end_, 100.0 * done, rate, left);
    });
  }

  // Before anything else goes to stderr, and at the end.
  void clear() { line_.clear(); }

 private:
  double t_start_, t_end_;
  StatusLine line_;
  hpsim::OutputSink* next_;
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
};

// `hpsim batch`: the cases' progress on a StatusLine, the lines about single cases above it.
int command_batch(hpsim::BatchOptions options) {
  StatusLine line(StatusLine::wanted(options.quiet));
  options.on_message = [&line](const std::string& message) { line.print(message); };
  options.on_progress = [&line](const hpsim::BatchProgress& progress) {
    // All done: what follows on stdout is the summary's line.
    if (progress.done == progress.total) return line.clear();
    line.draw([&] {
      const int width = 30;
      const auto filled =
          static_cast<int>(width * progress.done / std::max<std::size_t>(progress.total, 1));
      const std::string left = time_left(progress.eta);
      return fmt::format("{}[{}{}] {}/{} cases done, {} failed{}",
                         progress.rank > 0 ? fmt::format("rank {}: ", progress.rank) : "",
                         std::string(filled, '#'), std::string(width - filled, '.'), progress.done,
                         progress.total, progress.failed, left.empty() ? "" : ", ETA " + left);
    });
  };
  const int status = hpsim::run_batch(options);
  line.clear();
  return status;
}

// `hpsim optimize`: evaluations done, the best feasible objective and the time left at most
// on a StatusLine, the lines about evaluations and runs above it.
int command_optimize(hpsim::OptimizeOptions options) {
  StatusLine line(StatusLine::wanted(options.quiet));
  options.on_message = [&line](const std::string& message) { line.print(message); };
  options.on_progress = [&line](const hpsim::OptimizeProgress& progress) {
    if (progress.runs_done == progress.runs) return line.clear();
    line.draw([&] {
      const std::string left = time_left(progress.eta);
      const std::string unit = progress.unit == "1" ? "" : " " + progress.unit;
      return fmt::format("{}{}/{} evaluations, {}/{} runs done, best feasible {}{}",
                         progress.rank > 0 ? fmt::format("rank {}: ", progress.rank) : "",
                         progress.evaluations, progress.budget, progress.runs_done, progress.runs,
                         std::isnan(progress.best) ? std::string("none yet")
                                                   : fmt::format("{:.5g}", progress.best),
                         std::isnan(progress.best) ? "" : unit) +
             (left.empty() ? "" : ", ETA <= " + left);
    });
  };
  const int status = hpsim::run_optimize(options);
  line.clear();
  return status;
}

// Prints, as they come, the warnings of a run: physical ranges left (on_violation: warn).
class WarningPrinter final : public hpsim::RunMonitor {
 public:
  explicit WarningPrinter(ProgressLine* progress = nullptr) : progress_(progress) {}
  void warning(const std::string& message) override {
    if (progress_ != nullptr) progress_->clear();
    warn(message);
  }

 private:
  ProgressLine* progress_;
};

void warn_about_unconnected_ports(const hpsim::System& system) {
  for (const std::string& message : system.unconnected_port_warnings()) warn(message);
}

// "  trimmed: truck.level_a = 0.0812 m, truck.level_b = -0.00132\n", or "" without a trim.
std::string trimmed_line(const std::vector<hpsim::TrimmedValue>& trimmed, int steps) {
  if (trimmed.empty()) return "";
  std::vector<std::string> values;
  for (const hpsim::TrimmedValue& value : trimmed) {
    values.push_back(fmt::format("{} = {:.7g}{}", value.name, value.value,
                                 value.unit == "1" ? "" : " " + value.unit));
  }
  return fmt::format("  trimmed: {}{}\n", fmt::join(values, ", "),
                     steps > 0 ? fmt::format(" (at rest after {} pseudo-time steps)", steps) : "");
}

int command_run(const std::string& model_path, std::string output_path, const LoadOptions& options,
                bool quiet, bool metrics, const std::string& metrics_from) {
  const auto start = std::chrono::steady_clock::now();
  const hpsim::Model model = hpsim::load_model(model_path, options);
  hpsim::System system(model);
  warn_about_unconnected_ports(system);
  if (output_path.empty()) output_path = model.name + ".csv";
  double from = model.settings.t_start;
  if (!metrics_from.empty()) {
    try {
      from = hpsim::parse_value_as(metrics_from, "s");
    } catch (const hpsim::UnitError& error) {
      throw CLI::ValidationError("--metrics-from", error.what());
    }
  }
  hpsim::check_metrics_window(from, model.settings.t_end, "--metrics-from");
  hpsim::CsvRecorder recorder(output_path, model.outputs);
  hpsim::MetricsRecorder statistics(model.outputs.size(), from, &recorder);
  ProgressLine progress(model.settings.t_start, model.settings.t_end, StatusLine::wanted(quiet),
                        &statistics);
  WarningPrinter printer(&progress);
  const hpsim::SolverStatistics stats = hpsim::simulate(system, model.settings, progress, &printer);
  progress.clear();
  recorder.commit();
  const std::vector<std::string> warnings = hpsim::summarize_warnings(stats);
  for (std::size_t i = 0; i < warnings.size(); ++i) {
    // The first line says what follows; the indented ones belong to it.
    if (i == 0 || warnings[i].front() != ' ') {
      warn(warnings[i]);
    } else {
      std::cerr << warnings[i] << "\n";
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!quiet) {
    std::cout << fmt::format(
        "{}: t = {:g} .. {:g} s, {} rows x {} outputs -> {} ({})\n"
        "  {} unknowns, {} Jacobian entries ({} of them nonzero in the run, {}), {} steps, {} "
        "residuals, {} Jacobians, {} events, "
        "{} sample hits, {} restarts, {:.3f} s wall\n",
        model.name, model.settings.t_start, model.settings.t_end, recorder.rows(),
        model.outputs.size(), output_path,
        recorder.writes_units()
            ? "units: " + hpsim::CsvRecorder::units_path(output_path)
            : std::string("no units file: the output is a device, FIFO or open descriptor"),
        stats.unknowns, stats.nonzeros, stats.nonzeros_ever_nonzero, stats.linear_solver,
        stats.steps, stats.residual_evaluations, stats.jacobian_evaluations,
        stats.zero_crossing_events, stats.sample_hits, stats.restarts, seconds);
    std::cout << trimmed_line(stats.trimmed, stats.trim_steps);
  }
  if (metrics) {
    std::cout << fmt::format("\nmetrics over t >= {:g} s:\n", from)
              << hpsim::format_metrics(model.outputs, statistics.statistics());
  }
  return 0;
}

// Calls `entry(row, column)` for every entry of the Jacobian's pattern.
template <typename Entry>
void for_each_jacobian_entry(const hpsim::System& system, Entry entry) {
  const auto& starts = system.column_starts();
  const auto& rows = system.row_indices();
  for (int column = 0; column < system.size(); ++column) {
    for (auto k = starts[column]; k < starts[column + 1]; ++k) entry(rows[k], column);
  }
}

// The Jacobian's pattern as an SVG picture: a dot per entry, rows down, columns across,
// the nets' rows and columns (the first num_nets) shaded.
std::string jacobian_spy_svg(const hpsim::System& system) {
  const int n = system.size();
  const double cell = std::max(1.0, std::min(6.0, 900.0 / std::max(n, 1)));
  const double side = cell * n;
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\">\n"
      "<rect x=\"40\" y=\"30\" width=\"{2:.1f}\" height=\"{2:.1f}\" fill=\"white\" "
      "stroke=\"#888\"/>\n"
      "<rect x=\"40\" y=\"30\" width=\"{3:.1f}\" height=\"{3:.1f}\" fill=\"#eef3fb\"/>\n"
      "<text x=\"40\" y=\"20\" font-family=\"Helvetica\" font-size=\"12\">{4}: {5} unknowns, "
      "{6} Jacobian entries (shaded: the nets)</text>\n",
      side + 60, side + 60, side, cell * system.num_nets(), system.model().name, n,
      system.nonzeros());
  for_each_jacobian_entry(system, [&](int row, int column) {
    svg += fmt::format("<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\"/>\n",
                       40 + cell * column, 30 + cell * row, cell, cell);
  });
  return svg + "</svg>\n";
}

// The same pattern as a PNG picture: square pixels per entry (1 to 6, so that a large
// system still fits about 900 pixels), a 10-pixel grey margin, the nets' block shaded.
std::string jacobian_spy_png(const hpsim::System& system) {
  constexpr int kMargin = 10;
  const int n = std::max(system.size(), 1);
  const int cell = std::max(1, std::min(6, 900 / n));
  hpsim::RgbImage image(cell * n + 2 * kMargin, cell * n + 2 * kMargin, {0x88, 0x88, 0x88});
  image.fill_rectangle(kMargin, kMargin, cell * n, cell * n, {0xFF, 0xFF, 0xFF});
  image.fill_rectangle(kMargin, kMargin, cell * system.num_nets(), cell * system.num_nets(),
                       {0xEE, 0xF3, 0xFB});
  for_each_jacobian_entry(system, [&](int row, int column) {
    image.fill_rectangle(kMargin + cell * column, kMargin + cell * row, cell, cell, {0, 0, 0});
  });
  return image.png();
}

// "0.05 m^3", "1.4": an SI value with its dimension's name.
std::string quantity_text(const hpsim::Quantity& quantity) {
  const std::string unit = quantity.dimension.name();
  return unit.empty() || unit == "1" ? fmt::format("{:.6g}", quantity.value)
                                     : fmt::format("{:.6g} {}", quantity.value, unit);
}

// `check -v`: the flattened model, as Modelica tools show theirs.
void print_assembled_system(const hpsim::Model& model, const hpsim::System& system) {
  std::cout << fmt::format(
      "\nunknowns ({}):\n| # | unknown | component | kind | unit | start | nominal |\n"
      "|---:|---|---|---|---|---:|---:|\n",
      system.size());
  for (int i = 0; i < system.size(); ++i) {
    const std::string owner = system.variable_owner(i);
    std::cout << fmt::format("| {} | {} | {} | {} | {} | {:.6g} | {:.3g} |\n", i,
                             system.variable_name(i), owner.empty() ? "(net)" : owner,
                             system.differential()[i] > 0.5 ? "differential" : "algebraic",
                             system.variable_unit(i), system.start_y()[i], system.nominal()[i]);
  }
  std::cout << fmt::format("\nequations ({}): row i is the equation of unknown i\n", system.size());
  for (int i = 0; i < system.size(); ++i) {
    const std::string owner = system.variable_owner(i);
    std::cout << fmt::format(
        "  {:>4}  {}{}\n", i, system.row_name(i),
        owner.empty() ? " (the net's members' flows sum to zero)" : " (" + owner + ")");
  }
  std::cout << fmt::format("\nnets ({}):\n", system.num_nets());
  for (int i = 0; i < system.num_nets(); ++i) {
    std::cout << fmt::format("  {:>4}  {}: {}\n", i, hpsim::domain_info(system.net_domain(i)).name,
                             system.variable_name(i));
  }
  std::cout << fmt::format("\nsubsystem instances ({}):\n", model.subsystems.size());
  for (const hpsim::SubsystemInstance& subsystem : model.subsystems) {
    std::cout << fmt::format("  {} ({}, at {})\n", subsystem.name, subsystem.file,
                             subsystem.location.to_string());
    for (std::size_t p = 0; p < subsystem.parameter_count; ++p) {
      const hpsim::ModelParameter& parameter = model.parameters[subsystem.first_parameter + p];
      std::cout << fmt::format("      parameter {} = {}\n",
                               parameter.name.substr(subsystem.name.size() + 1),
                               parameter.value ? quantity_text(*parameter.value) : parameter.text);
    }
    for (const auto& [name, refs] : subsystem.ports) {
      std::vector<std::string> members;
      for (const hpsim::PortRef& ref : refs) members.push_back(model.port_name(ref));
      std::cout << fmt::format("      port {} -> {}\n", name,
                               members.empty() ? "(not used by this variant)"
                                               : fmt::format("{}", fmt::join(members, ", ")));
    }
  }
}

int command_check(const std::string& model_path, const LoadOptions& options, bool verbose,
                  const std::string& spy_path) {
  const hpsim::Model model = hpsim::load_model(model_path, options);
  const hpsim::System system(model);
  // A signal during the last steps of assembly must not end in "ok" and exit 0.
  hpsim::throw_if_interrupted("while checking " + model_path);
  warn_about_unconnected_ports(system);
  int differential = 0;
  for (double flag : system.differential()) differential += flag > 0.5 ? 1 : 0;
  std::cout << fmt::format(
      "{}: ok\n  components: {}\n  nets: {}\n  unknowns: {} ({} differential, {} algebraic)\n"
      "  Jacobian nonzeros: {}\n  zero crossings: {}\n  sample groups: {}\n  outputs: {}\n",
      model.name, model.components.size(), system.num_nets(), system.size(), differential,
      system.size() - differential, system.nonzeros(), system.num_zero_crossings(),
      system.sample_groups().size(), model.outputs.size());
  if (verbose) print_assembled_system(model, system);
  if (!spy_path.empty()) {
    const bool png = std::filesystem::path(spy_path).extension() == ".png";
    hpsim::write_file_atomically(spy_path,
                                 png ? jacobian_spy_png(system) : jacobian_spy_svg(system));
  }
  return 0;
}

// `hpsim graph`: the schematic as Graphviz DOT (to stdout, or a .dot file), or drawn by
// Graphviz's dot as .svg or .png. The picture is written whole or not at all.
int command_graph(const std::string& model_path, const LoadOptions& options,
                  const std::string& output_path, int depth, const std::string& within) {
  const hpsim::Model model = hpsim::load_model(model_path, options);
  const std::string dot = hpsim::schematic_dot(model, depth, within);
  const std::string format = std::filesystem::path(output_path).extension().string();
  if (output_path.empty()) {
    std::cout << dot;
    return 0;
  }
  if (format == ".dot" || format == ".gv") {
    hpsim::write_file_atomically(output_path, dot);
    return 0;
  }
  if (format != ".svg" && format != ".png" && format != ".pdf") {
    throw CLI::ValidationError("-o", fmt::format("'{}': the picture's name must end in .dot, "
                                                 ".svg, .png or .pdf",
                                                 output_path));
  }
  const std::filesystem::path scratch =
      std::filesystem::temp_directory_path() / fmt::format("hpsim-graph-{}", ::getpid());
  std::filesystem::create_directories(scratch);
  const std::string dot_file = (scratch / "model.dot").string();
  const std::string drawn_file = (scratch / ("model" + format)).string();
  std::ofstream(dot_file) << dot;
  const pid_t child = ::fork();
  if (child == 0) {
    const std::string type = "-T" + format.substr(1);
    ::execlp("dot", "dot", type.c_str(), dot_file.c_str(), "-o", drawn_file.c_str(), nullptr);
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  std::string drawing;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
    std::ifstream drawn(drawn_file, std::ios::binary);
    drawing.assign(std::istreambuf_iterator<char>(drawn), {});
  }
  std::filesystem::remove_all(scratch);
  if (drawing.empty()) {
    std::cerr << fmt::format(
        "hpsim: error: Graphviz's dot could not draw {} (is it installed? apt-get install "
        "graphviz); `-o {}.dot` writes the graph without it\n",
        output_path, std::filesystem::path(output_path).stem().string());
    return 1;
  }
  hpsim::write_file_atomically(output_path, drawing);
  return 0;
}

int command_loop(const std::string& csv_path, const std::string& period_text,
                 const std::string& velocity_text, const std::string& displacement_column,
                 const std::string& velocity_column, const std::string& force_column) {
  double period = 0.0, at_velocity = 0.0;
  try {
    period = hpsim::parse_value_as(period_text, "s");
    at_velocity = hpsim::parse_value_as(velocity_text, "m/s");
  } catch (const hpsim::UnitError& error) {
    throw CLI::ValidationError("loop", error.what());
  }
  const hpsim::CsvTable table = hpsim::read_csv(csv_path);
  const hpsim::DamperLoopMetrics metrics = hpsim::analyze_damper_loop(
      table.column("time"), table.column(displacement_column), table.column(velocity_column),
      table.column(force_column), period, at_velocity);
  std::cout << csv_path << ": " << hpsim::format_damper_loop(metrics);
  return 0;
}

// `hpsim plot KIND ...`: the plotting tool (matplotlib), found beside the sources or in
// <prefix>/share/hpsim; its arguments are passed on.
int command_plot(const std::vector<std::string>& arguments) {
  std::string script = HPSIM_PLOT_SCRIPT_BUILD;
  if (!std::filesystem::exists(script)) {
    const std::filesystem::path self = std::filesystem::canonical("/proc/self/exe");
    script = (self.parent_path().parent_path() / "share" / "hpsim" / "hpsim_plot.py").string();
  }
  if (!std::filesystem::exists(script)) {
    std::cerr << "hpsim: error: the plotting tool hpsim_plot.py is not installed\n";
    return 2;
  }
  std::vector<std::string> words = {"/usr/bin/python3", script};
  words.insert(words.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  ::execv(argv[0], argv.data());
  std::cerr << "hpsim: error: cannot run /usr/bin/python3 (install python3-matplotlib)\n";
  return 2;
}

struct LinearizeOptions {
  double max_frequency = 0.0;
  std::vector<std::string> inputs;   // "component.port" of signal outputs
  std::vector<std::string> outputs;  // names of the model's outputs
  std::string discrete;              // sample time with unit; empty: continuous
  std::string save;                  // state-space file to write
};

// "heave [mm], p [bar]": the names a state-space model's rows and columns are in.
std::string with_units(const std::vector<std::string>& names,
                       const std::vector<std::string>& units) {
  std::vector<std::string> shown;
  for (std::size_t i = 0; i < names.size(); ++i)
    shown.push_back(i < units.size() ? fmt::format("{} [{}]", names[i], units[i]) : names[i]);
  return fmt::format("{}", fmt::join(shown, ", "));
}

void print_matrix(const char* name, const Eigen::MatrixXd& matrix) {
  std::cout << fmt::format("{} ({} x {}):\n", name, matrix.rows(), matrix.cols());
  for (Eigen::Index i = 0; i < matrix.rows(); ++i) {
    std::string row;
    for (Eigen::Index j = 0; j < matrix.cols(); ++j) row += fmt::format(" {:12.6g}", matrix(i, j));
    std::cout << row << "\n";
  }
}

int command_linearize(const std::string& model_path, const LoadOptions& load_options,
                      const LinearizeOptions& options) {
  const hpsim::Model model = hpsim::load_model(model_path, load_options);
  hpsim::System system(model);
  std::vector<double> y, yp;
  hpsim::start_state(system, model.settings, y, yp);
  const double t = model.settings.t_start;
  const std::vector<hpsim::Mode> modes = hpsim::linear_modes(system, t, y, yp);
  std::cout << fmt::format(
      "{}: modes about the start state (t = {:g} s){}\n", model.name, t,
      options.max_frequency > 0 ? fmt::format(", up to {:g} Hz", options.max_frequency) : "");
  std::cout << trimmed_line(system.trimmed(), 0);
  // Free rigid-body motions (travel, heading) and integrators have eigenvalues that are
  // zero up to round-off in the Jacobian; listing them would only add noise.
  const double slowest_listed = 1e-3;
  std::cout << fmt::format(
      "(eigenvalues below {:g} 1/s, free motions and integrators, not listed)\n", slowest_listed);
  std::cout << "| frequency [Hz] | damping ratio | eigenvalue [1/s] | moves most |\n"
               "|---:|---:|---|---|\n";
  for (const hpsim::Mode& mode : modes) {
    if (options.max_frequency > 0 && mode.frequency > options.max_frequency) continue;
    if (std::abs(mode.eigenvalue) < slowest_listed) continue;
    std::string moves;
    for (std::size_t k = 0; k < std::min<std::size_t>(3, mode.participation.size()); ++k) {
      const auto& [name, weight] = mode.participation[k];
      moves += fmt::format("{}{} ({:.2f})", moves.empty() ? "" : "; ", name, weight);
    }
    std::cout << fmt::format("| {:.4g} | {:.4g} | {:.4g}{:+.4g}i | {} |\n", mode.frequency,
                             mode.damping_ratio, mode.eigenvalue.real(), mode.eigenvalue.imag(),
                             moves);
  }
  if (options.inputs.empty() && options.outputs.empty() && options.save.empty()) return 0;

  std::vector<int> inputs;
  std::vector<hpsim::Output> outputs;
  try {
    for (const std::string& reference : options.inputs)
      inputs.push_back(hpsim::driven_signal_net(system, reference));
  } catch (const std::invalid_argument& error) {
    throw CLI::ValidationError("--input", error.what());
  }
  try {
    outputs = hpsim::outputs_named(model, options.outputs);
  } catch (const std::invalid_argument& error) {
    throw CLI::ValidationError("--output", error.what());
  }
  hpsim::StateSpaceModel linear = hpsim::linear_state_space(system, t, y, yp, inputs, outputs);
  linear.source = fmt::format("hpsim linearize {} at t = {:g} s", model_path, t);
  if (!options.discrete.empty()) {
    double period = 0.0;
    try {
      period = hpsim::parse_value_as(options.discrete, "s");
    } catch (const hpsim::UnitError& error) {
      throw CLI::ValidationError("--discrete", error.what());
    }
    if (!(period > 0.0)) throw CLI::ValidationError("--discrete", "the sample time must be > 0");
    linear = hpsim::discretize(linear, period);
  }
  std::cout << fmt::format("\n{} state-space model: {} states, {} inputs ({}), {} outputs ({})\n",
                           linear.discrete ? "discrete" : "continuous", linear.num_states(),
                           linear.num_inputs(), with_units(linear.inputs, linear.input_units),
                           linear.num_outputs(), with_units(linear.outputs, linear.output_units));
  if (linear.num_states() <= 12) {
    print_matrix("A", linear.A);
    print_matrix("B", linear.B);
    print_matrix("C", linear.C);
    print_matrix("D", linear.D);
  }
  if (!options.save.empty()) {
    hpsim::write_state_space(linear, options.save);
    std::cout << fmt::format("-> {}\n", options.save);
  }
  return 0;
}

struct IdentifyOptions {
  std::string csv;
  std::string input, output;
  int na = 0, nb = 0, delay = 1;  // na = 0: chosen by validation fit up to max_order
  int max_order = 8;
  std::string noise = "output_error";
  std::string save;
};

// A discrete SISO model of `output` driven by `input` from a run's CSV, uniform in time.
int command_identify(const IdentifyOptions& options) {
  const hpsim::CsvTable table = hpsim::read_csv(options.csv);
  const std::vector<double>& time = table.column("time");
  const std::vector<double>& input = table.column(options.input);
  const std::vector<double>& output = table.column(options.output);
  if (time.size() < 3) throw std::runtime_error(options.csv + ": too few rows to identify from");
  const double step = time[1] - time[0];
  for (std::size_t i = 1; i < time.size(); ++i) {
    if (std::fabs(time[i] - time[i - 1] - step) > 1e-9 * std::max(1.0, std::fabs(time[i]))) {
      throw std::runtime_error(fmt::format(
          "{}: rows are not evenly spaced in time (row {} is {:g} s after the one before, row 2 "
          "{:g} s): run with a fixed output_interval",
          options.csv, i + 2, time[i] - time[i - 1], step));
    }
  }
  const Eigen::VectorXd u = Eigen::Map<const Eigen::VectorXd>(input.data(), input.size());
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(output.data(), output.size());
  const hpsim::ArxNoise noise = options.noise == "equation_error" ? hpsim::ArxNoise::equation_error
                                                                  : hpsim::ArxNoise::output_error;
  hpsim::Identification found;
  if (options.na > 0) {
    found = hpsim::identify_arx(
        u, y, step, {options.na, options.nb > 0 ? options.nb : options.na, options.delay}, noise);
  } else {
    hpsim::ArxOrderSearch search;
    search.max_order = options.max_order;
    search.delay = options.delay;
    search.noise = noise;
    const hpsim::ArxOrderSelection selection = hpsim::select_arx_orders(u, y, step, search);
    found = selection.identification;
    std::cout << "order  validation fit [%]\n";
    for (std::size_t i = 0; i < selection.validation_fit_percent.size(); ++i)
      std::cout << fmt::format("{:5}  {:.2f}\n", i + 1, selection.validation_fit_percent[i]);
  }
  hpsim::StateSpaceModel model;
  model.discrete = true;
  model.sample_time = step;
  model.A = found.model.A;
  model.B = found.model.B;
  model.C = found.model.C;
  model.D = found.model.D;
  model.K = found.K;
  model.inputs = {options.input};
  model.outputs = {options.output};
  model.fit_percent = found.fit_percent;
  model.source = fmt::format(
      "hpsim identify {} --input {} --output {}: ARX na = {}, nb = {}, "
      "delay = {}, {}",
      options.csv, options.input, options.output, found.a.size(), found.b.rows(), options.delay,
      options.noise);
  std::cout << fmt::format(
      "{} from {} samples at {:g} s: {} states, fit {:.2f} % (simulation), {:.2f} % (one step)"
      "{}\n",
      options.output, y.size(), step, model.num_states(), found.fit_percent,
      found.one_step_fit_percent,
      found.converged ? "" : " (output-error iterations did not settle)");
  if (!options.save.empty()) {
    hpsim::write_state_space(model, options.save);
    std::cout << fmt::format("-> {}\n", options.save);
  }
  return 0;
}

int command_list(bool subsystems) {
  if (subsystems) {
    for (const std::string& folder : hpsim::model_library_folders()) {
      std::cout << "# " << folder << "\n";
    }
    for (const std::string& file : hpsim::library_subsystems()) std::cout << file << "\n";
    return 0;
  }
  for (const hpsim::ComponentType* type : hpsim::Registry::instance().all()) {
    const std::string& description = type->description;
    const std::string origin = type->origin == "built-in" ? "" : "  [" + type->origin + "]";
    std::cout << fmt::format("{:<34} {}{}\n", type->name, hpsim::first_sentence(description),
                             origin);
  }
  return 0;
}

int command_describe(const std::string& type_name, bool all, bool markdown) {
  if (all) {
    if (markdown) {
      std::cout << hpsim::component_reference_markdown();
    } else {
      for (const hpsim::ComponentType* type : hpsim::Registry::instance().all()) {
        std::cout << hpsim::describe_text(*type) << "\n";
      }
    }
    return 0;
  }
  if (std::filesystem::path(type_name).extension() == ".yaml") {
    std::vector<std::string> searched;
    const std::string file = hpsim::find_model_file(
        type_name, (std::filesystem::current_path() / "-").string(), &searched);
    if (file.empty()) {
      std::cerr << fmt::format("hpsim: error: no subsystem file '{}' (looked for {})\n", type_name,
                               fmt::join(searched, ", "));
      return 1;
    }
    std::cout << hpsim::describe_subsystem_file(file);
    return 0;
  }
  const hpsim::ComponentType* type = hpsim::Registry::instance().find(type_name);
  if (type == nullptr) {
    std::vector<std::string> names;
    for (const hpsim::ComponentType* known : hpsim::Registry::instance().all()) {
      names.push_back(known->name);
    }
    std::cerr << fmt::format("hpsim: error: unknown component type '{}'{} (see `hpsim list`)\n",
                             type_name, hpsim::did_you_mean(type_name, names));
    return 1;
  }
  std::cout << (markdown ? hpsim::describe_markdown(*type) : hpsim::describe_text(*type));
  return 0;
}

}  // namespace

extern "C" void on_termination_signal(int signal_number) {
  hpsim::request_interruption(signal_number);
}

int main(int argc, char** argv) {
  // SIGINT and SIGTERM end a run cleanly (no partial CSV or summary) instead of killing it.
  std::signal(SIGINT, on_termination_signal);
  std::signal(SIGTERM, on_termination_signal);
  CLI::App app{"hpsim: 1-D multiphysics models as YAML netlists, solved as one DAE with IDA"};
  app.require_subcommand(1);

  std::string model_path, output_path, t_end, type_name;
  std::vector<std::string> settings, plugins;
  std::string set_file;
  const auto add_set_file_option = [&](CLI::App* command) {
    command
        ->add_option("--set-file", set_file,
                     "overrides from a YAML map of parameter: value (best.yaml of `optimize`); "
                     "--set wins over them")
        ->check(CLI::ExistingFile);
  };
  bool quiet = false, all = false, markdown = false;
  const auto add_plugin_option = [&](CLI::App* command) {
    command->add_option("--plugin", plugins, "load a component plugin (.so); repeatable");
  };

  CLI::App* run = app.add_subcommand("run", "simulate a netlist and write its outputs to CSV");
  run->add_option("model", model_path, "netlist file (.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("-o,--output", output_path, "CSV file (default: <model name>.csv)");
  run->add_option("--set", settings, "override a parameter: name=value or component.param=value");
  add_set_file_option(run);
  run->add_option("--t-end", t_end, "end time, e.g. '2 s'");
  std::string max_wall;
  run->add_option("--max-wall", max_wall,
                  "stop with an error after this much wall time, e.g. '60 s'");
  run->add_flag("-q,--quiet", quiet, "print nothing on success (warnings still go to stderr)");
  bool strict = false;
  run->add_flag("--strict", strict,
                "a variable leaving its physical range stops the run (on_violation: error)");
  bool metrics = false;
  std::string metrics_from;
  run->add_flag("--metrics", metrics, "print RMS, mean, min, max and peak-to-peak of each output");
  run->add_option("--metrics-from", metrics_from, "start of the metrics window, e.g. '2 s'");
  add_plugin_option(run);

  CLI::App* check = app.add_subcommand("check", "load and validate a netlist, print its size");
  check->add_option("model", model_path, "netlist file (.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  check->add_option("--set", settings, "override a parameter: name=value or component.param=value");
  add_set_file_option(check);
  bool check_verbose = false;
  std::string spy_path;
  check->add_flag("-v,--verbose", check_verbose,
                  "list every unknown, equation, net and subsystem instance");
  check->add_option("--spy", spy_path, "draw the Jacobian's pattern (.svg or .png)")
      ->check([](const std::string& path) {
        const auto extension = std::filesystem::path(path).extension();
        return extension == ".svg" || extension == ".png"
                   ? std::string()
                   : "the picture's name must end in .svg or .png";
      });
  add_plugin_option(check);

  CLI::App* graph =
      app.add_subcommand("graph", "draw the netlist: components, ports, nets, subsystems");
  std::string graph_output;
  int graph_depth = -1;
  std::string graph_within;
  graph->add_option("model", model_path, "netlist file (.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  graph->add_option(
      "-o,--output", graph_output,
      "picture: .svg, .png or .pdf (through Graphviz), or .dot; default: DOT to stdout");
  graph
      ->add_option("--depth", graph_depth,
                   "subsystem levels to open (0: top level only; default: all)")
      ->check(CLI::NonNegativeNumber);
  graph->add_option("--within", graph_within,
                    "draw only this subsystem instance, e.g. truck.corner1");
  graph->add_option("--set", settings, "override a parameter: name=value or component.param=value");
  add_set_file_option(graph);
  add_plugin_option(graph);

  CLI::App* list = app.add_subcommand("list", "list the component types");
  bool list_subsystems = false;
  list->add_flag("--subsystems", list_subsystems,
                 "list the subsystem files of the model library (HPSIM_PATH, then the installed "
                 "one) instead");
  add_plugin_option(list);

  CLI::App* describe = app.add_subcommand("describe", "ports, parameters and equations of a type");
  describe->add_option(
      "type", type_name,
      "component type (hydraulic.volume) or subsystem file (dampers/proposed_hpd.yaml)");
  describe->add_flag("--all", all, "every type");
  describe->add_flag("--markdown", markdown, "Markdown, as in docs/components.md");
  add_plugin_option(describe);

  std::string csv_path, period = "", at_velocity = "0.34 m/s";
  std::string displacement_column = "displacement", velocity_column = "velocity",
              force_column = "force";
  CLI::App* loop = app.add_subcommand("loop", "F-V / F-D loop metrics of a damper rig run");
  loop->add_option("csv", csv_path, "CSV written by `run`")->required()->check(CLI::ExistingFile);
  loop->add_option("--period", period, "period of the stroke, e.g. '(1/3) s' or 0.3333")
      ->required();
  loop->add_option("--at", at_velocity, "velocity at which branch forces are read (0.34 m/s)");
  loop->add_option("--displacement", displacement_column, "displacement column (displacement)");
  loop->add_option("--velocity", velocity_column, "velocity column (velocity)");
  loop->add_option("--force", force_column, "force column (force)");

  hpsim::BatchOptions batch_options;
  std::string shard;
  CLI::App* batch =
      app.add_subcommand("batch", "run a study's cases in parallel, write its summary");
  batch->add_option("study", batch_options.study, "study file (.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  // Past this many threads a batch only competes with itself.
  const int max_jobs = 1024;
  add_whole_number_option(batch, "-j,--jobs", batch_options.jobs, 1, max_jobs,
                          "cases at a time (default: all cores)");
  batch->add_option("-o,--output", batch_options.output_directory,
                    "results folder (default: <study>_results)");
  batch->add_option("--shard", shard, "run only shard k of N (k/N), for job arrays; then `merge`");
  batch->add_flag("--strict", batch_options.strict,
                  "a variable leaving its physical range fails its case (on_violation: error)");
  batch->add_flag("--resume", batch_options.resume,
                  "keep the cases whose results are complete (an interrupted batch goes on)");
  std::string batch_max_wall;
  batch->add_option("--max-wall", batch_max_wall, "wall-time limit per case, e.g. '10 min'");
  batch
      ->add_option("--set-file", batch_options.set_file,
                   "overrides for every case, from a YAML map of parameter: value (best.yaml of "
                   "`optimize`); the study's own win over them")
      ->check(CLI::ExistingFile);
  batch->add_flag("-q,--quiet", batch_options.quiet,
                  "no progress line and no line per case on success (failures still go to "
                  "stderr)");
  add_plugin_option(batch);

  std::string merge_study, merge_output;
  std::vector<std::string> merge_directories;
  CLI::App* merge =
      app.add_subcommand("merge", "summary of a study from the case folders of its shards");
  merge->add_option("study", merge_study, "study file (.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  merge->add_option("directories", merge_directories, "results folders of the shards")->required();
  merge->add_option("-o,--output", merge_output, "where summary.csv and summary.md go")->required();

  hpsim::OptimizeOptions optimize_options;
  CLI::App* optimize = app.add_subcommand(
      "optimize", "tune an optimization study's variables with NLopt (history, best, summary)");
  optimize->add_option("study", optimize_options.study, "study file (.yaml, kind: optimize)")
      ->required()
      ->check(CLI::ExistingFile);
  optimize->add_option("-o,--output", optimize_options.output_directory,
                       "results folder (default: <study>_results)");
  add_whole_number_option(optimize, "-j,--jobs", optimize_options.jobs, 1, max_jobs,
                          "cases at a time (default: all cores)");
  optimize->add_flag("--resume", optimize_options.resume,
                     "reuse every evaluation whose case folders are complete (an interrupted "
                     "optimization goes on to the same optimum)");
  optimize->add_flag("--strict", optimize_options.strict,
                     "a variable leaving its physical range fails its case (infeasible)");
  add_whole_number_option(optimize, "--max-evaluations", optimize_options.max_evaluations, 1,
                          1000000, "evaluations per local optimization (default: the study's)");
  std::string optimize_max_wall;
  optimize->add_option("--max-wall", optimize_max_wall, "wall-time limit per case, e.g. '10 min'");
  optimize->add_flag("-q,--quiet", optimize_options.quiet,
                     "no progress line, no line per run and no closing line");
  add_plugin_option(optimize);

  CLI::App* linearize = app.add_subcommand("linearize", "modes of the model about its start state");
  linearize->add_option("model", model_path, "netlist file (.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  linearize->add_option("--set", settings,
                        "override a parameter: name=value or component.param=value");
  add_set_file_option(linearize);
  LinearizeOptions linearize_options;
  linearize->add_option("--max-frequency", linearize_options.max_frequency,
                        "list modes up to this frequency [Hz]");
  linearize->add_option("--input", linearize_options.inputs,
                        "an input u: the signal output 'component.port' that drives it "
                        "(repeatable)");
  linearize->add_option("--output", linearize_options.outputs,
                        "an output y: a name from the model's outputs (repeatable; default all)");
  linearize->add_option("--discrete", linearize_options.discrete,
                        "zero-order-hold discretization at this sample time (e.g. '10 ms')");
  linearize->add_option("--save", linearize_options.save,
                        "write A, B, C, D to this state-space file (YAML)");
  add_plugin_option(linearize);

  IdentifyOptions identify_options;
  CLI::App* identify = app.add_subcommand(
      "identify", "a discrete state-space model of one output driven by one input, from a CSV");
  identify->add_option("csv", identify_options.csv, "a run's CSV (evenly spaced rows)")
      ->required()
      ->check(CLI::ExistingFile);
  identify->add_option("--input", identify_options.input, "column of the input u")->required();
  identify->add_option("--output", identify_options.output, "column of the output y")->required();
  // Orders past these are no model of a run's CSV, and their sums would overflow an int.
  const int max_order = 1000, max_delay = 1000000;
  add_whole_number_option(identify, "--na", identify_options.na, 0, max_order,
                          "ARX order of y (0, the default: chosen by validation fit up to "
                          "--max-order)");
  add_whole_number_option(identify, "--nb", identify_options.nb, 0, max_order,
                          "number of input coefficients (0, the default: na)");
  add_whole_number_option(identify, "--delay", identify_options.delay, 0, max_delay,
                          "input delay [samples] (default 1)");
  add_whole_number_option(identify, "--max-order", identify_options.max_order, 1, max_order,
                          "largest order tried (default 8)");
  identify
      ->add_option("--noise", identify_options.noise,
                   "output_error (fit the simulated output) or equation_error (plain ARX)")
      ->check(CLI::IsMember({"output_error", "equation_error"}));
  identify->add_option("--save", identify_options.save, "write the model to this file (YAML)");

  std::vector<std::string> plot_arguments;
  CLI::App* plot = app.add_subcommand("plot",
                                      "figures (PNG/SVG): time, spectrum, loop, bars, tornado, "
                                      "convergence; see `hpsim plot --help`");
  plot->prefix_command();
  plot->allow_extras();

  // CLI11 reports a mistyped command only as "A subcommand is required"; name it.
  std::vector<std::string> command_names;
  bool known_command = false;
  for (const CLI::App* command : app.get_subcommands({})) {
    command_names.push_back(command->get_name());
    if (argc > 1 && command->check_name(argv[1])) known_command = true;
  }
  if (argc > 1 && argv[1][0] != '-' && !known_command) {
    std::cerr << fmt::format("hpsim: error: unknown command '{}' (commands: {}; see --help)\n",
                             argv[1], fmt::join(command_names, ", "));
    return 2;
  }
  // `plot` hands everything after it to the plotting tool, --help included.
  if (argc > 1 && std::string(argv[1]) == "plot") {
    return command_plot(std::vector<std::string>(argv + 2, argv + argc));
  }
  try {
    app.parse(argc, argv);
    if (describe->parsed() && !all && type_name.empty()) {
      throw CLI::RequiredError("describe: give a TYPE or --all");
    }
    if (batch->parsed() && !shard.empty()) parse_shard(shard, batch_options);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  }

  try {
    for (const std::string& plugin : plugins) hpsim::load_plugin(plugin);
    if (run->parsed()) {
      LoadOptions options = make_options(settings, t_end, max_wall, set_file);
      options.strict = strict;
      return command_run(model_path, output_path, options, quiet, metrics, metrics_from);
    }
    if (check->parsed()) {
      return command_check(model_path, make_options(settings, "", "", set_file), check_verbose,
                           spy_path);
    }
    if (graph->parsed()) {
      return command_graph(model_path, make_options(settings, "", "", set_file), graph_output,
                           graph_depth, graph_within);
    }
    if (describe->parsed()) return command_describe(type_name, all, markdown);
    if (batch->parsed()) {
      if (!batch_max_wall.empty()) batch_options.max_wall = wall_limit(batch_max_wall);
      return command_batch(batch_options);
    }
    if (optimize->parsed()) {
      if (!optimize_max_wall.empty()) optimize_options.max_wall = wall_limit(optimize_max_wall);
      return command_optimize(optimize_options);
    }
    if (linearize->parsed())
      return command_linearize(model_path, make_options(settings, "", "", set_file),
                               linearize_options);
    if (identify->parsed()) return command_identify(identify_options);
    if (merge->parsed()) return hpsim::run_merge(merge_study, merge_directories, merge_output);
    if (loop->parsed()) {
      return command_loop(csv_path, period, at_velocity, displacement_column, velocity_column,
                          force_column);
    }
    return command_list(list_subsystems);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  } catch (const hpsim::InterruptedError& error) {
    // The recorders' destructors have removed their unfinished files by now.
    std::cerr << "hpsim: " << error.what() << "; no partial results were kept\n";
    return 128 + hpsim::interruption_signal();
  } catch (const std::exception& error) {
    std::cerr << "hpsim: error: " << error.what() << "\n";
    return 1;
  }
}
