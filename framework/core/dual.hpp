// Forward-mode dual numbers: the exact local Jacobian of a component's residual.
//
// A component writes its residual once as a template over the scalar type S. hpsim
// evaluates it with S = double for the residual and with S = Dual<N> (value plus N
// directional derivatives) for the Jacobian, so the Jacobian is exact to rounding and
// never drifts from the residual it differentiates.
//
// The functions below are declared in namespace hpsim for both double and Dual so a
// component writes `sqrt(x)` or `tanh(x)` unqualified for any S. The double versions are
// templates with an unused default argument: where the C library's ::sqrt(double) is
// visible too (a plugin namespace with `using namespace hpsim;`), overload resolution
// prefers the non-template and the call is not ambiguous; inside namespace hpsim they hide
// the global ones and are used. `using std::sqrt;` before the call works as well (the Dual
// versions are then found by argument-dependent lookup).
//
// Where a function's derivative is infinite (sqrt and pow with an exponent below 1 at 0,
// asin and acos at +-1, log at 0), a lane whose input derivative is exactly 0 gets 0, not
// 0 * inf = NaN: that lane does not move x, so it does not move f(x) either. The other
// lanes get +-inf, the true one-sided rate, which a Jacobian check reports rather than
// hides. So sqrt(vx * vx + vy * vy) at rest has derivative 0 in every lane.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

namespace hpsim {

template <int N>
struct Dual {
  double value = 0.0;
  std::array<double, N> derivative{};

  constexpr Dual() = default;
  constexpr Dual(double v) : value(v) {}  // NOLINT: implicit from constants is intended.

