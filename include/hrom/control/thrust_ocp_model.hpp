#pragma once
/// The HROM thrust problem's model for the optimizer (issue: optimal thrust
/// controller; paper section Controls, NOTES 7-12). Work in progress: the model
/// pieces below are built and tested; the controllers on top are not yet.
///
/// State (13): p_W (3), Phi (3), v_W (3), w_B (3), sigma, where sigma is the gait's
/// time scale (gait time advances sigma times as fast as time; sigma t_f = T_nominal
/// stretches the gait with a free t_f). Control (4): the EDF wrench in body axes
/// (f_z, m_x, m_y, m_z), which the four EDFs span exactly. The legs follow the gait's
/// joint table at gait time s = s0 + sigma (t - t0); ground contact is the smooth
/// model of smooth_ground.hpp.
#include "hrom/core/dynamics.hpp"
#include "hrom/core/smooth_ground.hpp"
#include "hrom/gait/joint_trajectory.hpp"

namespace hrom {

struct ThrustOcpModel {
  static constexpr int nx = 13;
  static constexpr int nu = 4;
  Model model;
  GroundSmoothing smoothing;
  const JointTrajectoryTable* legs = nullptr;  ///< not owned
  double t0 = 0.0;  ///< time at which the gait time is s0 [s]
  double s0 = 0.0;  ///< gait time at t0 [s]

  template <class S>
  void operator()(const Eigen::Matrix<S, nx, 1>& x, const Eigen::Matrix<S, nu, 1>& u, const S& t,
                  Eigen::Matrix<S, nx, 1>& xdot) const {
    const ModelTpl<S> m = model.template cast<S>();
    const Vec3<S> p = x.template segment<3>(0), Phi = x.template segment<3>(3);
    const Vec3<S> v = x.template segment<3>(6), w = x.template segment<3>(9);
    const S sigma = x(12);
    Eigen::Matrix<S, 12, 1> q, dq_ds;
    const S s_gait = S(s0) + sigma * (t - S(t0));
    legs->evaluate<S>(s_gait, q, dq_ds);
    const EulerTrig<S> trig(Phi);
    const Mat3<S> R = trig.rotation();
    Vec3<S> f_W = Vec3<S>::Zero(), m_B = Vec3<S>::Zero();
    for (int i = 0; i < 4; ++i) {
      Vec3<S> p_H;
      Mat3<S> J;
      leg_kinematics<S>(Vec3<S>(q.template segment<3>(3 * i)), p_H, J);
      const Vec3<S> q_dot = dq_ds.template segment<3>(3 * i) * sigma;
      const FootKinematics<S> foot = foot_kinematics<S>(m, i, p, R, v, w, p_H, J, q_dot);
      const Vec3<S> f = smooth_ground_force(m.ground, smoothing, m.terrain, foot.p_W, foot.v_W);
      f_W += f;
      m_B += foot.r_B.cross(R.transpose() * f);
    }
    f_W += R.col(2) * u(0);
    m_B += u.template tail<3>();
    Vec3<S> p_ddot, w_dot;
    rigid_body_acceleration(m, w, f_W, m_B, p_ddot, w_dot);
    xdot.template segment<3>(0) = v;
    xdot.template segment<3>(3) = trig.euler_rates(w);
    xdot.template segment<3>(6) = p_ddot;
    xdot.template segment<3>(9) = w_dot;
    xdot(12) = S(0);
  }
};

/// The four EDF forces T = A^-1 (f_z, m_x, m_y, m_z) of a wrench (linear), so the
/// admissible set 0 <= T <= max_force is 8 linear inequalities on the control.
inline Mat4<double> wrench_to_forces(const Thrusters& th) { return th.allocation_matrix().inverse(); }

}  // namespace hrom
