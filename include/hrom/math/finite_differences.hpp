#pragma once
/// \file
/// Central finite differences: the independent oracle every derivative in hrom is
/// checked against, and the "what fmincon does by default" baseline of the
/// benchmarks.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace hrom {

/// Step for central differences at x: h = eps^(1/3) * max(1, |x|), which balances
/// truncation (O(h^2)) against round-off (O(eps/h)).
inline double central_step(double x) {
  return 6.0555e-6 * std::max(1.0, std::abs(x));  // cbrt(2.22e-16)
}

/// Jacobian of f: R^n -> R^m at x by central differences.
/// f is callable as `void f(const Eigen::VectorXd& x, Eigen::VectorXd& y)`; y has size m.
/// Returns the m x n matrix; costs 2n evaluations of f.
template <class F>
Eigen::MatrixXd central_jacobian(F&& f, const Eigen::VectorXd& x, Eigen::Index m) {
  Eigen::MatrixXd J(m, x.size());
  Eigen::VectorXd xp = x, yp(m), ym(m);
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double h = central_step(x(j));
    xp(j) = x(j) + h;
    f(xp, yp);
    xp(j) = x(j) - h;
    f(xp, ym);
    xp(j) = x(j);
    J.col(j) = (yp - ym) / (2.0 * h);
  }
  return J;
}

}  // namespace hrom
