#pragma once
/// \file
/// Kelly (2017)'s cart-pole, a standard test problem for trajectory optimization: the
/// benchmark and the tests state it once, here.
#include <Eigen/Core>
#include <array>
#include <cmath>

namespace hrom::collocation::examples {

/// x = (cart position [m], pole angle [rad], their rates), u = cart force [N].
struct CartPole {
  /// Cart mass m1 [kg], pole mass m2 [kg], pole length l [m], gravity g [m/s^2].
  ///@{
  double m1 = 1.0, m2 = 0.3, l = 0.5, g = 9.81;  ///< cart [kg], pole [kg], pole length [m], [m/s^2]
  ///@}
  /// The entries of the point z = (x, u, t) that f reads: the pole angle, both rates and
  /// the force (the cart's position and the time do not enter), so that the exact
  /// Hessian is taken in 4 directions instead of 6.
  static constexpr std::array<int, 4> kInputs = {1, 2, 3, 4};
  /// xdot = f(x, u) for scalar S (time-invariant: t is not used).
  template <class S>
  void operator()(const Eigen::Matrix<S, 4, 1>& x, const Eigen::Matrix<S, 1, 1>& u, const S&,
                  Eigen::Matrix<S, 4, 1>& xdot) const {
    using std::cos;
    using std::sin;
    const S q = x(1), dq = x(3);
    const S c = cos(q), s = sin(q);
    xdot(0) = x(2);
    xdot(1) = dq;
    xdot(2) = (l * m2 * s * dq * dq + u(0) + m2 * g * c * s) / (m1 + m2 * (1.0 - c * c));
    xdot(3) = -(l * m2 * c * s * dq * dq + u(0) * c + (m1 + m2) * g * s) /
              (l * m1 + l * m2 * (1.0 - c * c));
  }
};

/// The same dynamics without the declaration kInputs: the Hessian in all six directions
/// of a point, as a problem that declares nothing gets it. The benchmark and the tests
/// compare the two.
struct CartPoleUndeclared {
  CartPole f;  ///< the dynamics evaluated
  /// xdot = f(x, u), as CartPole.
  template <class S>
  void operator()(const Eigen::Matrix<S, 4, 1>& x, const Eigen::Matrix<S, 1, 1>& u, const S& t,
                  Eigen::Matrix<S, 4, 1>& xdot) const {
    f(x, u, t, xdot);
  }
};

}  // namespace hrom::collocation::examples
