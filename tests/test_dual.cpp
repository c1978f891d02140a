// Dual numbers: every elementary function's derivative against central differences over a
// range of points, the lanes at the points where a derivative is infinite or undefined,
// and unqualified calls for double and Dual from inside and outside namespace hpsim.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "framework/core/dual.hpp"

namespace plugin_style {

// How a plugin writes its laws: `using namespace hpsim;` in its own namespace, so that the
// C library's ::sqrt(double) is visible beside hpsim's.
using namespace hpsim;
template <class S>
S law_with_using_directive(const S& x, const S& y) {
  return sqrt(x) + exp(-x) + hypot(x, y) + copysign(x, y) + floor(x) + asin(0.5 * tanh(x));
}

// ... or `using std::sqrt;` before the call, the Dual versions being found by
// argument-dependent lookup.
template <class S>
S law_with_using_declarations(const S& x) {
  using std::cosh;
  using std::sqrt;
  return sqrt(x) + cosh(x);
}

}  // namespace plugin_style

namespace hpsim {
namespace {

using D2 = Dual<2>;
constexpr double kInf = std::numeric_limits<double>::infinity();

// x with lane 0 moving it at `rate` and lane 1 not moving it.
D2 moving(double value, double rate = 1.0) {
  D2 x(value);
  x.derivative = {rate, 0.0};
  return x;
}

double central_difference(const std::function<double(double)>& f, double x) {
  const double h = 1e-5 * std::max(std::fabs(x), 1e-3);  // relative: some points are small
  return (f(x + h) - f(x - h)) / (2.0 * h);
}

struct Unary {
  std::string name;
  std::function<D2(const D2&)> dual;
  std::function<double(double)> reference;
  std::vector<double> points;  // inside the domain, away from kinks and jumps
};

std::vector<Unary> unary_functions() {
  const std::vector<double> everywhere = {-2.5, -1.1, -0.4, 0.3, 0.9, 1.7, 3.2};
  const std::vector<double> positive = {1e-3, 0.05, 0.4, 1.0, 2.7, 40.0};
  const std::vector<double> unit = {-0.95, -0.6, -0.1, 0.2, 0.7, 0.97};
  const std::vector<double> off_integers = {-2.5, -0.7, 0.2, 1.5, 3.9};
  return {
      {"sqrt", [](const D2& x) { return sqrt(x); }, [](double x) { return std::sqrt(x); },
       positive},
      {"exp", [](const D2& x) { return exp(x); }, [](double x) { return std::exp(x); }, everywhere},
      {"log", [](const D2& x) { return log(x); }, [](double x) { return std::log(x); }, positive},
      {"sin", [](const D2& x) { return sin(x); }, [](double x) { return std::sin(x); }, everywhere},
      {"cos", [](const D2& x) { return cos(x); }, [](double x) { return std::cos(x); }, everywhere},
      {"tan", [](const D2& x) { return tan(x); }, [](double x) { return std::tan(x); }, unit},
      {"asin", [](const D2& x) { return asin(x); }, [](double x) { return std::asin(x); }, unit},
      {"acos", [](const D2& x) { return acos(x); }, [](double x) { return std::acos(x); }, unit},
      {"atan", [](const D2& x) { return atan(x); }, [](double x) { return std::atan(x); },
       everywhere},
      {"sinh", [](const D2& x) { return sinh(x); }, [](double x) { return std::sinh(x); },
       everywhere},
      {"cosh", [](const D2& x) { return cosh(x); }, [](double x) { return std::cosh(x); },
       everywhere},
      {"tanh", [](const D2& x) { return tanh(x); }, [](double x) { return std::tanh(x); },
       everywhere},
      {"abs", [](const D2& x) { return abs(x); }, [](double x) { return std::fabs(x); },
       everywhere},
      {"floor", [](const D2& x) { return floor(x); }, [](double x) { return std::floor(x); },
       off_integers},
      {"pow 0.5", [](const D2& x) { return pow(x, 0.5); },
       [](double x) { return std::pow(x, 0.5); }, positive},
      {"pow -1.5", [](const D2& x) { return pow(x, -1.5); },
       [](double x) { return std::pow(x, -1.5); }, positive},
      {"pow 3", [](const D2& x) { return pow(x, 3.0); }, [](double x) { return std::pow(x, 3.0); },
       everywhere},
      {"copysign(x, -2)", [](const D2& x) { return copysign(x, -2.0); },
       [](double x) { return std::copysign(x, -2.0); }, everywhere},
  };
}

TEST(Dual, ElementaryFunctionsMatchCentralDifferences) {
  for (const Unary& f : unary_functions()) {
    for (double point : f.points) {
      const D2 result = f.dual(moving(point, 2.0));
      const double expected = 2.0 * central_difference(f.reference, point);
      EXPECT_EQ(result.value, f.reference(point)) << f.name << " at " << point;
      EXPECT_NEAR(result.derivative[0], expected, 1e-6 * (1.0 + std::fabs(expected)))
          << f.name << " at " << point;
      EXPECT_EQ(result.derivative[1], 0.0) << f.name << " at " << point;
    }
  }
}

TEST(Dual, NewFunctionsHaveTheirClosedFormDerivatives) {
  for (double x : {-0.8, -0.3, 0.0, 0.45, 0.9}) {
    EXPECT_DOUBLE_EQ(asin(moving(x)).derivative[0], 1.0 / std::sqrt(1.0 - x * x)) << x;
    EXPECT_DOUBLE_EQ(acos(moving(x)).derivative[0], -1.0 / std::sqrt(1.0 - x * x)) << x;
    EXPECT_DOUBLE_EQ(sinh(moving(x)).derivative[0], std::cosh(x)) << x;
    EXPECT_DOUBLE_EQ(cosh(moving(x)).derivative[0], std::sinh(x)) << x;
    EXPECT_EQ(floor(moving(x + 0.01)).derivative[0], 0.0) << x;
  }
  EXPECT_EQ(copysign(moving(1.5), -1.0).value, -1.5);
  EXPECT_EQ(copysign(moving(1.5), -1.0).derivative[0], -1.0);
  EXPECT_EQ(copysign(moving(-1.5), -1.0).derivative[0], 1.0);
  EXPECT_EQ(copysign(moving(-1.5), 3.0).derivative[0], -1.0);
}

TEST(Dual, HypotAndPowOfTwoDualsMatchCentralDifferences) {
  for (double x : {-3.0, -0.5, 0.2, 1.0, 4.0}) {
    for (double y : {-2.0, -0.1, 0.7, 5.0}) {
      D2 dx(x), dy(y);
      dx.derivative = {1.0, 0.0};
      dy.derivative = {0.0, 1.0};
      const D2 h = hypot(dx, dy);
      EXPECT_DOUBLE_EQ(h.value, std::hypot(x, y));
      EXPECT_NEAR(h.derivative[0],
                  central_difference([y](double t) { return std::hypot(t, y); }, x), 1e-8);
      EXPECT_NEAR(h.derivative[1],
                  central_difference([x](double t) { return std::hypot(x, t); }, y), 1e-8);
      // The mixed overloads are the Dual one with a constant argument.
      EXPECT_EQ(hypot(dx, y).derivative[0], h.derivative[0]);
      EXPECT_EQ(hypot(dx, y).derivative[1], 0.0);
      EXPECT_EQ(hypot(x, dy).derivative[1], h.derivative[1]);
      EXPECT_EQ(hypot(x, dy).derivative[0], 0.0);
      EXPECT_EQ(copysign(dx, dy).derivative[0], std::signbit(x) == std::signbit(y) ? 1.0 : -1.0);
      EXPECT_EQ(copysign(dx, dy).derivative[1], 0.0);
      EXPECT_EQ(copysign(x, dy).value, std::copysign(x, y));
      EXPECT_EQ(copysign(x, dy).derivative[1], 0.0);

      const double base = std::fabs(x);
      D2 b(base);
      b.derivative = {1.0, 0.0};
      const D2 p = pow(b, dy);
      EXPECT_DOUBLE_EQ(p.value, std::pow(base, y));
      const double by_base = central_difference([y](double t) { return std::pow(t, y); }, base);
      const double by_exponent =
          central_difference([base](double t) { return std::pow(base, t); }, y);
      EXPECT_NEAR(p.derivative[0], by_base, 1e-6 * (1.0 + std::fabs(by_base))) << base << " " << y;
      EXPECT_NEAR(p.derivative[1], by_exponent, 1e-6 * (1.0 + std::fabs(by_exponent)))
          << base << " " << y;
    }
  }
}

// At x = 0 (sqrt, pow with an exponent below 1, log) and x = +-1 (asin, acos) the
// derivative is infinite: the lane that moves x gets the one-sided rate +-inf, the lane
// that does not move x gets 0, never 0 * inf = NaN.
TEST(Dual, InfiniteDerivativesLeaveTheLanesThatDoNotMoveAtZero) {
  struct Case {
    std::string name;
    D2 result;
    double moving_lane;
  };
  const std::vector<Case> cases = {
      {"sqrt(0), rising", sqrt(moving(0.0, 1.0)), kInf},
      {"sqrt(0), falling", sqrt(moving(0.0, -1.0)), -kInf},
      {"pow(0, 0.5)", pow(moving(0.0), 0.5), kInf},
      {"pow(0, 0.25), falling", pow(moving(0.0, -2.0), 0.25), -kInf},
      {"log(0)", log(moving(0.0)), kInf},
      {"asin(1)", asin(moving(1.0)), kInf},
      {"acos(-1)", acos(moving(-1.0)), -kInf},
  };
  for (const Case& c : cases) {
    EXPECT_EQ(c.result.derivative[0], c.moving_lane) << c.name;
    EXPECT_EQ(c.result.derivative[1], 0.0) << c.name;
  }
  // pow with the exponent a Dual too: x^e ln x -> 0 at x = 0 for e > 0.
  D2 exponent(0.5);
  exponent.derivative = {0.0, 1.0};
  const D2 p = pow(moving(0.0), exponent);
  EXPECT_EQ(p.value, 0.0);
  EXPECT_EQ(p.derivative[0], kInf);
  EXPECT_EQ(p.derivative[1], 0.0);
}

TEST(Dual, SpeedAtRestHasAFiniteJacobian) {
  // |v| of a planar velocity at rest, as a tyre or friction law writes it: every lane is 0
  // (the central difference, and the smallest subgradient), in either form.
  Dual<3> vx(0.0), vy(0.0);
  vx.derivative = {1.0, 0.0, 0.0};
  vy.derivative = {0.0, 1.0, 0.0};
  const Dual<3> by_sqrt = sqrt(vx * vx + vy * vy);
  const Dual<3> by_hypot = hypot(vx, vy);
  for (int lane = 0; lane < 3; ++lane) {
    EXPECT_EQ(by_sqrt.derivative[lane], 0.0) << lane;
    EXPECT_EQ(by_hypot.derivative[lane], 0.0) << lane;
  }
  EXPECT_EQ(hypot(vx, 0.0).derivative[0], 0.0);
  EXPECT_EQ(hypot(0.0, vy).derivative[1], 0.0);
  // atan2 jumps at the origin: a lane that moves it has no rate (NaN), one that does not 0.
  const Dual<3> angle = atan2(vy, vx);
  EXPECT_TRUE(std::isnan(angle.derivative[0]));
  EXPECT_TRUE(std::isnan(angle.derivative[1]));
  EXPECT_EQ(angle.derivative[2], 0.0);
}

TEST(Dual, UnqualifiedCallsResolveForDoubleAndDual) {
  const double x = 0.8, y = -0.3;
  const double expected = std::sqrt(x) + std::exp(-x) + std::hypot(x, y) + std::copysign(x, y) +
                          std::floor(x) + std::asin(0.5 * std::tanh(x));
  EXPECT_DOUBLE_EQ(plugin_style::law_with_using_directive(x, y), expected);
  EXPECT_DOUBLE_EQ(plugin_style::law_with_using_directive(D2(x), D2(y)).value, expected);
  EXPECT_DOUBLE_EQ(plugin_style::law_with_using_declarations(x), std::sqrt(x) + std::cosh(x));
  const D2 dual = plugin_style::law_with_using_declarations(moving(x));
  EXPECT_DOUBLE_EQ(dual.value, std::sqrt(x) + std::cosh(x));
  EXPECT_DOUBLE_EQ(dual.derivative[0], 0.5 / std::sqrt(x) + std::sinh(x));
  // Inside namespace hpsim the double versions are found for any argument convertible to
  // double.
  EXPECT_DOUBLE_EQ(sqrt(4), 2.0);
  EXPECT_DOUBLE_EQ(pow(2, 3), 8.0);
}

}  // namespace
}  // namespace hpsim
