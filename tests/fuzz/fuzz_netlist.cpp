// Fuzz target: the netlist loader, located in models/quarter_car/ so that subsystem and
// parameter files it names resolve (`subsystem: ../dampers/proposed_hpd.yaml`). A user
// error is a ModelError (located), UnitError or ExpressionError; when the netlist loads,
// the system is assembled and its residual and Jacobian evaluated once at the start.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "framework/assembly/system.hpp"
#include "framework/core/expression.hpp"
#include "framework/core/plugin.hpp"
#include "framework/core/units.hpp"
#include "framework/netlist/netlist.hpp"
#include "tests/fuzz/exercise_netlist.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    hpsim::fuzz::exercise_netlist(text);
  } catch (const hpsim::ModelError&) {
  } catch (const hpsim::UnitError&) {
  } catch (const hpsim::ExpressionError&) {
  } catch (const hpsim::PluginError&) {
  }
  return 0;
}
