#include "hrom/control/prediction.hpp"

#include <Eigen/Eigenvalues>
#include <stdexcept>

namespace hrom {

double stable_rk4_step(const ThrustOcpModel& f, const Eigen::Matrix<double, 13, 1>& x, const Vec4<double>& u,
                       double t, double max_step) {
  if (!(max_step > 0.0)) throw std::invalid_argument("stable_rk4_step: max_step must be > 0");
  Eigen::Matrix<double, 13, 1> xdot;
  Eigen::Matrix<double, 13, 18> J;
  f.jacobian(x, u, t, xdot, J);
  const Eigen::EigenSolver<Eigen::Matrix<double, 13, 13>> eig(J.leftCols<13>(), /*computeEigenvectors=*/false);
  const double rho = eig.eigenvalues().cwiseAbs().maxCoeff();
  return rho * max_step > 1.0 ? 1.0 / rho : max_step;
}

}  // namespace hrom
