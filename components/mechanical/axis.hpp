// The two mechanical axes: the same lumped elements (inertia, spring, damper, ground,
// effort source) on a translational or a rotational axis, with their own names and units.
#pragma once

#include "framework/core/domain.hpp"

namespace hpsim {

struct TranslationalAxis {
  static constexpr Domain kDomain = Domain::kTranslational;
  static constexpr bool kHasGravity = true;
  static constexpr const char* kInertia = "mass";
  static constexpr const char* kInertiaUnit = "kg";
  static constexpr const char* kPosition = "x";
  static constexpr const char* kPositionUnit = "m";
  static constexpr const char* kVelocity = "v";
  static constexpr const char* kVelocityUnit = "m/s";
  static constexpr const char* kAcceleration = "a";
  static constexpr const char* kAccelerationUnit = "m/s^2";
  static constexpr const char* kStiffnessUnit = "N/m";
  static constexpr const char* kDampingUnit = "N*s/m";
  static constexpr const char* kEffort = "force";
  static constexpr const char* kEffortUnit = "N";
  static constexpr const char* kDeflection = "s";
  static constexpr double kPositionNominal = 0.1;
  static constexpr double kEffortNominal = 1e3;
};

struct RotationalAxis {
  static constexpr Domain kDomain = Domain::kRotational;
  static constexpr bool kHasGravity = false;
  static constexpr const char* kInertia = "inertia";
  static constexpr const char* kInertiaUnit = "kg*m^2";
  static constexpr const char* kPosition = "phi";
  static constexpr const char* kPositionUnit = "rad";
  static constexpr const char* kVelocity = "w";
  static constexpr const char* kVelocityUnit = "rad/s";
  static constexpr const char* kAcceleration = "alpha";
  static constexpr const char* kAccelerationUnit = "rad/s^2";
  static constexpr const char* kStiffnessUnit = "N*m/rad";
  static constexpr const char* kDampingUnit = "N*m*s/rad";
  static constexpr const char* kEffort = "torque";
  static constexpr const char* kEffortUnit = "N*m";
  static constexpr const char* kDeflection = "angle";
  static constexpr double kPositionNominal = 1.0;
  static constexpr double kEffortNominal = 1e2;
};

}  // namespace hpsim
