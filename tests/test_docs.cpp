// The component reference in docs/ is the registry's own description, kept current, and
// the netlist format names only settings that exist.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "framework/core/describe.hpp"
#include "framework/netlist/netlist.hpp"

namespace hpsim {
namespace {

TEST(Docs, ComponentReferenceMatchesTheRegistry) {
  std::ifstream file(std::string(HPSIM_SOURCE_DIR) + "/docs/components.md");
  ASSERT_TRUE(file) << "docs/components.md is missing";
  std::stringstream committed;
  committed << file.rdbuf();
  EXPECT_EQ(committed.str(), component_reference_markdown())
      << "docs/components.md is stale: regenerate with "
         "`build/hpsim describe --all --markdown > docs/components.md`";
}

TEST(Docs, EveryTypeDescribesItsEquationAndParameters) {
  for (const ComponentType* type : Registry::instance().all()) {
    const std::string text = describe_text(*type);
    EXPECT_NE(text.find("ports:"), std::string::npos) << type->name;
    EXPECT_GT(type->description.size(), 20u)
        << type->name << " needs a description with its equation";
    const Declaration declaration = declaration_of(*type);
    for (const ParameterSpec& parameter : declaration.parameters) {
      EXPECT_FALSE(parameter.description.empty()) << type->name << "." << parameter.name;
    }
  }
}

TEST(Docs, ListShowsEachTypesWholeFirstSentence) {
  EXPECT_EQ(first_sentence("Discrete PID controller (paper Eqs. 58-59), trapezoidal integral,\n"
                           "derivative on the measurement. Output limits.\n  u = ..."),
            "Discrete PID controller (paper Eqs. 58-59), trapezoidal integral, derivative on "
            "the measurement.");
  EXPECT_EQ(first_sentence("Tank at constant pressure.\n  p = p0"), "Tank at constant pressure.");
  EXPECT_EQ(first_sentence("No full stop here\n\nNext paragraph."), "No full stop here");
  for (const ComponentType* type : Registry::instance().all()) {
    const std::string sentence = first_sentence(type->description);
    EXPECT_TRUE(!sentence.empty() && sentence.back() == '.') << type->name << ": " << sentence;
  }
}

TEST(Docs, EveryStartTheNetlistFormatNamesIsAccepted) {
  std::ifstream file(std::string(HPSIM_SOURCE_DIR) + "/docs/netlist-format.md");
  ASSERT_TRUE(file) << "docs/netlist-format.md is missing";
  std::stringstream text;
  text << file.rdbuf();
  const std::string doc = text.str();
  const std::regex mention("`start: ([a-z_]+)`");
  std::set<std::string> named;
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), mention);
       it != std::sregex_iterator(); ++it) {
    named.insert((*it)[1].str());
  }
  EXPECT_GE(named.size(), 2u) << "the format names its start modes";
  for (const std::string& start : named) {
    EXPECT_NO_THROW(load_model_from_string(
        "components:\n  body: {type: translational.mass, mass: 1 kg}\nsimulation: {start: " +
            start + "}\n",
        "start.yaml"))
        << "docs/netlist-format.md names `start: " << start << "`";
  }
}

}  // namespace
}  // namespace hpsim
