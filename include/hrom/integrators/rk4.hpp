#pragma once
/// \file
/// Classical fourth-order Runge-Kutta, fixed step, generic over any dynamics.
#include <Eigen/Core>

namespace hrom {

/// One RK4 step of x_dot = f(x, t): advances x from t to t + h in place.
/// `f` is callable as `f(const Vec& x, double t, Vec& xdot)`: the state first and the
/// output last, as the dynamics of the model (`dynamics(model, x, u_L, T, xdot)`) and
/// of a collocation problem (`f(x, u, t, xdot)`) take them. Vec is any Eigen vector
/// type; with fixed sizes the step allocates nothing. Local error O(h^5), global error
/// O(h^4).
template <class F, class Vec>
void rk4_step(F&& f, double t, double h, Vec& x) {
  Vec k1, k2, k3, k4, xs;
  if constexpr (Vec::SizeAtCompileTime == Eigen::Dynamic) {
    k1.resize(x.size()); k2.resize(x.size()); k3.resize(x.size()); k4.resize(x.size());
  }
  f(x, t, k1);
  xs = x + (0.5 * h) * k1;
  f(xs, t + 0.5 * h, k2);
  xs = x + (0.5 * h) * k2;
  f(xs, t + 0.5 * h, k3);
  xs = x + h * k3;
  f(xs, t + h, k4);
  x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// Integrate x_dot = f(x, t) from t0 for n steps of size h; returns the final time.
template <class F, class Vec>
double rk4_integrate(F&& f, double t0, double h, long n, Vec& x) {
  double t = t0;
  for (long k = 0; k < n; ++k) {
    rk4_step(f, t, h, x);
    t = t0 + static_cast<double>(k + 1) * h;  // no drift from summing h
  }
  return t;
}

}  // namespace hrom
