// Benchmark: a chain of N hydraulic volumes joined by orifices,
//
//   supply --o0--> v1 --o1--> v2 -- ... --> vN --oN--> tank
//
// solved side by side by hpsim, from a generated YAML netlist, and by a hand-coded
// SUNDIALS IDA program of the same equations. The difference in CPU time is what the
// framework costs. Results and analysis: docs/benchmarks.md.
//
// Usage: bench_volume_chain [--repeats R] [--linear-solver klu|dense]
//                           [--only hpsim|minimal|as-hpsim] [N ...]
//        bench_volume_chain --netlist N   (the netlist alone, on standard output)
//   --sundials-vectors: the hand-coded programs use SUNDIALS' serial vector operations
//   instead of hpsim's (solvers/serial_vector.hpp).
//   defaults: N = 10 100 1000, R = 5, klu. --only runs one solver alone (for perf or
//   callgrind) and prints one line per N.
//
// Held equal, so that the ratio measures the framework and nothing else:
//  - the equations: (V/B) dp_i/dt + q(p_i - p_{i+1}) - q(p_{i-1} - p_i) = 0 with
//    hpsim's regularized orifice law (components/hydraulic/turbulent_flow.hpp);
//  - rtol, and each unknown's atol = atol x the nominal hpsim gives it;
//  - an exact Jacobian dF/dy + cj dF/dy' and the same linear solver (KLU by default);
//  - IDACalcIC(IDA_YA_YDP_INIT) towards the first output time, then IDASolve in
//    IDA_NORMAL mode to every output time, with the stop time at t_end;
//  - at every output time the N volume pressures are copied into a MemoryRecorder.
//
// The hand-coded program runs in two formulations (see Formulation below): "minimal",
// what a person writing it would choose (the N volume pressures, with the supply and
// tank pressures as constants), and "as hpsim", hpsim's own N + 4 unknowns. The first
// is the benchmark's yardstick; the second takes the same steps as hpsim, which
// separates the cost of the formulation from the cost of evaluating it.
//
// Timed: for hpsim, constructing the System plus simulate(); for the hand-coded
// program, IDA setup plus the solve. Loading the netlist is timed separately.
#include <fmt/format.h>
#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <numbers>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "framework/assembly/system.hpp"
#include "framework/core/domain.hpp"
#include "framework/core/model.hpp"
#include "framework/io/recorder.hpp"
#include "framework/netlist/netlist.hpp"
#include "solvers/serial_vector.hpp"
#include "solvers/simulator.hpp"

