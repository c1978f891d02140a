// Loading a netlist that must fail, and checking where and how its error says so.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "framework/netlist/netlist.hpp"
#include "study/study.hpp"

namespace hpsim::testing {

// The what() of the ModelError that loading `text` throws ("" and a failure if none).
inline std::string load_error(const std::string& text) {
  try {
    load_model_from_string(text, "net.yaml");
  } catch (const ModelError& error) {
    return error.what();
  }
  ADD_FAILURE() << "no ModelError for:\n" << text;
  return "";
}

// The error starts with `location` ("net.yaml:2:58") and names each of `words`.
inline void expect_load_error(const std::string& text, const std::string& location,
                              const std::vector<std::string>& words) {
  const std::string message = load_error(text);
  EXPECT_EQ(message.rfind(location + ": ", 0), 0u) << "expected at " << location << ": " << message;
  for (const std::string& word : words) {
    EXPECT_NE(message.find(word), std::string::npos) << "no '" << word << "' in: " << message;
  }
}

// The ModelError that loading the study `text` (read as if from `path`) gives; a failure
// when it loads.
inline ModelError study_load_error(const std::string& text, const std::string& path) {
  try {
    load_study_from_string(text, path);
  } catch (const ModelError& error) {
    return error;
  }
  ADD_FAILURE() << "the study loaded:\n" << text;
  return ModelError(SourceLocation{}, "");
}

}  // namespace hpsim::testing
