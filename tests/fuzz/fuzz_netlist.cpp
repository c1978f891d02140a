// Fuzz target: the netlist loader, located in models/quarter_car/ so that subsystem and
// parameter files it names resolve (`subsystem: ../dampers/proposed_hpd.yaml`). A user
// error is a ModelError (located), UnitError or ExpressionError; when the netlist loads,
// the system is assembled and its residual and Jacobian evaluated once at the start.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "framework/expression.hpp"
#include "framework/netlist.hpp"
#include "framework/plugin.hpp"
#include "framework/system.hpp"
#include "framework/units.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const hpsim::Model model = hpsim::load_model_from_string(
        text, std::string(HPSIM_SOURCE_DIR) + "/models/quarter_car/fuzz.yaml");
    hpsim::System system(model);
    std::vector<double> residual(static_cast<std::size_t>(system.size()));
    std::vector<double> values(system.nonzeros());
    system.residual(model.settings.t_start, system.start_y().data(), system.start_yp().data(),
                    residual.data());
    system.jacobian(model.settings.t_start, system.start_y().data(), system.start_yp().data(), 1.0,
                    values.data());
  } catch (const hpsim::ModelError&) {
  } catch (const hpsim::UnitError&) {
  } catch (const hpsim::ExpressionError&) {
  } catch (const hpsim::PluginError&) {
  }
  return 0;
}