namespace {

// CPU time (user + system) of this process: on a shared machine wall time counts the
// other tenants too.
double cpu_milliseconds() {
  timespec now{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &now);
  return 1e3 * static_cast<double>(now.tv_sec) + 1e-6 * static_cast<double>(now.tv_nsec);
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t middle = values.size() / 2;
  return values.size() % 2 == 1 ? values[middle] : 0.5 * (values[middle - 1] + values[middle]);
}

// Everything that defines one benchmark case, in SI. Both solvers read it, so they
// cannot drift apart.
struct ChainSpec {
  int volumes = 10;
  double supply_pressure = 100e5;
  double tank_pressure = hpsim::kAtmosphericPressure;
  double volume = 0.1e-3;  // each
  double initial_pressure = 1e5;
  double orifice_diameter = 1e-3;
  double discharge_coefficient = 0.7;
  double transition_pressure = 1e3;  // turbulent_orifice's default, written out explicitly
  double density = 850.0;
  double bulk_modulus = 1.5e9;
  double t_end = 0.2;
  double output_interval = 1e-3;
  double rtol = 1e-6;
  double atol = 1e-6;  // hpsim multiplies it by each unknown's nominal magnitude
  // hpsim's nominal of a volume's net: max(p0, 1e5 Pa) (components/hydraulic/volume.cpp).
  double pressure_nominal() const { return std::max(initial_pressure, 1e5); }
  // hpsim's nominal of a pressure source's flow (components/hydraulic/pressure_source.cpp).
  double flow_nominal = 1e-4;
  std::string linear_solver = "klu";
  // The hand-coded programs' vectors: hpsim's operations (the same arithmetic as hpsim, so
  // the difference is the framework), or SUNDIALS' serial ones as Debian builds them.
  bool sundials_vectors = false;
};

// The netlist a user would write for the chain. Every value is written in SI with
// round-trip precision, so the loader reads exactly the doubles the hand-coded
// program uses.
std::string chain_netlist(const ChainSpec& spec) {
  const int n = spec.volumes;
  fmt::memory_buffer text;
  auto out = std::back_inserter(text);
  fmt::format_to(out, "model: volume_chain_{}\n", n);
  fmt::format_to(out, "fluid: {{density: {} kg/m^3, bulk_modulus: {} Pa}}\n", spec.density,
                 spec.bulk_modulus);
  fmt::format_to(out, "components:\n");
  fmt::format_to(out, "  supply: {{type: hydraulic.pressure_source, pressure: {} Pa}}\n",
                 spec.supply_pressure);
  const std::string orifice = fmt::format(
      "{{type: hydraulic.turbulent_orifice, diameter: {} m, cq: {}, transition_pressure: {} Pa}}",
      spec.orifice_diameter, spec.discharge_coefficient, spec.transition_pressure);
  const std::string volume = fmt::format("{{type: hydraulic.volume, volume: {} m^3, p0: {} Pa}}",
                                         spec.volume, spec.initial_pressure);
  fmt::format_to(out, "  o0: {}\n", orifice);
  for (int i = 1; i <= n; ++i) {
    fmt::format_to(out, "  v{}: {}\n", i, volume);
    fmt::format_to(out, "  o{}: {}\n", i, orifice);
  }
  fmt::format_to(out, "  tank: {{type: hydraulic.tank, pressure: {} Pa}}\n", spec.tank_pressure);
  fmt::format_to(out, "connections:\n  - [supply.a, o0.a]\n");
  for (int i = 1; i <= n; ++i) fmt::format_to(out, "  - [o{}.b, v{}.a, o{}.a]\n", i - 1, i, i);
  fmt::format_to(out, "  - [o{}.b, tank.a]\n", n);
  fmt::format_to(out, "outputs:\n");
  for (int i = 1; i <= n; ++i) fmt::format_to(out, "  p{}: v{}.a\n", i, i);
  fmt::format_to(out,
                 "simulation: {{t_end: {} s, output_interval: {} s, rtol: {}, atol: {}, "
                 "linear_solver: {}}}\n",
                 spec.t_end, spec.output_interval, spec.rtol, spec.atol, spec.linear_solver);
  return fmt::to_string(text);
}

// Which unknowns the hand-coded program integrates.
enum class Formulation {
  // What a person writing the program would choose: the N volume pressures only; the
  // supply and tank pressures are constants.
  kMinimal,
  // hpsim's unknowns in hpsim's order: the N + 2 net pressures (supply net, volumes,
  // tank net), then the supply's and the tank's flows. Same steps as hpsim, so the
  // time difference is the cost of evaluating the equations through the framework.
  kAsHpsim,
};

// Appends Jacobian entries column by column, rows increasing, into CSC storage.
class CscWriter {
 public:
  explicit CscWriter(SUNMatrix matrix)
      : column_starts_(SM_INDEXPTRS_S(matrix)),
        rows_(SM_INDEXVALS_S(matrix)),
        values_(SM_DATA_S(matrix)) {}
  void column(sunindextype j) { column_starts_[j] = next_; }
  void entry(sunindextype row, double value) {
    rows_[next_] = row;
    values_[next_++] = value;
  }
  void finish(sunindextype columns) { column_starts_[columns] = next_; }

 private:
  sunindextype* column_starts_;
  sunindextype* rows_;
  double* values_;
  sunindextype next_ = 0;
};

// The same interface onto a dense matrix (IDA zeroes it before each evaluation).
class DenseWriter {
 public:
  explicit DenseWriter(SUNMatrix matrix) : matrix_(matrix) {}
  void column(sunindextype j) { column_ = SUNDenseMatrix_Column(matrix_, j); }
  void entry(sunindextype row, double value) { column_[row] = value; }
  void finish(sunindextype /*columns*/) {}

