#pragma once
/// \file
/// Rollouts of a collocation dynamics functor f(x, u, t, xdot) under an open-loop or
/// state-feedback control, by the RK4 of integrators/rk4.hpp.
#include <stdexcept>

#include "hrom/integrators/rk4.hpp"

namespace hrom::collocation {

/// x(t0 + duration) of x_dot = f(x, u, t) with u = policy(t, x), from x(t0) = x0, in
/// `steps` RK4 steps; the policy is asked at each of RK4's stages. f is a problem's
/// dynamics (f(x, u, t, xdot) with Eigen vectors, as make_problem takes it), X the state's
/// vector type (nx), and policy(double t, const X& x) returns the control (nu) f takes.
/// Throws std::invalid_argument unless steps >= 1 and duration >= 0.
template <class F, class X, class Policy>
X simulate(const F& f, const X& x0, Policy&& policy, double t0, double duration, long steps) {
  if (steps < 1 || !(duration >= 0.0))
    throw std::invalid_argument("collocation::simulate: need steps >= 1 and duration >= 0");
  X x = x0;
  auto rhs = [&](const X& xs, double t, X& xdot) { f(xs, policy(t, xs), t, xdot); };
  rk4_integrate(rhs, t0, duration / static_cast<double>(steps), steps, x);
  return x;
}

}  // namespace hrom::collocation
