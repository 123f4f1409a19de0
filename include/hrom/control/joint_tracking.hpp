#pragma once
/// \file
/// Joint tracking of the massless legs (docs/model.md §7): each joint is a double integrator
/// driven by u = q_ddot_ref + kp (q_ref - q) + kd (q_dot_ref - q_dot).
#include <array>

#include "hrom/control/control_options.hpp"
#include "hrom/core/state.hpp"
#include "hrom/gait/trot_gait.hpp"

namespace hrom {

/// Joint references of all four legs, as a second-order Taylor expansion about t0:
/// evaluating the gait (Bezier curves and inverse kinematics) once per control period
/// and the polynomial at every RK4 stage costs little and differs from the exact
/// reference by O(q''' dt^3).
struct JointReferenceWindow {
  /// Time the references were taken at [s].
  double t0 = 0.0;
  /// Each leg's (q, q_dot, q_ddot) reference at t0, FR HR FL HL.
  std::array<JointReference, 4> ref;

  /// Take the gait's references at time t [s] (once per control period).
  void update(const TrotGait& gait, double t) {
    t0 = t;
    for (int i = 0; i < 4; ++i) ref[i] = gait.joints(i, t);
  }
  /// (q, q_dot, q_ddot) references of leg i at time t, stacked as one 12-vector each.
  void at(double t, JointVec<double>& q, JointVec<double>& q_dot, JointVec<double>& q_ddot) const {
    const double s = t - t0;
    for (int i = 0; i < 4; ++i) {
      const JointReference& r = ref[i];
      q.segment<3>(3 * i) = r.q + s * r.q_dot + (0.5 * s * s) * r.q_ddot;
      q_dot.segment<3>(3 * i) = r.q_dot + s * r.q_ddot;
      q_ddot.segment<3>(3 * i) = r.q_ddot;
    }
  }
};

/// u_L (12) for state x and references (q, q_dot, q_ddot), each a 12-vector or an Eigen
/// expression of one (the simulator passes the reference window's Taylor polynomial
/// unevaluated, so that the whole law is one loop without temporaries).
template <class Q, class Qd, class Qdd>
LegInputVec<double> joint_accelerations(const JointTrackingOptions& o, const State& x,
                                        const Eigen::MatrixBase<Q>& q_ref, const Eigen::MatrixBase<Qd>& q_dot_ref,
                                        const Eigen::MatrixBase<Qdd>& q_ddot_ref) {
  return q_ddot_ref + o.kp * (q_ref - legs(x)) + o.kd * (q_dot_ref - legs_dot(x));
}

}  // namespace hrom
