#pragma once
/// \file
/// Classical fourth-order Runge-Kutta, fixed step, generic over any dynamics.
#include <Eigen/Core>

namespace hrom {

/// One RK4 step of x_dot = f(t, x): advances x from t to t + h in place.
/// `f` is callable as `f(double t, const Vec& x, Vec& xdot)`. Vec is any Eigen
/// vector type; with fixed sizes the step allocates nothing. Local error O(h^5),
/// global error O(h^4).
template <class F, class Vec>
void rk4_step(F&& f, double t, double h, Vec& x) {
  Vec k1, k2, k3, k4, xs;
  if constexpr (Vec::SizeAtCompileTime == Eigen::Dynamic) {
    k1.resize(x.size()); k2.resize(x.size()); k3.resize(x.size()); k4.resize(x.size());
  }
  f(t, x, k1);
  xs = x + (0.5 * h) * k1;
  f(t + 0.5 * h, xs, k2);
  xs = x + (0.5 * h) * k2;
  f(t + 0.5 * h, xs, k3);
  xs = x + h * k3;
  f(t + h, xs, k4);
  x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

/// Integrate from t0 for n steps of size h; returns the final time.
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
