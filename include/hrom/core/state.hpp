#pragma once
/// \file
/// The HROM state vector and named views into it.
///
/// x = [p_W (3), Phi (3: yaw, pitch, roll), q_L (12), v_W (3), w_B (3), q_L_dot (12)]
///      0..2      3..5                       6..17     18..20   21..23   24..35
/// p_W: CoM position in the world [m]; Phi: Z-Y-X Euler angles [rad];
/// q_L: (phi [rad], gamma [rad], l [m]) per leg in the order FR, HR, FL, HL;
/// v_W = p_W_dot [m/s]; w_B: body angular velocity in body axes [rad/s];
/// q_L_dot: joint rates. The leg inputs u_L (12) are the joint accelerations.
#include <array>

#include "hrom/math/types.hpp"

namespace hrom {

/// The legs, and the EDFs above them: front right, hind right, front left, hind left.
/// This order is the order of every per-leg and per-EDF list.
enum Leg : int { FR = 0, HR = 1, FL = 2, HL = 3 };
/// Four legs, four EDFs.
inline constexpr int kNumLegs = 4;
/// The legs' names by Leg index, for messages and CSV columns.
inline constexpr std::array<const char*, kNumLegs> kLegNames = {"FR", "HR", "FL", "HL"};

/// Sizes and offsets of the state layout.
struct StateLayout {
  /// Body positions: p_W (3) and the Euler angles (3).
  static constexpr int nq_body = 6;
  /// Leg joint positions: (phi, gamma, l) per leg.
  static constexpr int nq_legs = 12;
  /// Generalized positions (18), states (36 = positions and their rates), leg inputs
  /// (12 joint accelerations) and EDF forces (4).
  ///@{
  static constexpr int nq = nq_body + nq_legs;  // 18 positions
  static constexpr int nx = 2 * nq;             // 36 states
  static constexpr int nu_legs = 12;            // joint accelerations
  static constexpr int n_thrusters = 4;         // EDF forces
  ///@}

  /// Offsets into x of p_W, the Euler angles, q_L, v_W, w_B and q_L_dot.
  ///@{
  static constexpr int p_W = 0;
  static constexpr int euler = 3;
  static constexpr int q_L = 6;
  static constexpr int v_W = nq + 0;
  static constexpr int w_B = nq + 3;
  static constexpr int qd_L = nq + 6;
  ///@}
  /// Offset of leg `leg`'s three joints inside q_L (or q_L_dot).
  static constexpr int leg(int leg) { return 3 * leg; }
};

/// The state x (36) for scalar S: double or an AD scalar.
template <class S> using StateVec = Eigen::Matrix<S, StateLayout::nx, 1>;
/// The leg inputs u_L (12): joint accelerations, (phi_ddot [rad/s^2], gamma_ddot [rad/s^2],
/// l_ddot [m/s^2]) per leg.
template <class S> using LegInputVec = Eigen::Matrix<S, StateLayout::nu_legs, 1>;
/// The EDF forces T (4) [N], FR HR FL HL, along body +z.
template <class S> using ThrustVec = Eigen::Matrix<S, StateLayout::n_thrusters, 1>;
/// The joint positions q_L (12) or their rates.
template <class S> using JointVec = Eigen::Matrix<S, StateLayout::nq_legs, 1>;
/// The state x (36) in doubles.
using State = StateVec<double>;

/// Named views: `pos(x)`, `euler(x)`, `legs(x)`, `vel(x)`, `omega(x)`, `legs_dot(x)`,
/// and `leg(x, i)` / `leg_dot(x, i)` for one leg's (phi, gamma, l). They work on any
/// Eigen vector expression of size 36 (const or mutable).
///@{
template <class V> auto pos(V&& x) { return x.template segment<3>(StateLayout::p_W); }
template <class V> auto euler(V&& x) { return x.template segment<3>(StateLayout::euler); }
template <class V> auto legs(V&& x) { return x.template segment<12>(StateLayout::q_L); }
template <class V> auto vel(V&& x) { return x.template segment<3>(StateLayout::v_W); }
template <class V> auto omega(V&& x) { return x.template segment<3>(StateLayout::w_B); }
template <class V> auto legs_dot(V&& x) { return x.template segment<12>(StateLayout::qd_L); }
template <class V> auto leg(V&& x, int i) {
  return x.template segment<3>(StateLayout::q_L + StateLayout::leg(i));
}
template <class V> auto leg_dot(V&& x, int i) {
  return x.template segment<3>(StateLayout::qd_L + StateLayout::leg(i));
}
///@}

}  // namespace hrom
