#pragma once
/// Dense copies of a transcription's sparse derivatives, for comparisons in the tests.
#include <Eigen/Core>

#include "hrom/collocation/transcription.hpp"

namespace hrom::collocation::test {

/// The constraint Jacobian (m x n) at y.
template <class P>
Eigen::MatrixXd dense_jacobian(Transcription<P>& tr, const Eigen::VectorXd& y) {
  IndexVec rows, cols;
  tr.jacobian_structure(rows, cols);
  Eigen::VectorXd v(rows.size());
  tr.jacobian_values(y, v);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(tr.num_constraints(), tr.num_variables());
  for (Eigen::Index e = 0; e < rows.size(); ++e) J(rows(e), cols(e)) += v(e);
  return J;
}

/// The Hessian of the Lagrangian (n x n, both triangles) at (y, sigma, lambda).
template <class P>
Eigen::MatrixXd dense_hessian(Transcription<P>& tr, const Eigen::VectorXd& y, double sigma,
                              const Eigen::VectorXd& lambda) {
  IndexVec rows, cols;
  tr.hessian_structure(rows, cols);
  Eigen::VectorXd hv(rows.size());
  tr.hessian_values(y, sigma, lambda, hv);
  const int n = tr.num_variables();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index e = 0; e < rows.size(); ++e) {
    H(rows(e), cols(e)) += hv(e);
    if (rows(e) != cols(e)) H(cols(e), rows(e)) += hv(e);
  }
  return H;
}

}  // namespace hrom::collocation::test
