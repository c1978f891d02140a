#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "components/common/random.hpp"
#include "components/vehicle/road_profile.hpp"
#include "framework/core/registry.hpp"

namespace hpsim {

// Road height signal; equations in kDescription (hpsim describe vehicle.road).
class Road final : public ComponentBase<Road> {
 public:
  static constexpr const char* kDescription =
      "Road height signal y [m] under a wheel and its rate dy = dy/dt [m/s].\n"
      "  kind random_steps (the paper's quarter-car road): level uniform in [min, max], new\n"
      "    every period (seeded); rise_time > 0 makes each step a half-cosine of that duration,\n"
      "    z = z0 + (z1 - z0)(1 - cos(pi s))/2, s = (t - t_step)/rise_time; with rise_time 0\n"
      "    the rate is unbounded at the steps: dy may then feed nothing that reads it\n"
      "  kind iso8608: z = sum_i sqrt(2 Gd(n_i) dn) cos(2 pi n_i V (t - delay) + phi_i),\n"
      "    Gd(n) = Gd(0.1) (n/0.1)^-2, Gd(0.1) = 16e-6 m^3 for class A, x4 per class B..H\n"
      "  kind filtered_noise (paper Eq. 60): z' = -2 pi n00 V z + 2 pi n0 sqrt(Gd(n0) V) w,\n"
      "    w unit white noise sampled every noise_period, joined by a Catmull-Rom cubic\n"
      "    (continuous slope: the road is C2); n0 = 0.1 1/m; solved exactly per sample\n"
      "  kind sine: amplitude sin(2 pi frequency (t - delay) + phase)\n"
      "  kind bump: one cosine bump on a flat road, z = h (1 - cos(2 pi s))/2 over\n"
      "    s in [0, 1], s = (V (t - delay) - position) / length; h = bump_height (< 0: a\n"
      "    pothole), length = bump_length, position = bump_position\n"
      "  kind plank: a plank of height bump_height and length bump_length at bump_position,\n"
      "    each edge a half-cosine over edge_length; a one-sided obstacle for roll: set the\n"
      "    other track's bump_height to 0\n"
      "  delay: a rear axle sees the front's road delayed by its distance / speed\n"
      "  coherence isotropic (iso8608, filtered_noise; none: independent tracks): the track\n"
      "    is coherent with the partner track of partner_seed (a right wheel's with its left\n"
      "    wheel's), track_spacing B away, as on an isotropic surface (Kamash & Robson 1978)\n"
      "    with Gd ~ n^-2: coherence gamma(n) = 2 pi n B K1(2 pi n B) (K1: modified Bessel\n"
      "    function of the second kind), 0.5 at n = 0.2/B.\n"
      "    iso8608: harmonic i = gamma_i x the partner's + sqrt(1 - gamma_i^2) x its own\n"
      "    filtered_noise: z = z_own + y, y' = -b (y - (z_partner - z_own)), b = V/B: the\n"
      "    spectrum kept, coherence (real part) 1/(1 + (2 pi n B)^2), which gives the\n"
      "    left-right difference (the roll input) the isotropic surface's variance\n"
      "Random numbers depend only on (seed, index): a road is the same in every run.";

  explicit Road(Builder& b) {
    const std::string kind =
        b.choice("kind", {"random_steps", "iso8608", "filtered_noise", "sine", "bump", "plank"},
                 "random_steps", "profile kind");
    delay_ =
        b.real("delay", "s", 0.0, Bounds::non_negative(), "time delay (axle distance / speed)");
    const auto seed =
        static_cast<std::uint64_t>(b.integer("seed", 1, Bounds::non_negative(), "random seed"));
    output_ = b.signal_output("y", "road height");
    rate_output_ = b.signal_output("dy", "road vertical velocity dy/dt");
    b.signal_unit(output_, "m");
    b.signal_unit(rate_output_, "m/s");
    const bool coherent = b.choice("coherence", {"none", "isotropic"}, "none",
                                   "two-track coherence with the partner track (iso8608, "
                                   "filtered_noise)") == "isotropic";
    const auto partner_seed = static_cast<std::uint64_t>(
        b.integer("partner_seed", 0, Bounds::non_negative(),
                  "seed of the partner track (a right wheel's left track)"));
    const double spacing = b.real("track_spacing", "m", 2.0, Bounds::positive(),
                                  "lateral distance B to the partner track");
    // Every kind's parameters are declared whatever the kind, so a netlist can switch
    // kinds with one `--set road.kind=...` and keep the others' values.
    declare_random_steps(b, seed, kind == "random_steps");
    const Coherence coherence{coherent, partner_seed, spacing};
    declare_iso8608(b, seed, kind, coherence);
    const double amplitude = b.real("amplitude", "m", 0.01, Bounds::any(), "sine amplitude");
    const double frequency =
        b.real("frequency", "Hz", 1.0, Bounds::non_negative(), "sine frequency");
    const double phase = b.real("phase", "rad", 0.0, Bounds::any(), "sine phase");
    if (kind == "sine") {
      kind_ = Kind::kHarmonic;
      harmonics_.add(amplitude, 2.0 * std::numbers::pi * frequency, phase - std::numbers::pi / 2);
    }
    declare_obstacle(b, kind);
  }