 private:
  SUNMatrix matrix_;
  double* column_ = nullptr;
};

// The chain written directly against IDA. Nodes 0..N+1 are the supply, the N volumes
// and the tank; orifice k (k = 0..N) joins node k to node k+1 and carries
//   q_k = s (P_k - P_{k+1}) / ((P_k - P_{k+1})^2 + dp_t^2)^(1/4),
// and volume node i balances C dP_i/dt + q_i - q_{i-1} = 0 with C = V / B.
class HandCodedChain {
 public:
  HandCodedChain(const ChainSpec& spec, Formulation formulation)
      : spec_(spec),
        formulation_(formulation),
        volumes_(spec.volumes),
        size_(formulation == Formulation::kMinimal ? volumes_ : volumes_ + 4),
        first_volume_(formulation == Formulation::kMinimal ? 0 : 1),
        capacitance_(spec.volume / spec.bulk_modulus),
        flow_scale_(spec.discharge_coefficient * std::numbers::pi / 4.0 * spec.orifice_diameter *
                    spec.orifice_diameter * std::sqrt(2.0 / spec.density)),
        transition_squared_(spec.transition_pressure * spec.transition_pressure),
        sparse_(spec.linear_solver != "dense"),
        conductances_(static_cast<std::size_t>(volumes_) + 1) {
    check(SUNContext_Create(nullptr, &context_), "SUNContext_Create");
    const auto new_vector = [&] {
      return spec.sundials_vectors ? N_VNew_Serial(size_, context_)
                                   : hpsim::new_serial_vector(size_, context_);
    };
    y_ = new_vector();
    yp_ = new_vector();
    N_Vector atol = new_vector();
    N_Vector differential = new_vector();
    N_VConst(spec.initial_pressure, y_);
    N_VConst(0.0, yp_);  // IDACalcIC computes the consistent derivatives
    N_VConst(spec.atol * spec.pressure_nominal(), atol);
    N_VConst(1.0, differential);
    if (formulation_ == Formulation::kAsHpsim) {
      double* y = N_VGetArrayPointer(y_);
      double* tolerance = N_VGetArrayPointer(atol);
      double* id = N_VGetArrayPointer(differential);
      y[0] = spec.supply_pressure;
      y[volumes_ + 1] = spec.tank_pressure;
      y[supply_flow()] = 0.0;
      y[tank_flow()] = 0.0;
      tolerance[supply_flow()] = spec.atol * spec.flow_nominal;
      tolerance[tank_flow()] = spec.atol * spec.flow_nominal;
      for (sunindextype algebraic : {sunindextype{0}, volumes_ + 1, supply_flow(), tank_flow()}) {
        id[algebraic] = 0.0;
      }
    }
    ida_ = IDACreate(context_);
    check(
        IDAInit(ida_, formulation_ == Formulation::kMinimal ? residual_minimal : residual_as_hpsim,
                0.0, y_, yp_),
        "IDAInit");
    check(IDASetUserData(ida_, this), "IDASetUserData");
    check(IDASVtolerances(ida_, spec.rtol, atol), "IDASVtolerances");
    check(IDASetId(ida_, differential), "IDASetId");
    // As hpsim does for a model with states: the algebraic unknowns (the imposed supply
    // and tank pressures, their flows) stay out of the local error test.
    if (formulation_ == Formulation::kAsHpsim)
      check(IDASetSuppressAlg(ida_, SUNTRUE), "IDASetSuppressAlg");
    N_VDestroy(atol);
    N_VDestroy(differential);
    check(IDASetMaxNumSteps(ida_, 100000), "IDASetMaxNumSteps");  // hpsim's default
    check(IDASetStopTime(ida_, spec.t_end), "IDASetStopTime");
    if (sparse_) {
      matrix_ = SUNSparseMatrix(size_, size_, nonzeros(), CSC_MAT, context_);
      solver_ = SUNLinSol_KLU(y_, matrix_, context_);
    } else {
      matrix_ = SUNDenseMatrix(size_, size_, context_);
      solver_ = SUNLinSol_Dense(y_, matrix_, context_);
    }
    check(IDASetLinearSolver(ida_, solver_, matrix_), "IDASetLinearSolver");
    check(IDASetJacFn(ida_, jacobian), "IDASetJacFn");
  }

  ~HandCodedChain() {
    IDAFree(&ida_);
    SUNLinSolFree(solver_);
    SUNMatDestroy(matrix_);
    N_VDestroy(y_);
    N_VDestroy(yp_);
    SUNContext_Free(&context_);
  }

