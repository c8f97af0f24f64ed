#pragma once
/// @file jet.hpp
/// Second-order forward-mode automatic differentiation: a Jet<N> carries a value, its gradient and its
/// Hessian with respect to N seed variables. Used to take exact first and second derivatives of the
/// templated model (kinematics.hpp, body_poses.hpp) for the refinement's Lagrangian Hessian. The
/// Hessian is symmetric and only its upper triangle is kept, packed row by row (hess(i, k), k >= i:
/// half the arithmetic of the full matrix). Plain value type, no global state.

#include <Eigen/Core>
#include <cmath>

namespace g2t::refine::detail {

template <int N> struct Jet {
  double v;
  double g[N];
  static constexpr int kPacked = N * (N + 1) / 2;
  double H[kPacked];  ///< upper triangle, row by row: (0,0), (0,1), ..., (0,N-1), (1,1), ...
  /// Second derivative d2 / (d x_i d x_k), i <= k.
  double hess(int i, int k) const { return H[i * N - i * (i - 1) / 2 + (k - i)]; }

  Jet() : Jet(0.0) {}
  Jet(double value) : v(value) {  // NOLINT: constants mix freely with jets
    for (int i = 0; i < N; ++i) g[i] = 0.0;
    for (int q = 0; q < kPacked; ++q) H[q] = 0.0;
  }
  struct Uninit {};
  /// Gradient and Hessian left unset: for operations that write every entry.
  Jet(double value, Uninit) : v(value) {}
  static Jet variable(double value, int i) {
    Jet j(value);
    j.g[i] = 1.0;
    return j;
  }
};

/// a, a jet in variables 1..N, as a jet in variables 0..N (nothing on variable 0).
template <int N> Jet<N + 1> liftFrom1(const Jet<N>& a) {
  Jet<N + 1> r(a.v);
  for (int i = 0; i < N; ++i) r.g[i + 1] = a.g[i];
  for (int i = 0, q = 0; i < N; ++i)
    for (int k = i; k < N; ++k, ++q) r.H[(i + 1) * (N + 1) - (i + 1) * i / 2 + (k - i)] = a.H[q];
  return r;
}

/// f(a) with f' = d1, f'' = d2 at a.v.
template <int N> Jet<N> chain(const Jet<N>& a, double value, double d1, double d2) {
  Jet<N> r(value, typename Jet<N>::Uninit{});
  for (int i = 0; i < N; ++i) r.g[i] = d1 * a.g[i];
  for (int i = 0, q = 0; i < N; ++i)
    for (int k = i; k < N; ++k, ++q) r.H[q] = d1 * a.H[q] + d2 * a.g[i] * a.g[k];
  return r;
}

template <int N> Jet<N> operator+(const Jet<N>& a, const Jet<N>& b) {
  Jet<N> r(a.v + b.v, typename Jet<N>::Uninit{});
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] + b.g[i];
  for (int q = 0; q < Jet<N>::kPacked; ++q) r.H[q] = a.H[q] + b.H[q];
  return r;
}
template <int N> Jet<N> operator-(const Jet<N>& a, const Jet<N>& b) {
  Jet<N> r(a.v - b.v, typename Jet<N>::Uninit{});
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] - b.g[i];
  for (int q = 0; q < Jet<N>::kPacked; ++q) r.H[q] = a.H[q] - b.H[q];
  return r;
}
template <int N> Jet<N> operator*(const Jet<N>& a, const Jet<N>& b) {
  Jet<N> r(a.v * b.v, typename Jet<N>::Uninit{});
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] * b.v + a.v * b.g[i];
  for (int i = 0, q = 0; i < N; ++i)
    for (int k = i; k < N; ++k, ++q) r.H[q] = a.H[q] * b.v + a.v * b.H[q] + a.g[i] * b.g[k] + b.g[i] * a.g[k];
  return r;
}
// Linear operations directly (chain() with f'' = 0 would spend the products of the gradients on zero).
template <int N> Jet<N> operator*(double s, const Jet<N>& a) {
  Jet<N> r(s * a.v, typename Jet<N>::Uninit{});
  for (int i = 0; i < N; ++i) r.g[i] = s * a.g[i];
  for (int q = 0; q < Jet<N>::kPacked; ++q) r.H[q] = s * a.H[q];
  return r;
}
template <int N> Jet<N> operator*(const Jet<N>& a, double s) { return s * a; }
/// r = r + s a in place (the same operations as the expression, without the temporaries).
template <int N> void addScaled(Jet<N>& r, double s, const Jet<N>& a) {
  r.v += s * a.v;
  for (int i = 0; i < N; ++i) r.g[i] += s * a.g[i];
  for (int q = 0; q < Jet<N>::kPacked; ++q) r.H[q] += s * a.H[q];
}
template <int N> Jet<N> operator-(const Jet<N>& a) { return -1.0 * a; }
template <int N> Jet<N> operator+(const Jet<N>& a, double s) {
  Jet<N> r = a;
  r.v += s;
  return r;
}
template <int N> Jet<N> operator+(double s, const Jet<N>& a) { return a + s; }
template <int N> Jet<N> operator-(const Jet<N>& a, double s) { return a + (-s); }
template <int N> Jet<N> operator-(double s, const Jet<N>& a) { return (-a) + s; }
template <int N> Jet<N> operator/(const Jet<N>& a, double s) { return (1.0 / s) * a; }
template <int N> Jet<N> inverse(const Jet<N>& a) {
  const double i = 1.0 / a.v;
  return chain(a, i, -i * i, 2.0 * i * i * i);
}
template <int N> Jet<N> operator/(const Jet<N>& a, const Jet<N>& b) { return a * inverse(b); }
template <int N> Jet<N> operator/(double s, const Jet<N>& a) { return s * inverse(a); }
template <int N> Jet<N>& operator+=(Jet<N>& a, const Jet<N>& b) { return a = a + b; }
template <int N> Jet<N>& operator-=(Jet<N>& a, const Jet<N>& b) { return a = a - b; }
template <int N> Jet<N>& operator*=(Jet<N>& a, const Jet<N>& b) { return a = a * b; }
template <int N> Jet<N>& operator/=(Jet<N>& a, const Jet<N>& b) { return a = a / b; }

template <int N> Jet<N> sin(const Jet<N>& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return chain(a, s, c, -s);
}
template <int N> Jet<N> cos(const Jet<N>& a) {
  const double s = std::sin(a.v), c = std::cos(a.v);
  return chain(a, c, -s, -c);
}
template <int N> Jet<N> tan(const Jet<N>& a) {
  const double t = std::tan(a.v), d1 = 1.0 + t * t;
  return chain(a, t, d1, 2.0 * t * d1);
}
template <int N> Jet<N> sqrt(const Jet<N>& a) {
  const double s = std::sqrt(a.v);
  return chain(a, s, 0.5 / s, -0.25 / (s * a.v));
}

}  // namespace g2t::refine::detail

namespace Eigen {
/// Lets Eigen's fixed-size matrices (model::Pose, model::State) hold jets.
template <int N> struct NumTraits<g2t::refine::detail::Jet<N>> : NumTraits<double> {
  using Real = g2t::refine::detail::Jet<N>;
  using NonInteger = g2t::refine::detail::Jet<N>;
  using Nested = g2t::refine::detail::Jet<N>;
  using Literal = g2t::refine::detail::Jet<N>;
  enum { IsComplex = 0, IsInteger = 0, IsSigned = 1, RequireInitialization = 1, ReadCost = 1, AddCost = 3, MulCost = 3 };
};
}  // namespace Eigen