  template <class S>
  void residual(Equations<S>& x) const {
    const RoadPoint road = point(x);
    x.set_output(output_, S(road.height));
    x.set_output(rate_output_, S(road.rate));
  }

  void on_sample(const LocalState& x, Modes& modes) const override {
    modes.set(previous_,
              step_point(x.time(), modes[previous_], modes[level_], modes[step_time_]).height);
    const auto index = static_cast<std::uint64_t>(modes[count_]);
    modes.set(level_, minimum_ + (maximum_ - minimum_) * uniform_from(seed_, index));
    modes.set(step_time_, x.time());
    modes.set(count_, static_cast<double>(index + 1));
  }

  // The end of the rise after the step at or before t, or after the next step. The road's
  // curvature jumps there; the steps themselves are sample hits. Step k is at
  // first_step + k period, as the sample hits are, so the end is step_time + rise_time.
  double next_time_event(double t) const override {
    if (kind_ == Kind::kObstacle) return obstacle_.next_breakpoint(t);
    if (rise_time_ <= 0.0) return kInfinity;
    const double step = std::max(0.0, std::floor((t - first_step_) / period_ + 1e-9));
    const double end = first_step_ + step * period_ + rise_time_;
    return end > t ? end : first_step_ + (step + 1.0) * period_ + rise_time_;
  }

 private:
  enum class Kind { kRandomSteps, kHarmonic, kFilteredNoise, kCoherentNoise, kObstacle };
  struct Coherence {
    bool on = false;
    std::uint64_t partner_seed = 0;
    double spacing = 0.0;
  };

  void declare_random_steps(Builder& b, std::uint64_t seed, bool chosen) {
    seed_ = seed;
    minimum_ = b.real("min", "m", -0.1, Bounds::any(), "lowest level");
    maximum_ = b.real("max", "m", 0.1, Bounds::any(), "highest level");
    b.require(maximum_ >= minimum_, "max", "max must not be below min");
    period_ = b.real("period", "s", 0.1, Bounds::positive(), "time between steps");
    // A delayed road steps later: the delay shifts the steps' times.
    first_step_ = b.real("first_step", "s", period_, Bounds::non_negative(),
                         "time of the first step (flat before it)") +
                  delay_;
    b.require(first_step_ >= 0.0, "delay", "the first step would come before t = 0");
    rise_time_ = b.real("rise_time", "s", 0.0, Bounds::non_negative(), "duration of each rise");
    b.require(rise_time_ < period_, "rise_time", "rise_time must be shorter than the period");
    if (!chosen) {
      rise_time_ = 0.0;
      return;
    }
    kind_ = Kind::kRandomSteps;
    b.sample_period(period_, first_step_);
    if (rise_time_ > 0.0) {
      b.time_events();
    } else {
      b.unavailable_output(rate_output_,
                           "with rise_time 0 (kind random_steps) the road steps at once and its "
                           "rate is unbounded: give rise_time > 0");
    }
    previous_ = b.mode("previous", 0.0, "level before the current step");
    level_ = b.mode("level", 0.0, "level after the current step");
    step_time_ = b.mode("step_time", -kInfinity, "time of the current step");
    count_ = b.mode("count", 0.0, "steps taken");
  }

