#pragma once
/// The one derivative-check harness every model and transcription in hrom passes
/// (in the spirit of Crocoddyl's): compare an analytic or AD Jacobian with central
/// finite differences, entry by entry, with a tolerance relative to the entry's
/// scale, and report the worst entry when it fails.
#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <sstream>

#include "hrom/math/finite_differences.hpp"

namespace hrom::test {

struct DerivativeReport {
  double max_abs_error = 0.0;
  double max_rel_error = 0.0;
  Eigen::Index row = -1, col = -1;
};

/// Worst mismatch between J and J_fd, an entry's error counted relative to
/// max(1, |J_fd(i,j)|, scale) so tiny entries are compared absolutely.
inline DerivativeReport compare_jacobians(const Eigen::MatrixXd& J, const Eigen::MatrixXd& J_fd,
                                          double scale = 1.0) {
  DerivativeReport r;
  for (Eigen::Index i = 0; i < J.rows(); ++i)
    for (Eigen::Index j = 0; j < J.cols(); ++j) {
      const double err = std::abs(J(i, j) - J_fd(i, j));
      const double rel = err / std::max({1.0, std::abs(J_fd(i, j)), scale});
      if (rel > r.max_rel_error) {
        r.max_rel_error = rel;
        r.max_abs_error = err;
        r.row = i;
        r.col = j;
      }
    }
  return r;
}

/// Catch2 check: J (m x n) equals the central-difference Jacobian of f at x within
/// rel_tol. f is `void f(const Eigen::VectorXd&, Eigen::VectorXd&)`.
template <class F>
void check_jacobian(F&& f, const Eigen::VectorXd& x, const Eigen::MatrixXd& J, double rel_tol,
                    const char* what = "Jacobian") {
  REQUIRE(J.cols() == x.size());
  const Eigen::MatrixXd J_fd = central_jacobian(f, x, J.rows());
  const DerivativeReport r = compare_jacobians(J, J_fd);
  std::ostringstream msg;
  msg << what << ": worst entry (" << r.row << ", " << r.col << ") error " << r.max_abs_error
      << " (relative " << r.max_rel_error << ")";
  if (r.row >= 0) msg << ", exact " << J(r.row, r.col) << " vs fd " << J_fd(r.row, r.col);
  INFO(msg.str());
  CHECK(r.max_rel_error < rel_tol);
}

}  // namespace hrom::test
