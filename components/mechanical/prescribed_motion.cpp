#include <memory>

#include "components/common/waveform.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Prescribed motion; equations in kDescription (hpsim describe translational.prescribed_motion).
class PrescribedMotion final : public ComponentBase<PrescribedMotion> {
 public:
  static constexpr const char* kDescription =
      "Prescribed position x(t) of a flange, imposed as its velocity v = dx/dt.\n"
      "  kind sine:  x = offset + amplitude sin(2 pi frequency t + phase)\n"
      "  kind step:  x = initial + height (1 - cos(pi (t - time)/rise_time))/2 during the rise\n"
      "  kind table: x linear between (times, values); the solver restarts at each breakpoint\n"
      "  force: unknown force from the net on the actuator";

  explicit PrescribedMotion(Builder& b) {
    const std::string kind =
        b.choice("kind", {"sine", "step", "table"}, std::nullopt, "shape of the motion");
    const Waveform::Kind waveform_kind = kind == "sine"   ? Waveform::Kind::kSine
                                         : kind == "step" ? Waveform::Kind::kStep
                                                          : Waveform::Kind::kTable;
    motion_ = std::make_unique<Waveform>(b, waveform_kind, "m", true);
    port_ = b.port("p", Domain::kTranslational, "driven flange");
    b.imposes_across(port_);
    reaction_ = b.algebraic("f", "N", 0.0, 1e3, "force from the net on the actuator");
    position_ = b.observable("x", "m", "imposed position");
    force_ = b.observable("force", "N", "force from the net on the actuator");
  }

  template <class S>
  void residual(Equations<S>& x) const {
    x.add_through(port_, x.value(reaction_));
    x.set_residual(reaction_, x.across(port_) - motion_->rate(x.time()));
    x.observe(position_, motion_->value(x.time()));
    x.observe(force_, x.value(reaction_));
  }

  double next_time_event(double t) const override { return motion_->next_discontinuity(t); }

 private:
  std::unique_ptr<Waveform> motion_;
  PortId port_;
  VarId reaction_;
  ObservableId position_, force_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::PrescribedMotion, "translational.prescribed_motion")
