#pragma once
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

enum Leg : int { FR = 0, HR = 1, FL = 2, HL = 3 };
inline constexpr int kNumLegs = 4;
inline constexpr std::array<const char*, kNumLegs> kLegNames = {"FR", "HR", "FL", "HL"};

/// Sizes and offsets of the state layout.
struct StateLayout {
  static constexpr int nq_body = 6;
  static constexpr int nq_legs = 12;
  static constexpr int nq = nq_body + nq_legs;  // 18 positions
  static constexpr int nx = 2 * nq;             // 36 states
  static constexpr int nu_legs = 12;            // joint accelerations
  static constexpr int n_thrusters = 4;         // EDF forces

  static constexpr int p_W = 0;
  static constexpr int euler = 3;
  static constexpr int q_L = 6;
  static constexpr int v_W = nq + 0;
  static constexpr int w_B = nq + 3;
  static constexpr int qd_L = nq + 6;
  /// Offset of leg `leg`'s three joints inside q_L (or q_L_dot).
  static constexpr int leg(int leg) { return 3 * leg; }
};

template <class S> using StateVec = Eigen::Matrix<S, StateLayout::nx, 1>;
template <class S> using LegInputVec = Eigen::Matrix<S, StateLayout::nu_legs, 1>;
template <class S> using ThrustVec = Eigen::Matrix<S, StateLayout::n_thrusters, 1>;
template <class S> using JointVec = Eigen::Matrix<S, StateLayout::nq_legs, 1>;
using State = StateVec<double>;

/// Named views: `pos(x)`, `euler(x)`, `legs(x)`, `vel(x)`, `omega(x)`, `legs_dot(x)`,
/// and `leg(x, i)` / `leg_dot(x, i)` for one leg's (phi, gamma, l). They work on any
/// Eigen vector expression of size 36 (const or mutable).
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

}  // namespace hrom
