// Second-order forward-mode AD scalar with fixed size: value, gradient and
// packed lower triangle of the Hessian with respect to N inputs. One pass of
// a function f: R^N -> R^M evaluated on this type yields f, its Jacobian and
// the M Hessians, with no heap allocation and half the work of nested
// first-order AD (symmetry). Private to planner/src (used by nlp.cpp only).
//
// Rules (f' and f'' of a unary function, products):
//   (ab)'   = a b' + b a'
//   (ab)''  = a b'' + b a'' + a' b'^T + b' a'^T
//   f(a)''  = f'(a) a'' + f''(a) a' a'^T
#pragma once

#include <Eigen/Core>

#include <array>
#include <cmath>

namespace pronk::planner::hd {

template <int N>
struct HyperDual {
  static constexpr int kN = N;
  static constexpr int kH = N * (N + 1) / 2;
  double v;
  std::array<double, N> g;
  std::array<double, kH> H;

  HyperDual() : v(0.0), g{}, H{} {}
  HyperDual(double c) : v(c), g{}, H{} {}  // NOLINT: implicit constant, as for double
  /// Uninitialised, for results whose every entry is written next (zeroing them was 16 % of
  /// the derivative pass's instructions, callgrind).
  struct NoInit {};
  explicit HyperDual(NoInit) {}
  /// The independent variable number i with value x.
  static HyperDual variable(double x, int i) {
    HyperDual r(x);
    r.g[i] = 1.0;
    return r;
  }
  static constexpr int hindex(int i, int j) { return i * (i + 1) / 2 + j; }  // j <= i