  void declare_iso8608(Builder& b, std::uint64_t seed, const std::string& kind,
                       const Coherence& coherence) {
    static constexpr std::array<const char*, 8> kClasses = {"A", "B", "C", "D", "E", "F", "G", "H"};
    const std::string road_class =
        b.choice("class", {kClasses.begin(), kClasses.end()}, "C", "ISO 8608 roughness class");
    int class_index = 0;
    while (road_class != kClasses[class_index]) ++class_index;
    const double gd0 = 16e-6 * std::pow(4.0, class_index);
    const double speed = b.real("speed", "m/s", 20.0, Bounds::positive(), "vehicle speed V");
    speed_ = speed;
    const double n_min =
        b.real("n_min", "1/m", 0.011, Bounds::positive(), "lowest spatial frequency");
    const double n_max =
        b.real("n_max", "1/m", 2.83, Bounds::positive(), "highest spatial frequency");
    b.require(n_max > n_min, "n_max", "n_max must be above n_min");
    const long long harmonics =
        b.integer("harmonics", 200, Bounds::closed(1, 100000), "number of harmonics");
    const double cutoff = b.real("n00", "1/m", 0.011, Bounds::positive(),
                                 "filtered noise: cut-off spatial frequency n00");
    const double noise_period = b.real("noise_period", "s", 0.01, Bounds::positive(),
                                       "filtered noise: sample time of the white noise");
    if (kind == "filtered_noise") {
      // Eq. 60 with w held over each noise period as unit normals of variance 1/period.
      const double pole = 2.0 * std::numbers::pi * cutoff * speed;
      const double gain = 2.0 * std::numbers::pi * 0.1 * std::sqrt(gd0 * speed / noise_period);
      noise_ = FilteredNoise(seed, pole, gain, noise_period);
      kind_ = Kind::kFilteredNoise;
      if (coherence.on) {
        kind_ = Kind::kCoherentNoise;
        const FilteredNoise partner(coherence.partner_seed, pole, gain, noise_period);
        coherent_noise_ =
            CoherentFilteredNoise(noise_, partner, pole, gain, speed / coherence.spacing);
      }
      return;
    }
    if (kind != "iso8608") return;
    kind_ = Kind::kHarmonic;
    const double dn = (n_max - n_min) / static_cast<double>(harmonics);
    for (long long i = 0; i < harmonics; ++i) {
      const double n = n_min + (static_cast<double>(i) + 0.5) * dn;
      const double amplitude = std::sqrt(2.0 * gd0 * std::pow(n / 0.1, -2.0) * dn);
      const double omega = 2.0 * std::numbers::pi * n * speed;
      const auto index = static_cast<std::uint64_t>(i);
      const double phase = 2.0 * std::numbers::pi * uniform_from(seed, index);
      if (!coherence.on) {
        harmonics_.add(amplitude, omega, phase);
        continue;
      }
      const double partner_phase =
          2.0 * std::numbers::pi * uniform_from(coherence.partner_seed, index);
      harmonics_.add_coherent(amplitude, omega, phase, partner_phase,
                              isotropic_coherence(n, coherence.spacing));
    }
  }

  void declare_obstacle(Builder& b, const std::string& kind) {
    const double height =
        b.real("bump_height", "m", 0.05, Bounds::any(), "bump or plank height (< 0: a pothole)");
    const double length =
        b.real("bump_length", "m", 0.5, Bounds::positive(), "bump or plank length along the road");
    const double position = b.real("bump_position", "m", 10.0, Bounds::non_negative(),
                                   "distance from the start to the obstacle");
    const double edge =
        b.real("edge_length", "m", 0.05, Bounds::positive(), "plank: length of each edge's ramp");
    if (kind != "bump" && kind != "plank") return;
    b.require(kind == "bump" || 2.0 * edge < length, "edge_length",
              "a plank's two edges must be shorter together than the plank");
    const double speed = speed_;  // declared with the ISO 8608 parameters
    kind_ = Kind::kObstacle;
    b.time_events();
    obstacle_ = Obstacle(kind == "bump" ? Obstacle::Shape::kCosineBump : Obstacle::Shape::kPlank,
                         height, delay_ + position / speed, length / speed, edge / speed);
  }

  template <class S>
  RoadPoint point(const Equations<S>& x) const {
    const double t = x.time() - delay_;
    switch (kind_) {
      case Kind::kRandomSteps:
        return step_point(x.time(), x.mode(previous_), x.mode(level_), x.mode(step_time_));
      case Kind::kHarmonic:
        return harmonics_.at(t);
      case Kind::kFilteredNoise:
        return noise_.at(t);
      case Kind::kCoherentNoise:
        return coherent_noise_.at(t);
      case Kind::kObstacle:
        return obstacle_.at(x.time());
    }
    return {};
  }

  RoadPoint step_point(double t, double previous, double level, double step_time) const {
    if (rise_time_ <= 0.0 || t >= step_time + rise_time_) return {level, 0.0};
    const double s = (t - step_time) / rise_time_;
    const double rise = level - previous;
    return {previous + rise * 0.5 * (1.0 - std::cos(std::numbers::pi * s)),
            rise * 0.5 * std::numbers::pi / rise_time_ * std::sin(std::numbers::pi * s)};
  }

  Kind kind_ = Kind::kRandomSteps;
  double delay_ = 0.0;
  double speed_ = 20.0;
  std::uint64_t seed_ = 1;
  double minimum_ = 0.0, maximum_ = 0.0, period_ = 0.0, first_step_ = 0.0, rise_time_ = 0.0;
  HarmonicSum harmonics_;
  FilteredNoise noise_;
  CoherentFilteredNoise coherent_noise_;
  Obstacle obstacle_;
  PortId output_, rate_output_;
  ModeId previous_, level_, step_time_, count_;
};

}  // namespace hpsim

HPSIM_REGISTER_COMPONENT(hpsim::Road, "vehicle.road")
