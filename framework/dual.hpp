// Forward-mode dual numbers: the exact local Jacobian of a component's residual.
//
// A component writes its residual once as a template over the scalar type S. hpsim
// evaluates it with S = double for the residual and with S = Dual<N> (value plus N
// directional derivatives) for the Jacobian, so the Jacobian is exact to rounding and
// never drifts from the residual it differentiates.
//
// The functions below are declared in namespace hpsim for both double and Dual so a
// component writes `sqrt(x)` or `tanh(x)` unqualified for any S.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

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

// f(x) with f(x.value) = fx and f'(x.value) = dfx.
template <int N>
Dual<N> chain(const Dual<N>& x, double fx, double dfx) {
  Dual<N> result(fx);
  for (int i = 0; i < N; ++i) result.derivative[i] = dfx * x.derivative[i];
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

// Elementary functions, for double and for Dual.
inline double sqrt(double x) { return std::sqrt(x); }
inline double exp(double x) { return std::exp(x); }
inline double log(double x) { return std::log(x); }
inline double sin(double x) { return std::sin(x); }
inline double cos(double x) { return std::cos(x); }
inline double tan(double x) { return std::tan(x); }
inline double tanh(double x) { return std::tanh(x); }
inline double atan(double x) { return std::atan(x); }
inline double abs(double x) { return std::fabs(x); }
inline double pow(double x, double e) { return std::pow(x, e); }
inline double atan2(double y, double x) { return std::atan2(y, x); }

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
  const double dp = e == 0.0 ? 0.0 : e * std::pow(x.value, e - 1.0);
  return chain(x, p, dp);
}
template <int N>
Dual<N> pow(const Dual<N>& x, const Dual<N>& e) {
  return exp(e * log(x));
}
template <int N>
Dual<N> atan2(const Dual<N>& y, const Dual<N>& x) {
  const double r2 = x.value * x.value + y.value * y.value;
  Dual<N> result(std::atan2(y.value, x.value));
  for (int i = 0; i < N; ++i)
    result.derivative[i] = (x.value * y.derivative[i] - y.value * x.derivative[i]) / r2;
  return result;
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