  HyperDual& operator+=(const HyperDual& b) {
    v += b.v;
    for (int i = 0; i < N; ++i) g[i] += b.g[i];
    for (int k = 0; k < kH; ++k) H[k] += b.H[k];
    return *this;
  }
  HyperDual& operator-=(const HyperDual& b) {
    v -= b.v;
    for (int i = 0; i < N; ++i) g[i] -= b.g[i];
    for (int k = 0; k < kH; ++k) H[k] -= b.H[k];
    return *this;
  }
  HyperDual& operator+=(double c) {
    v += c;
    return *this;
  }
  HyperDual& operator-=(double c) {
    v -= c;
    return *this;
  }
  HyperDual& operator*=(double c) {
    v *= c;
    for (int i = 0; i < N; ++i) g[i] *= c;
    for (int k = 0; k < kH; ++k) H[k] *= c;
    return *this;
  }
  HyperDual& operator/=(double c) { return *this *= (1.0 / c); }
  HyperDual& operator*=(const HyperDual& b);
  HyperDual& operator/=(const HyperDual& b);
};

/// r = f(a) given f(a), f'(a), f''(a).
template <int N>
HyperDual<N> chain(const HyperDual<N>& a, double f0, double f1, double f2) {
  HyperDual<N> r{typename HyperDual<N>::NoInit{}};
  r.v = f0;
  for (int i = 0; i < N; ++i) r.g[i] = f1 * a.g[i];
  int k = 0;
  for (int i = 0; i < N; ++i) {
    const double gi = f2 * a.g[i];
    for (int j = 0; j <= i; ++j, ++k) r.H[k] = f1 * a.H[k] + gi * a.g[j];
  }
  return r;
}

template <int N>
HyperDual<N> operator*(const HyperDual<N>& a, const HyperDual<N>& b) {
  HyperDual<N> r{typename HyperDual<N>::NoInit{}};
  r.v = a.v * b.v;
  for (int i = 0; i < N; ++i) r.g[i] = a.v * b.g[i] + b.v * a.g[i];
  int k = 0;
  for (int i = 0; i < N; ++i) {
    const double ai = a.g[i], bi = b.g[i];
    for (int j = 0; j <= i; ++j, ++k) {
      r.H[k] = a.v * b.H[k] + b.v * a.H[k] + ai * b.g[j] + bi * a.g[j];
    }
  }
  return r;
}
template <int N>
HyperDual<N> inverse(const HyperDual<N>& b) {
  const double i1 = 1.0 / b.v;
  return chain(b, i1, -i1 * i1, 2.0 * i1 * i1 * i1);
}
template <int N>
HyperDual<N> operator/(const HyperDual<N>& a, const HyperDual<N>& b) {
  return a * inverse(b);
}
template <int N>
HyperDual<N>& HyperDual<N>::operator*=(const HyperDual<N>& b) {
  return *this = *this * b;
}
template <int N>
HyperDual<N>& HyperDual<N>::operator/=(const HyperDual<N>& b) {
  return *this = *this / b;
}

template <int N>
HyperDual<N> operator+(HyperDual<N> a, const HyperDual<N>& b) {
  return a += b;
}
template <int N>
HyperDual<N> operator-(HyperDual<N> a, const HyperDual<N>& b) {
  return a -= b;
}
template <int N>
HyperDual<N> operator-(HyperDual<N> a) {
  return a *= -1.0;
}
template <int N>
HyperDual<N> operator+(const HyperDual<N>& a) {
  return a;
}
template <int N>
HyperDual<N> operator+(HyperDual<N> a, double c) {
  return a += c;
}
template <int N>
HyperDual<N> operator+(double c, HyperDual<N> a) {
  return a += c;
}
template <int N>
HyperDual<N> operator-(HyperDual<N> a, double c) {
  return a -= c;
}
template <int N>
HyperDual<N> operator-(double c, HyperDual<N> a) {
  a *= -1.0;
  return a += c;
}
template <int N>
HyperDual<N> operator*(HyperDual<N> a, double c) {
  return a *= c;
}
template <int N>
HyperDual<N> operator*(double c, HyperDual<N> a) {
  return a *= c;
}
template <int N>
HyperDual<N> operator/(HyperDual<N> a, double c) {
  return a *= (1.0 / c);
}
template <int N>
HyperDual<N> operator/(double c, const HyperDual<N>& b) {
  return inverse(b) *= c;
}

template <int N>
bool operator<(const HyperDual<N>& a, const HyperDual<N>& b) {
  return a.v < b.v;
}
template <int N>
bool operator>(const HyperDual<N>& a, const HyperDual<N>& b) {
  return a.v > b.v;
}
template <int N>
bool operator==(const HyperDual<N>& a, const HyperDual<N>& b) {
  return a.v == b.v;
}
template <int N>
bool operator!=(const HyperDual<N>& a, const HyperDual<N>& b) {
  return a.v != b.v;
}

template <int N>
HyperDual<N> sin(const HyperDual<N>& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return chain(a, s, c, -s);
}
template <int N>
HyperDual<N> cos(const HyperDual<N>& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return chain(a, c, -s, -c);
}
template <int N>
HyperDual<N> sqrt(const HyperDual<N>& a) {
  const double r = std::sqrt(a.v);
  return chain(a, r, 0.5 / r, -0.25 / (r * a.v));
}
template <int N>
HyperDual<N> abs(const HyperDual<N>& a) {
  return a.v < 0.0 ? -a : a;
}

/// atan2(y, x) with partials fy = x/r2, fx = -y/r2 and second partials
/// fyy = -2xy/r2^2, fxx = 2xy/r2^2, fxy = (y^2 - x^2)/r2^2.
template <int N>
HyperDual<N> atan2(const HyperDual<N>& y, const HyperDual<N>& x) {
  const double r2 = x.v * x.v + y.v * y.v;
  const double fy = x.v / r2, fx = -y.v / r2;
  const double r4 = r2 * r2;
  const double fyy = -2.0 * x.v * y.v / r4, fxx = -fyy, fxy = (y.v * y.v - x.v * x.v) / r4;
  HyperDual<N> r{typename HyperDual<N>::NoInit{}};
  r.v = std::atan2(y.v, x.v);
  for (int i = 0; i < N; ++i) r.g[i] = fy * y.g[i] + fx * x.g[i];
  int k = 0;
  for (int i = 0; i < N; ++i) {
    const double yi = y.g[i], xi = x.g[i];
    for (int j = 0; j <= i; ++j, ++k) {
      r.H[k] = fy * y.H[k] + fx * x.H[k] + fyy * yi * y.g[j] + fxx * xi * x.g[j] +
               fxy * (yi * x.g[j] + xi * y.g[j]);
    }
  }
  return r;
}

}  // namespace pronk::planner::hd

namespace Eigen {
template <int N>
struct NumTraits<pronk::planner::hd::HyperDual<N>> : NumTraits<double> {
  using Real = pronk::planner::hd::HyperDual<N>;
  using NonInteger = Real;
  using Nested = Real;
  using Literal = double;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 3,
    MulCost = 3,
  };
};
}  // namespace Eigen