  Dual& operator+=(const Dual& o) {
    value += o.value;
    for (int i = 0; i < N; ++i) derivative[i] += o.derivative[i];
    return *this;
  }
  Dual& operator-=(const Dual& o) {
    value -= o.value;
    for (int i = 0; i < N; ++i) derivative[i] -= o.derivative[i];
    return *this;
  }
  Dual& operator*=(const Dual& o) {
    for (int i = 0; i < N; ++i) derivative[i] = derivative[i] * o.value + value * o.derivative[i];
    value *= o.value;
    return *this;
  }
  Dual& operator/=(const Dual& o) {
    const double inv = 1.0 / o.value;
    const double quotient = value * inv;
    for (int i = 0; i < N; ++i) derivative[i] = (derivative[i] - quotient * o.derivative[i]) * inv;
    value = quotient;
    return *this;
  }
};

template <class S>
struct IsDual : std::false_type {};
template <int N>
struct IsDual<Dual<N>> : std::true_type {};

inline double value_of(double x) { return x; }
template <int N>
double value_of(const Dual<N>& x) {
  return x.value;
}

// rate * lane, but 0 for a lane that does not move the argument (lane == 0) even where the
// rate is infinite or undefined: see the top of this file.
inline double lane_derivative(double rate, double lane) { return lane == 0.0 ? 0.0 : rate * lane; }

// f(x) with f(x.value) = fx and f'(x.value) = dfx.
template <int N>
Dual<N> chain(const Dual<N>& x, double fx, double dfx) {
  Dual<N> result(fx);
  if (std::isfinite(dfx)) {
    for (int i = 0; i < N; ++i) result.derivative[i] = dfx * x.derivative[i];
  } else {
    for (int i = 0; i < N; ++i) result.derivative[i] = lane_derivative(dfx, x.derivative[i]);
  }
  return result;
}

template <int N>
Dual<N> operator-(const Dual<N>& x) {
  return chain(x, -x.value, -1.0);
}
template <int N>
Dual<N> operator+(Dual<N> a, const Dual<N>& b) {
  return a += b;
}
template <int N>
Dual<N> operator-(Dual<N> a, const Dual<N>& b) {
  return a -= b;
}
template <int N>
Dual<N> operator*(Dual<N> a, const Dual<N>& b) {
  return a *= b;
}
template <int N>
Dual<N> operator/(Dual<N> a, const Dual<N>& b) {
  return a /= b;
}
template <int N>
Dual<N> operator+(Dual<N> a, double b) {
  a.value += b;
  return a;
}
template <int N>
Dual<N> operator+(double a, Dual<N> b) {
  b.value += a;
  return b;
}
template <int N>
Dual<N> operator-(Dual<N> a, double b) {
  a.value -= b;
  return a;
}
template <int N>
Dual<N> operator-(double a, const Dual<N>& b) {
  return chain(b, a - b.value, -1.0);
}
template <int N>
Dual<N> operator*(Dual<N> a, double b) {
  return chain(a, a.value * b, b);
}
template <int N>
Dual<N> operator*(double a, const Dual<N>& b) {
  return chain(b, a * b.value, a);
}
template <int N>
Dual<N> operator/(const Dual<N>& a, double b) {
  return chain(a, a.value / b, 1.0 / b);
}
template <int N>
Dual<N> operator/(double a, const Dual<N>& b) {
  const double q = a / b.value;
  return chain(b, q, -q / b.value);
}

#define HPSIM_DUAL_COMPARISON(op)                        \
  template <int N>                                       \
  bool operator op(const Dual<N>& a, const Dual<N>& b) { \
    return a.value op b.value;                           \
  }                                                      \
  template <int N>                                       \
  bool operator op(const Dual<N>& a, double b) {         \
    return a.value op b;                                 \
  }                                                      \
  template <int N>                                       \
  bool operator op(double a, const Dual<N>& b) {         \
    return a op b.value;                                 \
  }
HPSIM_DUAL_COMPARISON(<)
HPSIM_DUAL_COMPARISON(<=)
HPSIM_DUAL_COMPARISON(>)
HPSIM_DUAL_COMPARISON(>=)
#undef HPSIM_DUAL_COMPARISON

// Elementary functions, for double (templates only so that a visible ::sqrt(double) wins
// over them, see the top of this file) and for Dual.
template <class = void>
double sqrt(double x) {
  return std::sqrt(x);
}
template <class = void>
double exp(double x) {
  return std::exp(x);
}
template <class = void>
double log(double x) {
  return std::log(x);
}
template <class = void>
double sin(double x) {
  return std::sin(x);
}
template <class = void>
double cos(double x) {
  return std::cos(x);
}
template <class = void>
double tan(double x) {
  return std::tan(x);
}
template <class = void>
double asin(double x) {
  return std::asin(x);
}
template <class = void>
double acos(double x) {
  return std::acos(x);
}
template <class = void>
double atan(double x) {
  return std::atan(x);
}
template <class = void>
double sinh(double x) {
  return std::sinh(x);
}
template <class = void>
double cosh(double x) {
  return std::cosh(x);
}
template <class = void>
double tanh(double x) {
  return std::tanh(x);
}
template <class = void>
double abs(double x) {
  return std::fabs(x);
}
template <class = void>
double floor(double x) {
  return std::floor(x);
}
template <class = void>
double pow(double x, double e) {
  return std::pow(x, e);
}
template <class = void>
double atan2(double y, double x) {
  return std::atan2(y, x);
}
template <class = void>
double hypot(double x, double y) {
  return std::hypot(x, y);
}
template <class = void>
double copysign(double magnitude, double sign) {
  return std::copysign(magnitude, sign);
}

template <int N>
Dual<N> sqrt(const Dual<N>& x) {
  const double r = std::sqrt(x.value);
  return chain(x, r, 0.5 / r);
}
template <int N>
Dual<N> exp(const Dual<N>& x) {
  const double e = std::exp(x.value);
  return chain(x, e, e);
}
template <int N>
Dual<N> log(const Dual<N>& x) {
  return chain(x, std::log(x.value), 1.0 / x.value);
}
template <int N>
Dual<N> sin(const Dual<N>& x) {
  return chain(x, std::sin(x.value), std::cos(x.value));
}
template <int N>
Dual<N> cos(const Dual<N>& x) {
  return chain(x, std::cos(x.value), -std::sin(x.value));
}
template <int N>
Dual<N> tan(const Dual<N>& x) {
  const double t = std::tan(x.value);
  return chain(x, t, 1.0 + t * t);
}
template <int N>
Dual<N> tanh(const Dual<N>& x) {
  const double t = std::tanh(x.value);
  return chain(x, t, 1.0 - t * t);
}
template <int N>
Dual<N> atan(const Dual<N>& x) {
  return chain(x, std::atan(x.value), 1.0 / (1.0 + x.value * x.value));
}
template <int N>
Dual<N> abs(const Dual<N>& x) {
  return x.value < 0.0 ? -x : x;
}
template <int N>
Dual<N> pow(const Dual<N>& x, double e) {
  const double p = std::pow(x.value, e);
  // e x^(e-1) as e p / x, one pow instead of two, but where x = 0 (or x^e under/overflowed)
  // that quotient is not the limit: there the second pow.
  const double dp = e == 0.0                             ? 0.0
                    : x.value != 0.0 && std::isnormal(p) ? e * p / x.value
                                                         : e * std::pow(x.value, e - 1.0);
  return chain(x, p, dp);
}
// d(x^e) = e x^(e-1) dx + x^e ln(x) de, each term by lane_derivative so that x = 0 (where
// x^e ln x -> 0 for e > 0) leaves the lanes that move neither x nor e at 0.
template <int N>
Dual<N> pow(const Dual<N>& x, const Dual<N>& e) {
  const double p = std::pow(x.value, e.value);
  const double by_base = e.value == 0.0 ? 0.0
                         : x.value != 0.0 && std::isnormal(p)
                             ? e.value * p / x.value
                             : e.value * std::pow(x.value, e.value - 1.0);
  const double by_exponent = p == 0.0 ? 0.0 : p * std::log(x.value);
  Dual<N> result(p);
  for (int i = 0; i < N; ++i) {
    result.derivative[i] =
        lane_derivative(by_base, x.derivative[i]) + lane_derivative(by_exponent, e.derivative[i]);
  }
  return result;
}
// At the origin the angle jumps: a lane that moves y or x gets NaN, one that moves neither 0.
template <int N>
Dual<N> atan2(const Dual<N>& y, const Dual<N>& x) {
  const double r2 = x.value * x.value + y.value * y.value;
  Dual<N> result(std::atan2(y.value, x.value));
  for (int i = 0; i < N; ++i) {
    const bool still = y.derivative[i] == 0.0 && x.derivative[i] == 0.0;
    result.derivative[i] =
        still ? 0.0 : (x.value * y.derivative[i] - y.value * x.derivative[i]) / r2;
  }
  return result;
}

template <int N>
Dual<N> asin(const Dual<N>& x) {
  return chain(x, std::asin(x.value), 1.0 / std::sqrt(1.0 - x.value * x.value));
}
template <int N>
Dual<N> acos(const Dual<N>& x) {
  return chain(x, std::acos(x.value), -1.0 / std::sqrt(1.0 - x.value * x.value));
}
template <int N>
Dual<N> sinh(const Dual<N>& x) {
  return chain(x, std::sinh(x.value), std::cosh(x.value));
}
template <int N>
Dual<N> cosh(const Dual<N>& x) {
  return chain(x, std::cosh(x.value), std::sinh(x.value));
}
// Piecewise constant: derivative 0 (the jumps at integers are not differentiated).
template <int N>
Dual<N> floor(const Dual<N>& x) {
  return Dual<N>(std::floor(x.value));
}
// sqrt(x^2 + y^2) without overflow. At the origin, where it has no derivative, every lane
// gets 0: the central difference there, and what sqrt(x * x + y * y) gives.
template <int N>
Dual<N> hypot(const Dual<N>& x, const Dual<N>& y) {
  const double h = std::hypot(x.value, y.value);
  Dual<N> result(h);
  if (h == 0.0) return result;
  const double dx = x.value / h, dy = y.value / h;
  for (int i = 0; i < N; ++i) result.derivative[i] = dx * x.derivative[i] + dy * y.derivative[i];
  return result;
}
template <int N>
Dual<N> hypot(const Dual<N>& x, double y) {
  return hypot(x, Dual<N>(y));
}
template <int N>
Dual<N> hypot(double x, const Dual<N>& y) {
  return hypot(Dual<N>(x), y);
}
// |magnitude| with the sign of `sign`: the magnitude's derivative, negated where the sign
// is flipped; the sign contributes nothing (its effect is a jump, at sign = 0).
template <int N>
Dual<N> copysign(const Dual<N>& magnitude, double sign) {
  const double value = std::copysign(magnitude.value, sign);
  const bool flipped = std::signbit(value) != std::signbit(magnitude.value);
  return chain(magnitude, value, flipped ? -1.0 : 1.0);
}
template <int N>
Dual<N> copysign(const Dual<N>& magnitude, const Dual<N>& sign) {
  return copysign(magnitude, sign.value);
}
template <int N>
Dual<N> copysign(double magnitude, const Dual<N>& sign) {
  return Dual<N>(std::copysign(magnitude, sign.value));
}

// min/max pick a branch by value; the derivative is that branch's.
template <class S>
S min_of(const S& a, const S& b) {
  return b < a ? b : a;
}
template <class S>
S max_of(const S& a, const S& b) {
  return a < b ? b : a;
}

}  // namespace hpsim
