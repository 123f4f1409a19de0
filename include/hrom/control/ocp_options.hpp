#pragma once
/// Options of the optimal thrust controllers (config keys under `ocp.` and `mpc.`).
#include <limits>
#include <string>

#include "hrom/collocation/ipopt_option.hpp"
#include "hrom/core/smooth_ground.hpp"
#include "hrom/math/types.hpp"

namespace hrom {

/// How Ipopt gets the Hessian of the Lagrangian.
enum class OcpHessian {
  exact,          ///< exact, forward-over-forward AD through the dynamics
  gauss_newton,   ///< the cost's curvature only (collocation::LagrangianHessian::gauss_newton)
  limited_memory  ///< Ipopt's L-BFGS
};
inline const char* to_string(OcpHessian h) {
  switch (h) {
    case OcpHessian::exact: return "exact";
    case OcpHessian::gauss_newton: return "gauss_newton";
    case OcpHessian::limited_memory: return "limited_memory";
  }
  return "?";
}

/// The thrust problem (docs/model.md §11) and the offline plan of the whole walk.
///   J = sum_knots [ e^T Q e + w^T Q_rate w + u^T R u ] + w_v ((x_N - x_0) / t_f - v_ref)^2
/// with e the attitude error from the rotation matrix (rotations.hpp: attitude_error,
/// against the level reference), w the body rates, u = (f_z, m_x, m_y, m_z) and v_ref
/// the gait's velocity reference.
struct ThrustOcpOptions {
  Mat3<double> Q_attitude = Mat3<double>(Vec3<double>(3e4, 6e4, 6e4).asDiagonal());  ///< [1/rad^2]
  Mat3<double> Q_rate = Mat3<double>(Vec3<double>(20.0, 20.0, 2.0).asDiagonal());   ///< [s^2/rad^2]
  Mat4<double> R_wrench =
      Mat4<double>(Vec4<double>(1e-3, 0.1, 0.1, 0.1).asDiagonal());  ///< [1/N^2, 1/(N m)^2]
  double speed_weight = 100.0;  ///< w_v [s^2/m^2]
  /// Headroom the plan leaves at both ends of each EDF's range [N]: the plan keeps
  /// every force in [margin, max_force - margin], so the tracking feedback on top of it
  /// is not clipped by the EDF bounds.
  double force_margin = 0.3;
  /// Thrust budget of the optimal controllers: each EDF force at most this [N], plan and
  /// feedback together (the plan keeps force_margin below it, and below max_force). The
  /// default is the PD walk's peak (3.96 N), so the comparison is at equal peak thrust.
  double force_budget = 3.9;
  /// Intervals of the offline plan over the whole walk.
  int intervals = 175;
  /// Bounds on the walk's duration t_f as multiples of sim.duration: the gait stretches
  /// with t_f, so the optimizer also picks the walking speed.
  /// Default 1 and 1 (t_f fixed): with t_f free the default walk's plan did not converge
  /// (docs/controllers.md).
  double tf_min_ratio = 1.0, tf_max_ratio = 1.0;
  GroundSmoothing smoothing;  ///< the optimizer's contact model (the simulator keeps its own)
  /// Gauss-Newton by default: from the PD guess the exact Hessian is indefinite far from
  /// the optimum and Ipopt stalls (docs/controllers.md).
  OcpHessian hessian = OcpHessian::gauss_newton;
  int max_iterations = 300;
  double tolerance = 1e-6;  ///< Ipopt tol
  /// Threads for the transcription's per-point derivatives (Transcription::set_threads).
  int threads = 2;
  /// More Ipopt options for the plan's solve (`ocp.ipopt`), applied last. Not those that
  /// have keys above (tol, max_iter, hessian_approximation).
  collocation::IpoptOptions ipopt;
};

/// The receding-horizon controller. It solves the problem of ThrustOcpOptions with its
/// own weights: the offline plan's (heavier) weights made the short horizon's solves
/// slower and some fail (docs/controllers.md, "Tuning").
struct MpcOptions {
  Mat3<double> Q_attitude = Mat3<double>(Vec3<double>(2e4, 3e4, 4e4).asDiagonal());  ///< [1/rad^2]
  Mat3<double> Q_rate = Mat3<double>(Vec3<double>(20.0, 20.0, 2.0).asDiagonal());   ///< [s^2/rad^2]
  Mat4<double> R_wrench =
      Mat4<double>(Vec4<double>(1e-3, 0.1, 0.1, 0.1).asDiagonal());  ///< [1/N^2, 1/(N m)^2]
  double horizon = 0.5;  ///< [s]
  int intervals = 25;
  double period = 0.02;  ///< re-solve every period [s]; the plan is tracked in between
  OcpHessian hessian = OcpHessian::gauss_newton;
  int max_iterations = 50;
  double tolerance = 0.1;  ///< Ipopt tol (acceptable_tol is 10x)
  /// Ipopt's max_cpu_time per solve [s]; a solve that needs longer falls back to PD.
  double max_solve_time = 0.5;
  /// Threads for the per-point derivatives of each solve (Transcription::set_threads).
  int threads = 2;
  /// More Ipopt options for every solve (`mpc.ipopt`), applied after the measured ones of
  /// mpc_ipopt_options(). Not those that have keys above (tol, max_iter,
  /// hessian_approximation, max_cpu_time).
  collocation::IpoptOptions ipopt;
};

/// The receding horizon's problem: `ocp` with the weights of `mpc`.
inline ThrustOcpOptions receding_problem_options(ThrustOcpOptions ocp, const MpcOptions& mpc) {
  ocp.Q_attitude = mpc.Q_attitude;
  ocp.Q_rate = mpc.Q_rate;
  ocp.R_wrench = mpc.R_wrench;
  return ocp;
}

}  // namespace hrom
