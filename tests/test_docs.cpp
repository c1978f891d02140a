// The component reference in docs/ is the registry's own description, kept current.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "framework/describe.hpp"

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

}  // namespace
}  // namespace hpsim
