// Fuzz target: the study loader, located in models/studies/ so that its variants' model
// paths resolve. A user error is a ModelError (located) or UnitError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "framework/study.hpp"
#include "framework/units.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const hpsim::Study study = hpsim::load_study_from_string(
        text, std::string(HPSIM_SOURCE_DIR) + "/models/studies/fuzz.yaml");
    if (study.cases().size() < 100000) {
      for (const hpsim::StudyCase& study_case : study.cases()) (void)study_case;
    }
  } catch (const hpsim::ModelError&) {
  } catch (const hpsim::UnitError&) {
  }
  return 0;
}
