// Errors that suggest: a misspelt type, parameter, port, component, key, setting or --set
// name gets the closest existing name; an unknown type with none close asks for a plugin;
// a YAML error points at the real mistake (an unclosed brace, a tab).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>

#include "framework/core/suggest.hpp"
#include "framework/netlist/netlist.hpp"

namespace hpsim {
namespace {

TEST(Suggest, EditDistanceCountsInsertionsDeletionsSubstitutionsAndSwaps) {
  EXPECT_EQ(edit_distance("orifice", "orifice"), 0);
  EXPECT_EQ(edit_distance("orifce", "orifice"), 1);    // a letter left out
  EXPECT_EQ(edit_distance("oriffice", "orifice"), 1);  // one too many
  EXPECT_EQ(edit_distance("orifise", "orifice"), 1);   // one wrong
  EXPECT_EQ(edit_distance("oirfice", "orifice"), 1);   // two swapped
  EXPECT_EQ(edit_distance("Orifice", "orifice"), 0);   // case does not count
  EXPECT_EQ(edit_distance("", "abc"), 3);
}

TEST(Suggest, OnlyAClearlyClosestNameIsSuggested) {
  EXPECT_EQ(did_you_mean("stifness", {"stiffness", "damping", "preload"}),
            " (did you mean 'stiffness'?)");
  EXPECT_EQ(did_you_mean("mass", {"stiffness", "damping"}), "");  // nothing close
  EXPECT_EQ(did_you_mean("ab", {"ac", "ad"}), "");                // two as close
}

std::string load_error(const std::string& text, const LoadOptions& options = {}) {
  try {
    load_model_from_string(text, "suggest.yaml", options);
  } catch (const ModelError& error) {
    return error.what();
  }
  return "(loaded)";
}

TEST(Suggest, TheLoaderSuggestsTheNameMeant) {
  const std::string tank = "components:\n  t: {type: hydraulic.tank}\n";
  EXPECT_NE(load_error("components:\n  v: {type: hydraulic.turbulent_orifce, diameter: 1 mm}\n")
                .find("unknown component type 'hydraulic.turbulent_orifce' (did you mean "
                      "'hydraulic.turbulent_orifice'?)"),
            std::string::npos);
  EXPECT_NE(load_error("components:\n  v: {type: hydraulic.not_a_type}\n")
                .find("not in the registry: is its plugin loaded?"),
            std::string::npos);
  EXPECT_NE(load_error("componets:\n  t: {type: hydraulic.tank}\n")
                .find("unknown top-level key 'componets' (did you mean 'components'?)"),
            std::string::npos);
  EXPECT_NE(load_error("components:\n  t: {type: hydraulic.tank, presure: 1 bar}\n")
                .find("unknown parameter 'presure' (did you mean 'pressure'?)"),
            std::string::npos);
  EXPECT_NE(load_error(tank + "connections:\n  - [t.b, t.a]\n").find("has no port 'b'"),
            std::string::npos);
  EXPECT_NE(load_error(tank + "connections:\n  - [tt.a, t.a]\n")
                .find("unknown component 'tt' in 'tt.a' (did you mean 't'?)"),
            std::string::npos);
  EXPECT_NE(load_error(tank + "simulation: {t_ned: 1 s}\n")
                .find("unknown simulation setting 't_ned' (did you mean 't_end'?)"),
            std::string::npos);
  LoadOptions options;
  options.overrides = {{"pressur", "2 bar"}};
  EXPECT_NE(load_error("parameters: {pressure: 1 bar}\ncomponents:\n"
                       "  t: {type: hydraulic.tank, pressure: $pressure}\n",
                       options)
                .find("the model has no parameter 'pressur' (did you mean 'pressure'?)"),
            std::string::npos);
}

TEST(Suggest, AYamlErrorPointsAtTheUnclosedBraceOrTheTab) {
  const auto where = [](const std::string& text) {
    try {
      load_model_from_string(text, "suggest.yaml");
    } catch (const ModelError& error) {
      return fmt::format("{}:{} {}", error.where().line, error.where().column, error.message());
    }
    return std::string("(loaded)");
  };
  // yaml-cpp gives up at line 3; the brace was opened at line 2, column 6.
  EXPECT_EQ(where("components:\n  t: {type: hydraulic.tank\n  v: {type: hydraulic.tank}\n"),
            "2:6 malformed YAML: this '{' is not closed (the parser gave up at line 3, column 4)");
  EXPECT_EQ(where("components:\n  t: {type: hydraulic.tank}\n  v: [1, 2\n  w: 3\n").substr(0, 40),
            "3:6 malformed YAML: this '[' is not clos");
  // A brace inside quotes or a comment opens nothing.
  EXPECT_EQ(where("components: # {\n  t: {type: hydraulic.tank, p0: '{'\n  v: 1\n").substr(0, 4),
            "2:6 ");
  EXPECT_EQ(where("components:\n\tt: {type: hydraulic.tank}\n"),
            "2:1 malformed YAML: a tab in the indentation (YAML indents with spaces only)");
}

}  // namespace
}  // namespace hpsim
