// Fuzz target: the study loader, located in models/studies/ so that its variants' model
// paths resolve. A user error is a ModelError (located) or UnitError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "framework/core/units.hpp"
#include "study/study.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const hpsim::Study study = hpsim::load_study_from_string(
        text, std::string(HPSIM_SOURCE_DIR) + "/models/studies/fuzz.yaml");
    (void)study.cases();  // expanding variants x sweep x repeats must not fail either
  } catch (const hpsim::ModelError&) {
  } catch (const hpsim::UnitError&) {
  }
  return 0;
}