  HandCodedChain(const HandCodedChain&) = delete;
  HandCodedChain& operator=(const HandCodedChain&) = delete;

  hpsim::SolverStatistics run(hpsim::MemoryRecorder& recorder) {
    const double t_first = std::min(spec_.output_interval, spec_.t_end);
    check(IDACalcIC(ida_, IDA_YA_YDP_INIT, t_first), "IDACalcIC");
    check(IDAGetConsistentIC(ida_, y_, yp_), "IDAGetConsistentIC");
    const std::span<const double> pressures(N_VGetArrayPointer(y_) + first_volume_, volumes_);
    recorder.record(0.0, pressures);
    for (long long k = 1;; ++k) {
      const double t_out = std::min(static_cast<double>(k) * spec_.output_interval, spec_.t_end);
      sunrealtype t_reached = 0.0;
      check(IDASolve(ida_, t_out, &t_reached, y_, yp_, IDA_NORMAL), "IDASolve");
      recorder.record(t_reached, pressures);
      if (t_out >= spec_.t_end) break;
    }
    hpsim::SolverStatistics statistics;
    IDAGetNumSteps(ida_, &statistics.steps);
    IDAGetNumResEvals(ida_, &statistics.residual_evaluations);
    IDAGetNumJacEvals(ida_, &statistics.jacobian_evaluations);
    IDAGetNumNonlinSolvIters(ida_, &statistics.nonlinear_iterations);
    IDAGetNumErrTestFails(ida_, &statistics.error_test_failures);
    IDAGetNumNonlinSolvConvFails(ida_, &statistics.convergence_failures);
    statistics.unknowns = static_cast<std::size_t>(size_);
    statistics.nonzeros = static_cast<std::size_t>(sparse_ ? nonzeros() : size_ * size_);
    statistics.linear_solver = sparse_ ? "klu" : "dense";
    return statistics;
  }

 private:
  static void check(int flag, const char* call) {
    if (flag < 0)
      throw std::runtime_error(fmt::format("hand-coded chain: {} failed ({})", call, flag));
  }

  // kAsHpsim: where the two source flows sit, after the N + 2 net pressures.
  sunindextype supply_flow() const { return volumes_ + 2; }
  sunindextype tank_flow() const { return volumes_ + 3; }
  sunindextype nonzeros() const {
    // Minimal: tridiagonal. As hpsim: the tridiagonal over N + 2 nets plus the two
    // imposed-pressure rows and the two flow columns.
    return formulation_ == Formulation::kMinimal ? std::max<sunindextype>(3 * volumes_ - 2, 1)
                                                 : 3 * volumes_ + 8;
  }

  // q(dp) = s dp / (dp^2 + dp_t^2)^(1/4): the expression hpsim evaluates.
  double flow(double dp) const {
    return flow_scale_ * dp / std::sqrt(std::sqrt(dp * dp + transition_squared_));
  }
  // dq/d(dp) = s (dp^2/2 + dp_t^2) / (dp^2 + dp_t^2)^(5/4)
  double conductance(double dp) const {
    const double sum = dp * dp + transition_squared_;
    return flow_scale_ * (0.5 * dp * dp + transition_squared_) / (sum * std::sqrt(std::sqrt(sum)));
  }

  // Unknowns p_0..p_{N-1} are nodes 1..N.
  static int residual_minimal(sunrealtype /*t*/, N_Vector y, N_Vector yp, N_Vector r, void* user) {
    const auto& chain = *static_cast<const HandCodedChain*>(user);
    const sunindextype n = chain.volumes_;
    const double* p = N_VGetArrayPointer(y);
    const double* dpdt = N_VGetArrayPointer(yp);
    double* balance = N_VGetArrayPointer(r);
    // Each orifice flow is computed once and used by both volumes it joins.
    double inflow = chain.flow(chain.spec_.supply_pressure - p[0]);
    for (sunindextype i = 0; i < n; ++i) {
      const double downstream = i + 1 < n ? p[i + 1] : chain.spec_.tank_pressure;
      const double outflow = chain.flow(p[i] - downstream);
      balance[i] = chain.capacitance_ * dpdt[i] + outflow - inflow;
      inflow = outflow;
    }
    return 0;
  }

