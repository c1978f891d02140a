// The hpsim command line, run as a process in a fresh temporary directory.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "framework/io/state_space_file.hpp"
#include "framework/numerics/state_space.hpp"
#include "tests/cli_harness.hpp"

namespace {

namespace fs = std::filesystem;
namespace testing = hpsim::testing;

const std::string kModels = std::string(HPSIM_SOURCE_DIR) + "/models/basics/";

using testing::CommandResult;
using testing::read_text;

std::vector<std::string> read_lines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

class Cli : public testing::CliTest {
 protected:
  // Column `name` of a CSV written by `hpsim run`, and its time column.
  std::vector<double> column(const std::string& csv, const std::string& name,
                             std::vector<double>* times = nullptr) const {
    const std::vector<std::string> lines = read_lines(work() / csv);
    if (lines.empty()) return {};
    std::vector<std::string> header;
    std::stringstream fields(lines[0]);
    for (std::string field; std::getline(fields, field, ',');) header.push_back(field);
    const auto index = std::find(header.begin(), header.end(), name) - header.begin();
    if (index == static_cast<long>(header.size())) {
      ADD_FAILURE() << "no column " << name << " in " << csv;
      return {};
    }
    std::vector<double> values;
    for (std::size_t i = 1; i < lines.size(); ++i) {
      std::stringstream row(lines[i]);
      std::string field;
      for (long j = 0; j <= index && std::getline(row, field, ','); ++j) {
        if (j == 0 && times != nullptr) times->push_back(std::stod(field));
      }
      values.push_back(std::stod(field));
    }
    return values;
  }
};

// The first time `x` changes sign, by linear interpolation.
double first_zero_crossing(const std::vector<double>& t, const std::vector<double>& x) {
  for (std::size_t i = 1; i < x.size(); ++i) {
    if ((x[i - 1] < 0) != (x[i] < 0))
      return t[i - 1] + x[i - 1] / (x[i - 1] - x[i]) * (t[i] - t[i - 1]);
  }
  return NAN;
}

// The closed form of mass_spring_damper.yaml (k = 100 N/m, c = 0.4 N*s/m): x =
// x0 e^(-zeta wn t) (cos wd t + zeta/sqrt(1 - zeta^2) sin wd t) first vanishes at
// wd t = pi/2 + asin(zeta).
double exact_first_zero(double mass) {
  const double wn = std::sqrt(100.0 / mass);
  const double zeta = 0.4 / (2.0 * std::sqrt(100.0 * mass));
  return (M_PI / 2.0 + std::asin(zeta)) / (wn * std::sqrt(1.0 - zeta * zeta));
}

TEST_F(Cli, RunWritesTheCsvAndItsUnits) {
  const CommandResult run = hpsim({"run", kModels + "mass_spring_damper.yaml", "-o", "out.csv"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("5001 rows"), std::string::npos) << run.out;
  EXPECT_EQ(files(), (std::set<std::string>{"out.csv", "out.units.csv"}));
  const std::vector<std::string> lines = read_lines(work() / "out.csv");
  ASSERT_EQ(lines.size(), 5002u);  // header + 5001 rows
  EXPECT_EQ(lines[0], "time,x,v,a,spring_force");
  EXPECT_EQ(lines[1].rfind("0,0.01,0,", 0), 0u) << lines[1];
  EXPECT_EQ(lines.back().rfind("5,", 0), 0u) << lines.back();
  const std::vector<std::string> units = read_lines(work() / "out.units.csv");
  EXPECT_EQ(units, (std::vector<std::string>{"name,unit", "time,s", "x,m", "v,m/s", "a,m/s^2",
                                             "spring_force,N"}));
}

TEST_F(Cli, TEndShortensTheRun) {
  const CommandResult run =
      hpsim({"run", kModels + "mass_spring_damper.yaml", "-o", "out.csv", "--t-end", "1 s", "-q"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out, "");  // -q
  std::vector<double> times;
  column("out.csv", "x", &times);
  ASSERT_EQ(times.size(), 1001u);
  EXPECT_DOUBLE_EQ(times.back(), 1.0);
}

TEST_F(Cli, SetChangesTheResult) {
  const std::string model = kModels + "mass_spring_damper.yaml";
  ASSERT_EQ(hpsim({"run", model, "-o", "light.csv", "--t-end", "1 s"}).exit_code, 0);
  const CommandResult heavy =
      hpsim({"run", model, "-o", "heavy.csv", "--t-end", "1 s", "--set", "m=2 kg"});
  ASSERT_EQ(heavy.exit_code, 0) << heavy.err;
  std::vector<double> t_light, t_heavy;
  const std::vector<double> x_light = column("light.csv", "x", &t_light);
  const std::vector<double> x_heavy = column("heavy.csv", "x", &t_heavy);
  // The period grows by sqrt(2) with twice the mass.
  EXPECT_NEAR(first_zero_crossing(t_light, x_light), exact_first_zero(1.0), 1e-5);
  EXPECT_NEAR(first_zero_crossing(t_heavy, x_heavy), exact_first_zero(2.0), 1e-5);
  EXPECT_NEAR(first_zero_crossing(t_heavy, x_heavy) / first_zero_crossing(t_light, x_light),
              std::sqrt(2.0), 0.01);
}

TEST_F(Cli, CheckPrintsTheSystemSize) {
  // Nets: ground (imposed, algebraic) and body (differential); internal: the ground's
  // force, the spring's extension, the mass's position.
  const CommandResult msd = hpsim({"check", kModels + "mass_spring_damper.yaml"});
  ASSERT_EQ(msd.exit_code, 0) << msd.err;
  EXPECT_NE(msd.out.find("components: 4\n"), std::string::npos) << msd.out;
  EXPECT_NE(msd.out.find("nets: 2\n"), std::string::npos) << msd.out;
  EXPECT_NE(msd.out.find("unknowns: 5 (3 differential, 2 algebraic)"), std::string::npos)
      << msd.out;
  // The entries that can be nonzero: the ground's balance on its force, the spring's
  // extension and both velocities (4); the body's balance on the extension and both
  // velocities (3); the ground's equation on its velocity (1); the extension's rate on
  // itself and both velocities (3); the position's rate on itself and the body's velocity (2).
  EXPECT_NE(msd.out.find("Jacobian nonzeros: 13\n"), std::string::npos) << msd.out;
  // The chamber's pressure is differential; the supply's pressure and flow are algebraic.
  const CommandResult fill =
      hpsim({"check", kModels + "orifice_fill.yaml", "--set", "supply=50 bar"});
  ASSERT_EQ(fill.exit_code, 0) << fill.err;
  EXPECT_NE(fill.out.find("unknowns: 3 (1 differential, 2 algebraic)"), std::string::npos)
      << fill.out;
  EXPECT_TRUE(files().empty());
}

TEST_F(Cli, LinearizePrintsTheModes) {
  // m x'' + c x' + k x = 0 (1 kg, 0.4 N*s/m, 100 N/m): s = -0.2 +- i sqrt(100 - 0.04),
  // natural frequency sqrt(100)/2 pi = 1.592 Hz, damping ratio 0.4 / (2 sqrt(100)) = 0.02.
  const CommandResult modes = hpsim({"linearize", kModels + "mass_spring_damper.yaml"});
  ASSERT_EQ(modes.exit_code, 0) << modes.err;
  EXPECT_NE(modes.out.find("| 1.592 | 0.02 | -0.2+9.998i | spring.s (1.00); "), std::string::npos)
      << modes.out;
  const CommandResult heavy =
      hpsim({"linearize", kModels + "mass_spring_damper.yaml", "--set", "m=4 kg"});
  ASSERT_EQ(heavy.exit_code, 0) << heavy.err;
  EXPECT_NE(heavy.out.find("| 0.7958 | 0.01 | -0.05+5i |"), std::string::npos) << heavy.out;
  const CommandResult capped =
      hpsim({"linearize", kModels + "mass_spring_damper.yaml", "--max-frequency", "1"});
  ASSERT_EQ(capped.exit_code, 0) << capped.err;
  EXPECT_EQ(capped.out.find("| 1.592 |"), std::string::npos) << capped.out;
  EXPECT_TRUE(files().empty());
}

TEST_F(Cli, IdentifyRecoversASampledFirstOrderPlantAndSavesIt) {
  // T y' + y = k u with u held over each 10 ms output interval (a random binary input
  // switching on the rows): exactly y(k+1) = a y(k) + b u(k), a = exp(-dT/T),
  // b = k (1 - a). The run's tolerance, not the fit, limits the agreement.
  write("plant.yaml", R"(
components:
  u: {type: signal.random_binary, amplitude: 1, period: 10 ms, seed: 3}
  plant: {type: signal.low_pass, cutoff: 2 Hz, gain: 3}
connections:
  - [u.y, plant.u]
outputs: {u: u.y, y: plant.y}
simulation: {t_end: 4 s, output_interval: 10 ms, rtol: 1e-10, atol: 1e-12}
)");
  ASSERT_EQ(hpsim({"run", "plant.yaml", "-o", "data.csv", "-q"}).exit_code, 0);
  const CommandResult identified =
      hpsim({"identify", "data.csv", "--input", "u", "--output", "y", "--na", "1", "--nb", "1",
             "--delay", "1", "--save", "model.yaml"});
  ASSERT_EQ(identified.exit_code, 0) << identified.err;
  EXPECT_NE(identified.out.find("fit 100.00 %"), std::string::npos) << identified.out;
  const hpsim::StateSpaceModel model = hpsim::read_state_space((work() / "model.yaml").string());
  const double a = std::exp(-0.01 * 2.0 * M_PI * 2.0);
  EXPECT_NEAR(model.A(0, 0), a, 1e-7);
  EXPECT_NEAR(model.C(0, 0) * model.B(0, 0), 3.0 * (1.0 - a), 1e-7);
  EXPECT_EQ(model.sample_time, 0.01);
  // Columns that do not exist, and rows that are not evenly spaced, are errors.
  const CommandResult missing = hpsim({"identify", "data.csv", "--input", "v", "--output", "y"});
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("v"), std::string::npos) << missing.err;
}

TEST_F(Cli, MaxWallStopsARunWithAClearErrorAndNoFile) {
  const std::string truck =
      std::string(HPSIM_SOURCE_DIR) + "/models/truck/passive_proposed_hpd.yaml";
  const CommandResult run = hpsim({"run", truck, "-o", "out.csv", "--max-wall", "0.2 s"});
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("wall-time limit of 0.2 s reached"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("hint:"), std::string::npos) << run.err;
  EXPECT_TRUE(files().empty()) << "no partial CSV";
  const CommandResult bad = hpsim({"run", truck, "--max-wall", "2 kg"});
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.err.find("--max-wall"), std::string::npos) << bad.err;
}

TEST_F(Cli, SigintAndSigtermLeaveNoPartialOutput) {
  const std::string truck =
      std::string(HPSIM_SOURCE_DIR) + "/models/truck/passive_proposed_hpd.yaml";
  for (const char* signal_name : {"INT", "TERM"}) {
    std::string command = "cd ";
    command.append(testing::shell_quote(work().string()))
        .append(" && (")
        .append(testing::shell_quote(HPSIM_CLI_PATH));
    command.append(" run ")
        .append(testing::shell_quote(truck))
        .append(" -o out.csv 2> err.txt & pid=$!; ");
    command.append("sleep 1; kill -")
        .append(signal_name)
        .append(" $pid; wait $pid; echo $? > status)");
    ASSERT_EQ(std::system(command.c_str()), 0);
    const std::string status = read_text(work() / "status");
    EXPECT_EQ(std::stoi(status), std::string(signal_name) == "INT" ? 130 : 143) << status;
    EXPECT_NE(read_text(work() / "err.txt").find("no partial results were kept"), std::string::npos)
        << read_text(work() / "err.txt");
    EXPECT_EQ(files(), (std::set<std::string>{"err.txt", "status"})) << "only the test's own files";
    fs::remove(work() / "err.txt");
    fs::remove(work() / "status");
  }
}

TEST_F(Cli, ListAndDescribe) {
  const CommandResult list = hpsim({"list"});
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_NE(list.out.find("hydraulic.volume "), std::string::npos) << list.out;
  EXPECT_NE(list.out.find("translational.mass "), std::string::npos) << list.out;

  const CommandResult volume = hpsim({"describe", "hydraulic.volume"});
  ASSERT_EQ(volume.exit_code, 0) << volume.err;
  for (const char* text : {"ports:", "hydraulic (pressure [Pa]", "parameters:", "volume ",
                           "required, > 0 m^3", "q = (V / B) dp/dt"}) {
    EXPECT_NE(volume.out.find(text), std::string::npos) << "no '" << text << "' in:\n"
                                                        << volume.out;
  }

  const CommandResult unknown = hpsim({"describe", "nosuch.type"});
  EXPECT_NE(unknown.exit_code, 0);
  EXPECT_NE(unknown.err.find("unknown component type 'nosuch.type'"), std::string::npos)
      << unknown.err;
}

TEST_F(Cli, NetlistErrorIsLocatedAndLeavesNoOutput) {
  write("bad.yaml", R"(components:
  ground: {type: translational.ground}
  body: {type: translational.mass, mass: -1 kg}
connections:
  - [ground.p, body.p]
)");
  const CommandResult run = hpsim({"run", "bad.yaml", "-o", "out.csv"});
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.err.find("bad.yaml:3:42: component 'body'"), std::string::npos) << run.err;
  EXPECT_EQ(files(), std::set<std::string>{"bad.yaml"});
}

