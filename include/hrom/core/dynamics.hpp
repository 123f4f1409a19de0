#pragma once
/// \file
/// Equations of motion of the HROM, x_dot = f(x, u_L, T) (paper eq. manipulator eq,
/// read as in docs/model.md §6): with massless legs the Euler-Lagrange equations in
/// v = (p_W_dot, w_B) are the Newton-Euler equations of one rigid body,
///   m p_ddot = m g + sum_i f_gi + R_WB f_thrust_B                       (world axes)
///   I w_dot  = -w x (I w) + sum_i r_i x (R_WB^T f_gi) + m_thrust_B     (body axes)
/// (sum_i r_i x R^T f_gi is B_gi^T u_gi), Phi_dot = E(Phi)^-1 w_B, and each leg
/// joint is a double integrator, q_L_ddot = u_L (paper eq. joint-inputs).
#include <array>

#include "hrom/core/ground.hpp"
#include "hrom/core/kinematics.hpp"
#include "hrom/core/model.hpp"
#include "hrom/core/rotations.hpp"
#include "hrom/core/state.hpp"
#include "hrom/core/state_trig.hpp"
#include "hrom/core/thrusters.hpp"

namespace hrom {

/// What one evaluation of the dynamics computed on the way, for logging and tests.
template <class S> struct DynamicsDataTpl {
  /// Each foot's position, velocity and lever arm, FR HR FL HL.
  std::array<FootKinematics<S>, 4> feet;
  /// Each foot's ground force [N, world axes] and contact flag.
  std::array<FootContact<S>, 4> contacts;
  Vec6<S> thrust_wrench_B = Vec6<S>::Zero();  ///< (f_B, m_B) of the EDFs at the CoM
  /// Body-to-world rotation of the state's Euler angles.
  Mat3<S> R_WB = Mat3<S>::Identity();
};
/// The evaluation's by-products in doubles.
using DynamicsData = DynamicsDataTpl<double>;

/// Rigid-body accelerations for an external force f_W [N, world, gravity excluded]
/// and torque m_B [N m, body axes] at the CoM: returns (p_ddot_W, w_dot_B).
template <class S>
void rigid_body_acceleration(const ModelTpl<S>& model, const Vec3<S>& w_B, const Vec3<S>& f_W,
                             const Vec3<S>& m_B, Vec3<S>& p_ddot_W, Vec3<S>& w_dot_B) {
  p_ddot_W = model.gravity_W + f_W * (S(1) / model.mass);  // one division, not three
  w_dot_B = model.inertia_inv_B() * (m_B - w_B.cross(model.inertia_B() * w_B));
}

/// x_dot (36) for state x (36), joint accelerations u_L (12) and EDF forces T (4) [N],
/// given the sines and cosines `sc` of x's angles (state_trig.hpp). `data`, when
/// given, receives the feet, ground forces and thrust wrench of this evaluation.
template <class S>
void dynamics(const ModelTpl<S>& model, const StateVec<S>& x, const LegInputVec<S>& u_L,
              const ThrustVec<S>& T, StateVec<S>& xdot, DynamicsDataTpl<S>* data,
              const StateTrigTpl<S>& sc) {
  using Trig = StateTrigTpl<S>;
  const EulerTrig<S> trig(sc.s(Trig::kYaw), sc.c(Trig::kYaw), sc.s(Trig::kPitch), sc.c(Trig::kPitch),
                          sc.s(Trig::kRoll), sc.c(Trig::kRoll));
  const Mat3<S> R = trig.rotation();
  const Vec3<S> p = pos(x), v = vel(x), w = omega(x);

  Vec3<S> f_W = Vec3<S>::Zero();  // external force, world axes
  Vec3<S> m_B = Vec3<S>::Zero();  // external torque about the CoM, body axes
  for (int i = 0; i < kNumLegs; ++i) {
    Vec3<S> p_H;
    Mat3<S> J;
    const int ph = Trig::phi(i), ga = Trig::gamma(i);
    leg_kinematics<S>(leg(x, i)(2), sc.s(ph), sc.c(ph), sc.s(ga), sc.c(ga), p_H, J);
    const FootKinematics<S> foot = foot_kinematics<S>(model, i, p, R, v, w, p_H, J, leg_dot(x, i));
    const FootContact<S> c = ground_force(model.ground, model.terrain, foot.p_W, foot.v_W);
    if (c.in_contact) {
      f_W += c.force_W;
      m_B += foot.r_B.cross(R.transpose() * c.force_W);
    }
    if (data) {
      data->feet[i] = foot;
      data->contacts[i] = c;
    }
  }
  const Vec6<S> wrench = thrust_wrench(model.thrusters, T);
  f_W += R * wrench.template head<3>();
  m_B += wrench.template tail<3>();

  Vec3<S> p_ddot, w_dot;
  rigid_body_acceleration(model, w, f_W, m_B, p_ddot, w_dot);

  pos(xdot) = v;
  euler(xdot) = trig.euler_rates(w);
  legs(xdot) = legs_dot(x);
  vel(xdot) = p_ddot;
  omega(xdot) = w_dot;
  legs_dot(xdot) = u_L;
  if (data) {
    data->thrust_wrench_B = wrench;
    data->R_WB = R;
  }
}

/// x_dot (36) for state x (36), joint accelerations u_L (12) and EDF forces T (4) [N].
/// Works for any scalar S (double, AutoDiffScalar); `data`, when given, receives
/// the feet, ground forces and thrust wrench of this evaluation.
template <class S>
void dynamics(const ModelTpl<S>& model, const StateVec<S>& x, const LegInputVec<S>& u_L,
              const ThrustVec<S>& T, StateVec<S>& xdot, DynamicsDataTpl<S>* data = nullptr) {
  dynamics<S>(model, x, u_L, T, xdot, data, StateTrigTpl<S>::exact(x));
}

/// The HROM as a generic dynamics functor, x_dot = f(x, u, t) with
/// u = (u_L (12), T (4)): the interface the integrators and the collocation use.
struct HromDynamics {
  /// State size, 36.
  static constexpr int nx = StateLayout::nx;
  /// Input size, 16: u_L (12) then T (4).
  static constexpr int nu = StateLayout::nu_legs + StateLayout::n_thrusters;
  /// The robot and its surroundings.
  Model model;

  /// xdot = f(x, u) for scalar S; t is not used (the HROM is time-invariant). For an AD
  /// scalar the model is cast to S on each call.
  template <class S>
  void operator()(const Eigen::Matrix<S, nx, 1>& x, const Eigen::Matrix<S, nu, 1>& u, const S& /*t*/,
                  Eigen::Matrix<S, nx, 1>& xdot) const {
    if constexpr (std::is_same_v<S, double>) {
      dynamics<double>(model, x, u.template head<12>(), u.template tail<4>(), xdot);
    } else {
      const ModelTpl<S> m = model.template cast<S>();
      dynamics<S>(m, x, u.template head<12>(), u.template tail<4>(), xdot);
    }
  }
};

}  // namespace hrom

namespace hrom {
// Compiled once in src/core/instantiate.cpp.
/// dynamics() for doubles, compiled once in the library.
extern template void dynamics<double>(const Model&, const StateVec<double>&, const LegInputVec<double>&,
                                      const ThrustVec<double>&, StateVec<double>&, DynamicsData*);
/// dynamics() with precomputed sines and cosines for doubles, compiled once in the library.
extern template void dynamics<double>(const Model&, const StateVec<double>&, const LegInputVec<double>&,
                                      const ThrustVec<double>&, StateVec<double>&, DynamicsData*,
                                      const StateTrig&);
}  // namespace hrom