  // Unknowns: P_0..P_{N+1}, q_supply, q_tank. Rows: the N + 2 net balances, then the
  // two imposed pressures, as hpsim orders them.
  static int residual_as_hpsim(sunrealtype /*t*/, N_Vector y, N_Vector yp, N_Vector r, void* user) {
    const auto& chain = *static_cast<const HandCodedChain*>(user);
    const sunindextype n = chain.volumes_;
    const double* p = N_VGetArrayPointer(y);
    const double* dpdt = N_VGetArrayPointer(yp);
    double* balance = N_VGetArrayPointer(r);
    double inflow = chain.flow(p[0] - p[1]);
    balance[0] = inflow - p[chain.supply_flow()];
    for (sunindextype i = 1; i <= n; ++i) {
      const double outflow = chain.flow(p[i] - p[i + 1]);
      balance[i] = chain.capacitance_ * dpdt[i] + outflow - inflow;
      inflow = outflow;
    }
    balance[n + 1] = -inflow - p[chain.tank_flow()];
    balance[chain.supply_flow()] = p[0] - chain.spec_.supply_pressure;
    balance[chain.tank_flow()] = p[n + 1] - chain.spec_.tank_pressure;
    return 0;
  }

  // Column j of volume j: dF_{j-1}/dp_j = -g_j, dF_j/dp_j = g_j + g_{j+1} + cj C,
  // dF_{j+1}/dp_j = -g_{j+1}, with g_k the conductance of orifice k.
  template <class Writer>
  void fill_minimal(const double* p, double cj, Writer& writer) {
    const sunindextype n = volumes_;
    for (sunindextype k = 0; k <= n; ++k) {
      const double upstream = k == 0 ? spec_.supply_pressure : p[k - 1];
      const double downstream = k == n ? spec_.tank_pressure : p[k];
      conductances_[k] = conductance(upstream - downstream);
    }
    const double storage = cj * capacitance_;
    const std::vector<double>& g = conductances_;
    for (sunindextype j = 0; j < n; ++j) {
      writer.column(j);
      if (j > 0) writer.entry(j - 1, -g[j]);
      writer.entry(j, g[j] + g[j + 1] + storage);
      if (j + 1 < n) writer.entry(j + 1, -g[j + 1]);
    }
    writer.finish(n);
  }

  // Net columns as above (the imposed nets without storage, each with its pressure
  // row), then the two flow columns.
  template <class Writer>
  void fill_as_hpsim(const double* p, double cj, Writer& writer) {
    const sunindextype n = volumes_;
    for (sunindextype k = 0; k <= n; ++k) conductances_[k] = conductance(p[k] - p[k + 1]);
    const double storage = cj * capacitance_;
    const std::vector<double>& g = conductances_;
    writer.column(0);
    writer.entry(0, g[0]);
    writer.entry(1, -g[0]);
    writer.entry(supply_flow(), 1.0);
    for (sunindextype j = 1; j <= n; ++j) {
      writer.column(j);
      writer.entry(j - 1, -g[j - 1]);
      writer.entry(j, g[j - 1] + g[j] + storage);
      writer.entry(j + 1, -g[j]);
    }
    writer.column(n + 1);
    writer.entry(n, -g[n]);
    writer.entry(n + 1, g[n]);
    writer.entry(tank_flow(), 1.0);
    writer.column(supply_flow());
    writer.entry(0, -1.0);
    writer.column(tank_flow());
    writer.entry(n + 1, -1.0);
    writer.finish(size_);
  }

  template <class Writer>
  void fill_jacobian(const double* y, double cj, Writer writer) {
    if (formulation_ == Formulation::kMinimal) {
      fill_minimal(y, cj, writer);
    } else {
      fill_as_hpsim(y, cj, writer);
    }
  }

  static int jacobian(sunrealtype /*t*/, sunrealtype cj, N_Vector y, N_Vector /*yp*/,
                      N_Vector /*r*/, SUNMatrix matrix, void* user, N_Vector, N_Vector, N_Vector) {
    auto& chain = *static_cast<HandCodedChain*>(user);
    // IDA zeroes the matrix before this call, for CSC including its pattern, so the
    // pattern is written again together with the values.
    if (chain.sparse_) {
      chain.fill_jacobian(N_VGetArrayPointer(y), cj, CscWriter(matrix));
    } else {
      chain.fill_jacobian(N_VGetArrayPointer(y), cj, DenseWriter(matrix));
    }
    return 0;
  }