TEST_F(Cli, BadArgumentsFail) {
  const std::string model = kModels + "mass_spring_damper.yaml";
  const CommandResult missing = hpsim({"run", "nosuch.yaml"});
  EXPECT_NE(missing.exit_code, 0);
  EXPECT_NE(missing.err.find("nosuch.yaml"), std::string::npos) << missing.err;

  const CommandResult set = hpsim({"run", model, "--set", "m"});
  EXPECT_NE(set.exit_code, 0);
  EXPECT_NE(set.err.find("'m' is not of the form name=value"), std::string::npos) << set.err;

  const CommandResult t_end = hpsim({"run", model, "--t-end", "1 m"});
  EXPECT_NE(t_end.exit_code, 0);
  EXPECT_NE(t_end.err.find("--t-end: '1 m' has dimension m"), std::string::npos) << t_end.err;

  const CommandResult unknown_set = hpsim({"check", model, "--set", "body.colour=red"});
  EXPECT_NE(unknown_set.exit_code, 0);
  EXPECT_NE(unknown_set.err.find("--set body.colour=red: component 'body'"), std::string::npos)
      << unknown_set.err;

  const CommandResult bogus = hpsim({"bogus"});
  EXPECT_NE(bogus.exit_code, 0);
  EXPECT_NE(bogus.err.find("unknown command 'bogus'"), std::string::npos) << bogus.err;

  const CommandResult none = hpsim({});
  EXPECT_NE(none.exit_code, 0);
  EXPECT_NE(none.err.find("subcommand is required"), std::string::npos) << none.err;
  EXPECT_TRUE(files().empty());  // and no default <model>.csv either
}

