// `hpsim graph`: the schematic's boxes, clusters and nets, closed subsystems, the focus on
// one subsystem, and the pictures Graphviz draws from it.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "framework/io/schematic.hpp"
#include "framework/netlist/netlist.hpp"
#include "tests/cli_harness.hpp"
#include "tests/png_reader.hpp"

namespace hpsim {
namespace {

const std::string kQuarterCar =
    std::string(HPSIM_SOURCE_DIR) + "/models/quarter_car/proposed_hpd.yaml";

int count(const std::string& text, const std::string& pattern) {
  const std::regex expression(pattern);
  return static_cast<int>(
      std::distance(std::sregex_iterator(text.begin(), text.end(), expression), {}));
}

TEST(Schematic, EveryComponentIsABoxAndEverySubsystemACluster) {
  const Model model = load_model(kQuarterCar);
  const std::string dot = schematic_dot(model);
  EXPECT_EQ(count(dot, R"(\n  +b\d+ \[label=)"), static_cast<int>(model.components.size()));
  EXPECT_NE(dot.find("subgraph \"cluster_damper\""), std::string::npos);
  // Each box names its instance and its type, each port a field the nets end at.
  EXPECT_NE(dot.find("cv1\\nhydraulic.check_valve"), std::string::npos);
  EXPECT_NE(dot.find("<p2> road_rate"), std::string::npos);
  // The road's two signals are arrows from its outputs to the tyre's inputs.
  EXPECT_EQ(count(dot, "arrowhead=normal\\]"), 2 + 1);  // and the legend's
  // Nets of more than two ports meet at a junction; the body net of two is one line.
  EXPECT_GT(count(dot, R"(j\d+ \[shape=point)"), 0);
  EXPECT_NE(dot.find("color=\"#1f5fbf\""), std::string::npos);  // hydraulic
  EXPECT_NE(dot.find("color=\"#2e8b3a\""), std::string::npos);  // translational
}

TEST(Schematic, AClosedSubsystemIsOneBoxWhoseInnerNetsAreNotDrawn) {
  const Model model = load_model(kQuarterCar);
  int in_damper = 0;
  for (const ComponentInstance& instance : model.components) {
    if (instance.name.rfind("damper.", 0) == 0) ++in_damper;
  }
  const std::string dot = schematic_dot(model, 0);
  EXPECT_EQ(dot.find("cluster_damper"), std::string::npos);
  EXPECT_NE(dot.find(fmt::format("damper\\n(subsystem, {} components)", in_damper)),
            std::string::npos);
  EXPECT_EQ(count(dot, R"(\n  +b\d+ \[label=)"),
            static_cast<int>(model.components.size()) - in_damper + 1);
  // No hydraulic net leaves the damper, so none is drawn.
  EXPECT_EQ(dot.find("color=\"#1f5fbf\""), std::string::npos);
}

TEST(Schematic, WithinDrawsOneSubsystemAndNamesAMissingOne) {
  const Model model = load_model(kQuarterCar);
  const std::string dot = schematic_dot(model, -1, "damper");
  EXPECT_EQ(dot.find("vehicle.road"), std::string::npos);
  EXPECT_NE(dot.find("hydraulic.cylinder"), std::string::npos);
  try {
    schematic_dot(model, -1, "dampr");
    FAIL() << "a subsystem with no components was drawn";
  } catch (const ModelError& error) {
    EXPECT_NE(std::string(error.what())
                  .find("no component of quarter_car_proposed_hpd is inside "
                        "'dampr'"),
              std::string::npos)
        << error.what();
  }
}

class GraphCli : public testing::CliTest {};

TEST_F(GraphCli, DrawsSvgAndPngThroughGraphvizAndRefusesOtherNames) {
  auto result = hpsim({"graph", kQuarterCar, "-o", "car.svg"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(testing::read_text(work() / "car.svg").find("<svg"), std::string::npos);
  result = hpsim({"graph", kQuarterCar, "--depth", "0", "-o", "car.png"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(testing::read_text(work() / "car.png").substr(1, 3), "PNG");
  result = hpsim({"graph", kQuarterCar, "-o", "car.dot"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(testing::read_text(work() / "car.dot").rfind("digraph", 0), 0u);
  result = hpsim({"graph", kQuarterCar});
  EXPECT_EQ(result.out.rfind("digraph", 0), 0u);
  result = hpsim({"graph", kQuarterCar, "-o", "car.txt"});
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.err.find("must end in .dot, .svg, .png or .pdf"), std::string::npos)
      << result.err;
  EXPECT_EQ(files(), (std::set<std::string>{"car.svg", "car.png", "car.dot"}));
}

}  // namespace
}  // namespace hpsim

namespace hpsim {
namespace {

class CheckVerboseCli : public testing::CliTest {};

TEST_F(CheckVerboseCli, ListsTheAssembledSystemAndDrawsItsJacobianPattern) {
  const std::string fill = std::string(HPSIM_SOURCE_DIR) + "/models/basics/orifice_fill.yaml";
  auto result = hpsim({"check", "-v", fill, "--spy", "pattern.svg"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  // Two nets (the supply's and the chamber's pressures) and the source's flow.
  EXPECT_NE(result.out.find("| 0 | pressure at supply.a, orifice.a | (net) | algebraic | Pa |"),
            std::string::npos)
      << result.out;
  EXPECT_NE(result.out.find("| 1 | pressure at orifice.b, chamber.a | (net) | differential | Pa |"),
            std::string::npos);
  EXPECT_NE(result.out.find("| 2 | supply.q | supply | algebraic | m^3/s |"), std::string::npos);
  EXPECT_NE(result.out.find("2  equation of supply.q (supply)"), std::string::npos);
  EXPECT_NE(result.out.find("1  hydraulic: pressure at orifice.b, chamber.a"), std::string::npos);
  // The pattern: a frame, the nets' shade and one square per entry (6).
  const std::string svg = testing::read_text(work() / "pattern.svg");
  EXPECT_EQ(count(svg, "<rect"), 2 + 6);
  // The same pattern as a PNG: 6-pixel cells inside a 10-pixel margin, black where an
  // entry is, the nets' 2 x 2 block shaded where there is none.
  result = hpsim({"check", fill, "--spy", "pattern.png"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const testing::DecodedPng png = testing::decode_png(testing::read_text(work() / "pattern.png"));
  ASSERT_EQ(png.width, 38u);
  ASSERT_EQ(png.height, 38u);
  int entries = 0;
  for (std::uint32_t row = 0; row < 3; ++row) {
    for (std::uint32_t column = 0; column < 3; ++column) {
      const std::uint32_t colour = testing::png_pixel(png, 10 + 6 * column + 3, 10 + 6 * row + 3);
      entries += colour == 0 ? 1 : 0;
      if (colour != 0) {
        EXPECT_EQ(colour, row < 2 && column < 2 ? 0xEEF3FBu : 0xFFFFFFu);
      }
    }
  }
  EXPECT_EQ(entries, 6);
  EXPECT_EQ(testing::png_pixel(png, 0, 0), 0x888888u);
  result = hpsim({"check", fill, "--spy", "pattern.jpg"});
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.err.find("must end in .svg or .png"), std::string::npos) << result.err;
}

TEST_F(CheckVerboseCli, ListsEachSubsystemInstanceWithItsParametersAndPorts) {
  const std::string car = std::string(HPSIM_SOURCE_DIR) + "/models/quarter_car/proposed_hpd.yaml";
  auto result = hpsim({"check", "-v", car, "--set", "damper.precharge=3 MPa"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("\n  damper ("), std::string::npos) << result.out;
  EXPECT_NE(result.out.find("models/dampers/proposed_hpd.yaml, at "), std::string::npos);
  EXPECT_NE(result.out.find("      parameter precharge = 3e+06 Pa\n"), std::string::npos)
      << result.out;
  EXPECT_NE(result.out.find("      port upper -> damper.damper.rod\n"), std::string::npos);
  EXPECT_NE(result.out.find("      port command -> (not used by this variant)\n"),
            std::string::npos);
}

}  // namespace
}  // namespace hpsim