  const ChainSpec& spec_;
  Formulation formulation_;
  sunindextype volumes_;
  sunindextype size_;
  sunindextype first_volume_;  // index of the first volume's pressure in y
  double capacitance_;
  double flow_scale_;
  double transition_squared_;
  bool sparse_;
  std::vector<double> conductances_;  // Jacobian scratch, one per orifice
  SUNContext context_ = nullptr;
  void* ida_ = nullptr;
  N_Vector y_ = nullptr;
  N_Vector yp_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver solver_ = nullptr;
};

struct Measurement {
  std::vector<double> cpu_ms;
  hpsim::SolverStatistics statistics;
  hpsim::MemoryRecorder last_outputs;

  double median_ms() const { return median(cpu_ms); }
  double fastest_ms() const { return *std::min_element(cpu_ms.begin(), cpu_ms.end()); }
};

struct CaseResult {
  int volumes = 0;
  double load_ms = 0.0;
  double system_construction_ms = 0.0;  // part of hpsim's time
  Measurement framework;
  Measurement minimal;   // hand-coded, Formulation::kMinimal
  Measurement as_hpsim;  // hand-coded, Formulation::kAsHpsim
};

// Largest |a - b| / |b| over the pressures recorded last (at t_end).
double final_relative_difference(const hpsim::MemoryRecorder& a, const hpsim::MemoryRecorder& b) {
  const auto& last_a = a.rows.back();
  const auto& last_b = b.rows.back();
  if (last_a.size() != last_b.size()) return std::nan("");
  double largest = 0.0;
  for (std::size_t i = 0; i < last_a.size(); ++i) {
    largest = std::max(largest, std::fabs(last_a[i] - last_b[i]) / std::fabs(last_b[i]));
  }
  return largest;
}

void run_hand_coded(const ChainSpec& spec, Formulation formulation, Measurement& measurement) {
  hpsim::MemoryRecorder outputs;
  const double start = cpu_milliseconds();
  {
    HandCodedChain chain(spec, formulation);
    measurement.statistics = chain.run(outputs);
  }
  measurement.cpu_ms.push_back(cpu_milliseconds() - start);
  measurement.last_outputs = std::move(outputs);
}

CaseResult run_case(const ChainSpec& spec, int repeats) {
  CaseResult result;
  result.volumes = spec.volumes;
  const std::string netlist = chain_netlist(spec);
  const std::string name = fmt::format("volume_chain_{}.yaml", spec.volumes);

  std::vector<double> load_ms;
  hpsim::Model model;
  for (int r = 0; r < repeats; ++r) {
    const double start = cpu_milliseconds();
    model = hpsim::load_model_from_string(netlist, name);
    load_ms.push_back(cpu_milliseconds() - start);
  }
  result.load_ms = median(load_ms);

  // Interleaved, so that drifts of the machine (clock frequency, other load) hit all
  // three alike.
  std::vector<double> construction_ms;
  for (int r = 0; r < repeats; ++r) {
    {
      hpsim::MemoryRecorder outputs;
      const double start = cpu_milliseconds();
      {
        hpsim::System system(model);
        construction_ms.push_back(cpu_milliseconds() - start);
        result.framework.statistics = hpsim::simulate(system, model.settings, outputs);
      }
      result.framework.cpu_ms.push_back(cpu_milliseconds() - start);
      result.framework.last_outputs = std::move(outputs);
    }
    run_hand_coded(spec, Formulation::kMinimal, result.minimal);
    run_hand_coded(spec, Formulation::kAsHpsim, result.as_hpsim);
  }
  result.system_construction_ms = median(construction_ms);

  for (const Measurement* hand : {&result.minimal, &result.as_hpsim}) {
    const auto& framework_rows = result.framework.last_outputs.rows;
    const auto& hand_rows = hand->last_outputs.rows;
    if (framework_rows.size() != hand_rows.size() ||
        framework_rows.back().size() != hand_rows.back().size()) {
      throw std::runtime_error(fmt::format(
          "N = {}: hpsim recorded {} rows of {} values, the hand-coded program {} of {}",
          spec.volumes, framework_rows.size(), framework_rows.back().size(), hand_rows.size(),
          hand_rows.back().size()));
    }
  }
  return result;
}

// Nanoseconds per integration step and per volume: flat when cost is linear in N.
double ns_per_step_and_volume(const Measurement& m, int volumes) {
  return 1e6 * m.median_ms() / (static_cast<double>(m.statistics.steps) * volumes);
}

void print_results(const std::vector<CaseResult>& results, const ChainSpec& spec, int repeats) {
  std::printf(
      "volume chain: supply %g bar -> orifice -> N x (volume %g L -> orifice) -> tank "
      "%g bar\n",
      spec.supply_pressure / 1e5, spec.volume * 1e3, spec.tank_pressure / 1e5);
  std::printf(
      "orifices %g mm, cq %g; t_end %g s, outputs every %g s, rtol %g, atol %g x nominal; "
      "linear solver %s; times are medians of %d runs\n",
      spec.orifice_diameter * 1e3, spec.discharge_coefficient, spec.t_end, spec.output_interval,
      spec.rtol, spec.atol, spec.linear_solver.c_str(), repeats);

  std::printf("\nhpsim against the hand-coded program (minimal unknowns):\n\n");
  std::printf(
      "| N | unknowns hpsim / hand | hpsim [ms] | hand-coded [ms] | ratio | "
      "ratio of fastest runs | steps hpsim / hand | residual evals hpsim / hand | "
      "Jacobian evals hpsim / hand | max rel. diff. of final p |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const CaseResult& r : results) {
    const auto& f = r.framework.statistics;
    const auto& h = r.minimal.statistics;
    std::printf(
        "| %d | %zu / %zu | %.2f | %.2f | %.2f | %.2f | %ld / %ld | %ld / %ld | %ld / %ld | "
        "%.1e |\n",
        r.volumes, f.unknowns, h.unknowns, r.framework.median_ms(), r.minimal.median_ms(),
        r.framework.median_ms() / r.minimal.median_ms(),
        r.framework.fastest_ms() / r.minimal.fastest_ms(), f.steps, h.steps, f.residual_evaluations,
        h.residual_evaluations, f.jacobian_evaluations, h.jacobian_evaluations,
        final_relative_difference(r.framework.last_outputs, r.minimal.last_outputs));
  }

  std::printf(
      "\nhpsim against the hand-coded program with hpsim's unknowns (same steps expected):\n\n");
  std::printf(
      "| N | unknowns | hpsim [ms] | hand-coded, hpsim's unknowns [ms] | ratio | "
      "steps hpsim / hand | residual evals hpsim / hand | Jacobian evals hpsim / hand | "
      "max rel. diff. of final p |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const CaseResult& r : results) {
    const auto& f = r.framework.statistics;
    const auto& h = r.as_hpsim.statistics;
    std::printf("| %d | %zu | %.2f | %.2f | %.2f | %ld / %ld | %ld / %ld | %ld / %ld | %.1e |\n",
                r.volumes, h.unknowns, r.framework.median_ms(), r.as_hpsim.median_ms(),
                r.framework.median_ms() / r.as_hpsim.median_ms(), f.steps, h.steps,
                f.residual_evaluations, h.residual_evaluations, f.jacobian_evaluations,
                h.jacobian_evaluations,
                final_relative_difference(r.framework.last_outputs, r.as_hpsim.last_outputs));
  }

  std::printf("\ngrowth with N (ns per step per volume: flat = linear cost):\n\n");
  std::printf(
      "| N | load netlist [ms] | System construction [ms] | hpsim | hand, minimal | "
      "hand, hpsim's unknowns | volumes above 2 bar at t_end |\n");
  std::printf("|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const CaseResult& r : results) {
    const auto& last = r.framework.last_outputs.rows.back();
    const auto reached = std::count_if(last.begin(), last.end(),
                                       [&](double p) { return p > 2.0 * spec.initial_pressure; });
    std::printf("| %d | %.2f | %.3f | %.0f | %.0f | %.0f | %td |\n", r.volumes, r.load_ms,
                r.system_construction_ms, ns_per_step_and_volume(r.framework, r.volumes),
                ns_per_step_and_volume(r.minimal, r.volumes),
                ns_per_step_and_volume(r.as_hpsim, r.volumes), reached);
  }
}

// Runs one solver alone, for profiling it (perf, callgrind) without the others.
void run_only(const ChainSpec& spec, std::string_view solver, int repeats) {
  Measurement measurement;
  if (solver == "hpsim") {
    const hpsim::Model model = hpsim::load_model_from_string(chain_netlist(spec), "chain.yaml");
    for (int r = 0; r < repeats; ++r) {
      hpsim::MemoryRecorder outputs;
      const double start = cpu_milliseconds();
      {
        hpsim::System system(model);
        measurement.statistics = hpsim::simulate(system, model.settings, outputs);
      }
      measurement.cpu_ms.push_back(cpu_milliseconds() - start);
    }
  } else {
    const Formulation formulation =
        solver == "minimal" ? Formulation::kMinimal : Formulation::kAsHpsim;
    for (int r = 0; r < repeats; ++r) run_hand_coded(spec, formulation, measurement);
  }
  std::printf("%.*s, N = %d: %.3f ms (median of %d), %ld steps, %ld residuals, %ld Jacobians\n",
              static_cast<int>(solver.size()), solver.data(), spec.volumes, measurement.median_ms(),
              repeats, measurement.statistics.steps, measurement.statistics.residual_evaluations,
              measurement.statistics.jacobian_evaluations);
}

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr,
               "bench_volume_chain: %s\nusage: bench_volume_chain [--repeats R] "
               "[--linear-solver klu|dense] [--only hpsim|minimal|as-hpsim] [N ...]\n",
               message.c_str());
  std::exit(2);
}

