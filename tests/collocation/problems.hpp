#pragma once
/// Test problems with known answers, shared by the collocation tests.
#include <cmath>

#include "hrom/collocation/collocation.hpp"
#include "hrom/collocation/examples/cart_pole.hpp"

namespace hrom::collocation::test {

/// Double integrator: x = (position, velocity), u = force on a unit mass.
struct DoubleIntegrator {
  template <class S>
  void operator()(const Eigen::Matrix<S, 2, 1>& x, const Eigen::Matrix<S, 1, 1>& u, const S&,
                  Eigen::Matrix<S, 2, 1>& xdot) const {
    xdot(0) = x(1);
    xdot(1) = u(0);
  }
};

/// L = u^2.
struct ControlEffort {
  template <class X, class U, class S>
  S operator()(const X&, const U& u, const S&) const {
    return S(u.squaredNorm());
  }
};

/// phi = t_f (minimum time).
struct FinalTime {
  template <class X, class S>
  S operator()(const X&, const S& tf) const { return tf; }
};

using hrom::collocation::examples::CartPole;

/// Block move: 0 -> 1 rest to rest in 1 s, min Simpson-integral of u^2.
inline auto block_move_problem(int N) {
  auto p = make_problem<2, 1>(DoubleIntegrator{}, N).with_running_cost(ControlEffort{},
                                                                        CostQuadrature::simpson);
  p.set_final_time(1.0);
  p.set_initial_state(Eigen::Vector2d(0.0, 0.0));
  p.set_final_state(Eigen::Vector2d(1.0, 0.0));
  return p;
}

/// Minimum-time double integrator, |u| <= 1, rest to rest over distance 1 (t_f = 2).
inline auto min_time_problem(int N) {
  auto p = make_problem<2, 1>(DoubleIntegrator{}, N).with_terminal_cost(FinalTime{});
  p.set_final_time_bounds(0.5, 10.0);
  p.set_control_bounds(Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0));
  p.set_initial_state(Eigen::Vector2d(0.0, 0.0));
  p.set_final_state(Eigen::Vector2d(1.0, 0.0));
  return p;
}

/// Kelly's cart-pole swing-up: T = 2 s, (0,0) -> (1, pi) at rest, |u| <= 20, |x| <= 2.
inline auto cart_pole_problem(int N) {
  auto p = make_problem<4, 1>(CartPole{}, N).with_running_cost(ControlEffort{},
                                                                CostQuadrature::simpson);
  p.set_final_time(2.0);
  const double inf = kInfinity;
  p.set_state_bounds(Eigen::Vector4d(-2.0, -inf, -inf, -inf), Eigen::Vector4d(2.0, inf, inf, inf));
  p.set_control_bounds(Eigen::VectorXd::Constant(1, -20.0), Eigen::VectorXd::Constant(1, 20.0));
  p.set_initial_state(Eigen::Vector4d::Zero());
  p.set_final_state(Eigen::Vector4d(1.0, 3.14159265358979323846, 0.0, 0.0));
  return p;
}

/// Nonlinear, time-varying dynamics touching every column type (x, u, t).
struct Wobbly {
  template <class S>
  void operator()(const Eigen::Matrix<S, 3, 1>& x, const Eigen::Matrix<S, 2, 1>& u, const S& t,
                  Eigen::Matrix<S, 3, 1>& xdot) const {
    using std::cos;
    using std::exp;
    using std::sin;
    xdot(0) = x(1) * cos(x(2)) + u(0) * t;
    xdot(1) = sin(x(0) * x(2)) - 0.3 * x(1) * x(1) + u(1) * u(0);
    xdot(2) = exp(0.2 * x(0)) * u(1) + sin(t) * x(2);
  }
};
struct WobblyCost {
  template <class X, class U, class S>
  S operator()(const X& x, const U& u, const S& t) const {
    using std::sin;
    return S(u(0) * u(0) + 0.5 * u(1) * u(1) * x(0) + sin(x(1) * t) + x(2) * x(2) * x(0));
  }
};
struct WobblyTerminal {
  template <class X, class S>
  S operator()(const X& x, const S& tf) const {
    return S(x(0) * x(0) * tf + x(1) * x(2));
  }
};
struct WobblyPath {
  template <class X, class U, class G>
  void operator()(const X& x, const U& u, G& g) const {
    g(0) = 4.0 - x(0) * x(0) - u(0) * u(1);
    g(1) = x(1) * u(1) + x(2);
  }
};
struct WobblyBoundary {
  template <class X, class S, class R>
  void operator()(const X& x0, const X& xN, const S& tf, R& r) const {
    using std::cos;
    r(0) = x0(0) * xN(1) - tf;
    r(1) = cos(xN(2)) * tf * tf + x0(2);
  }
};

}  // namespace hrom::collocation::test
