/// dynamics_jacobian: the HROM's x_dot = f(x, u) at one mid-stride state, its 36 x 52
/// Jacobian by forward automatic differentiation, and the same Jacobian by central
/// finite differences as an independent check.
///
/// x (36) = [p_W, (yaw, pitch, roll), q_L, v_W, w_B, q_L_dot]   (core/state.hpp)
/// u (16) = [u_L (12 joint accelerations), T (4 EDF forces [N])]
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <exception>
#include <type_traits>

#include "hrom/collocation/point_derivatives.hpp"
#include "hrom/core/dynamics.hpp"
#include "hrom/io/config.hpp"
#include "hrom/math/finite_differences.hpp"
#include "hrom/sim/walk.hpp"

int main() {
  try {
    const hrom::Config cfg = hrom::load_config(hrom::default_config_path());
    constexpr int nx = hrom::HromDynamics::nx, nu = hrom::HromDynamics::nu, nz = nx + nu;

    /// Mid-stride: the standing pose of init.* (the ground springs carry the weight) with
    /// the FR-HL pair lifted 2 cm and swinging forward; the stance feet do not slide.
    hrom::State x = hrom::initial_state(cfg);
    for (const hrom::Leg i : {hrom::FR, hrom::HL}) {
      hrom::leg(x, i)(2) -= 0.02;    // leg length l [m]
      hrom::leg_dot(x, i)(0) = 1.0;  // phi_dot [rad/s]
    }
    Eigen::Matrix<double, nz, 1> z;        // the point z = (x, u)
    z << x, Eigen::Matrix<double, 12, 1>::Constant(0.5), Eigen::Vector4d::Constant(2.7);

    /// The HROM as the collocation sees it: x_dot = f(x, u, t), templated on the scalar,
    /// so the same code runs on doubles and on AD scalars.
    const hrom::HromDynamics f{cfg.model};
    const auto f_of_z = [&f](const auto& zz, auto& xdot) {
      using S = typename std::decay_t<decltype(zz)>::Scalar;
      f(Eigen::Matrix<S, nx, 1>(zz.template head<nx>()), Eigen::Matrix<S, nu, 1>(zz.template tail<nu>()), S(0.0),
        xdot);
    };

    /// Value and Jacobian in one pass of forward AD with nz = 52 derivative directions.
    Eigen::Matrix<double, nx, 1> xdot;
    Eigen::Matrix<double, nx, nz> J_ad;
    hrom::collocation::point_jacobian<nx, nz>(f_of_z, z, nx, xdot, J_ad);

    /// Central differences: 2 nz evaluations on doubles, error O(h^2) + O(eps / h).
    const Eigen::MatrixXd J_fd = hrom::central_jacobian(
        [&](const Eigen::VectorXd& zz, Eigen::VectorXd& y) {
          Eigen::Matrix<double, nx, 1> out;
          f_of_z(Eigen::Matrix<double, nz, 1>(zz), out);
          y = out;
        },
        Eigen::VectorXd(z), nx);

    /// Entry by entry, relative to the entry's size (the ground's stiffness makes some 1e5).
    const double max_error = ((J_ad - J_fd).array().abs() / (1.0 + J_ad.array().abs())).maxCoeff();
    std::printf("x: %d states, u: %d inputs, x_dot = f(x, u): %d, Jacobian df/d(x, u): %d x %d with %ld nonzeros\n",
                nx, nu, static_cast<int>(xdot.size()), static_cast<int>(J_ad.rows()), static_cast<int>(J_ad.cols()),
                static_cast<long>((J_ad.array() != 0.0).count()));
    std::printf("CoM acceleration (%.4f, %.4f, %.4f) m/s^2 (world), angular (%.4f, %.4f, %.4f) rad/s^2 (body)\n",
                xdot(hrom::StateLayout::v_W), xdot(hrom::StateLayout::v_W + 1), xdot(hrom::StateLayout::v_W + 2),
                xdot(hrom::StateLayout::w_B), xdot(hrom::StateLayout::w_B + 1), xdot(hrom::StateLayout::w_B + 2));
    std::printf("max |J_AD - J_FD| / (1 + |J_AD|) = %.3e\n", max_error);
    return max_error < 1e-6 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dynamics_jacobian: %s\n", e.what());
    return 2;
  }
}