TEST_F(Cli, SolverFailureLeavesNoOutput) {
  // Five steps per output interval are far too few for the orifice fill.
  std::string netlist = read_text(kModels + "orifice_fill.yaml");
  const std::size_t settings = netlist.find("simulation:");
  ASSERT_NE(settings, std::string::npos);
  netlist = netlist.substr(0, settings) + "simulation: {t_end: 0.5 s, max_steps: 5}\n";
  write("fail.yaml", netlist);
  write("keep.csv", "earlier result\n");

  const CommandResult fresh = hpsim({"run", "fail.yaml", "-o", "out.csv"});
  EXPECT_NE(fresh.exit_code, 0);
  EXPECT_NE(fresh.err.find("simulation failed at t = "), std::string::npos) << fresh.err;
  EXPECT_NE(fresh.err.find("IDA_TOO_MUCH_WORK"), std::string::npos) << fresh.err;
  EXPECT_NE(fresh.err.find("max_steps"), std::string::npos) << fresh.err;  // the hint

  // An earlier result under the same name is left as it was.
  EXPECT_NE(hpsim({"run", "fail.yaml", "-o", "keep.csv"}).exit_code, 0);
  EXPECT_EQ(read_text(work() / "keep.csv"), "earlier result\n");
  EXPECT_EQ(files(), (std::set<std::string>{"fail.yaml", "keep.csv"}));  // no out.csv, no .tmp-*
}

}  // namespace
