#pragma once
/// @file integrate.hpp
/// Fixed-step classical Runge-Kutta (RK4) for the extended state, independent of any solver's
/// discretisation. Used to verify primitives and to test the model's mathematics.
///
/// The control u is given as a function of time t (s, equivalently truck travel in m); it is evaluated at
/// the RK4 stages t, t + h/2, t + h.

#include <cmath>
#include <algorithm>

#include "g2t/model/kinematics.hpp"

namespace g2t::model {

/// One RK4 step of size h from (t, x) for speed v and control u(t).
template <typename ControlFn>
State<double> rk4Step(const Geometry& g, const State<double>& x, double t, double h, double v, const ControlFn& u) {
  const double um = u(t + 0.5 * h);
  const State<double> k1 = stateRate<double>(g, x, u(t), v);
  const State<double> k2 = stateRate<double>(g, x + 0.5 * h * k1, um, v);
  const State<double> k3 = stateRate<double>(g, x + 0.5 * h * k2, um, v);
  const State<double> k4 = stateRate<double>(g, x + h * k3, u(t + h), v);
  return x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// Integrates from x0 over [0, T] with at least `min_steps` equal steps and steps no longer than `max_step`.
/// `observer(t, x)` is called at every step end (optional).
template <typename ControlFn, typename Observer>
State<double> integrate(const Geometry& g, const State<double>& x0, double T, double v, const ControlFn& u,
                        double max_step, int min_steps, const Observer& observer) {
  const int n = std::max(min_steps, static_cast<int>(std::ceil(T / max_step)));
  const double h = T / n;
  State<double> x = x0;
  for (int i = 0; i < n; ++i) {
    x = rk4Step(g, x, i * h, h, v, u);
    observer((i + 1) * h, x);
  }
  return x;
}

template <typename ControlFn>
State<double> integrate(const Geometry& g, const State<double>& x0, double T, double v, const ControlFn& u,
                        double max_step = 1e-3, int min_steps = 1) {
  return integrate(g, x0, T, v, u, max_step, min_steps, [](double, const State<double>&) {});
}

}  // namespace g2t::model