int parse_positive(std::string_view text, const char* what) {
  try {
    std::size_t used = 0;
    const int value = std::stoi(std::string(text), &used);
    if (used == text.size() && value > 0) return value;
  } catch (const std::exception&) {
  }
  usage_error(fmt::format("{} must be a positive integer, got '{}'", what, text));
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes;
  int repeats = 5;
  ChainSpec base;
  std::string only;  // empty: all three side by side
  for (int a = 1; a < argc; ++a) {
    const std::string_view argument = argv[a];
    if (argument == "--repeats" || argument == "-r") {
      if (++a == argc) usage_error("--repeats needs a value");
      repeats = parse_positive(argv[a], "--repeats");
    } else if (argument == "--linear-solver") {
      if (++a == argc) usage_error("--linear-solver needs a value");
      base.linear_solver = argv[a];
      if (base.linear_solver != "klu" && base.linear_solver != "dense") {
        usage_error("--linear-solver must be klu or dense");
      }
    } else if (argument == "--only") {
      if (++a == argc) usage_error("--only needs a value");
      only = argv[a];
      if (only != "hpsim" && only != "minimal" && only != "as-hpsim") {
        usage_error("--only must be hpsim, minimal or as-hpsim");
      }
    } else if (argument == "--sundials-vectors") {
      base.sundials_vectors = true;
    } else if (argument == "--netlist") {
      // The chain's netlist for N volumes on standard output (for timing `hpsim check`).
      if (++a == argc) usage_error("--netlist needs N");
      base.volumes = parse_positive(argv[a], "N");
      std::fputs(chain_netlist(base).c_str(), stdout);
      return 0;
    } else if (argument == "--help" || argument == "-h") {
      usage_error("runs hpsim and a hand-coded IDA program on chains of N volumes");
    } else {
      sizes.push_back(parse_positive(argument, "N"));
    }
  }
  if (sizes.empty()) sizes = {10, 100, 1000};

  try {
    std::vector<CaseResult> results;
    for (int n : sizes) {
      ChainSpec spec = base;
      spec.volumes = n;
      if (!only.empty()) {
        run_only(spec, only, repeats);
        continue;
      }
      std::fprintf(stderr, "N = %d ...\n", n);
      results.push_back(run_case(spec, repeats));
    }
    if (only.empty()) print_results(results, base, repeats);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "bench_volume_chain: %s\n", error.what());
    return 1;
  }
  return 0;
}
