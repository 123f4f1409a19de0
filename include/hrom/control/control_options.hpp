#pragma once
/// \file
/// Options of the walk's controllers (the config's `joints` and `pd` sections).
#include "hrom/math/types.hpp"

namespace hrom {

/// Joint tracking: u_L = q_ddot_ref + kp (q_ref - q) + kd (q_dot_ref - q_dot), the
/// same gains on every joint (stiff, as the lab's HROM code: kp = (kd / 2)^2 makes
/// each joint critically damped).
struct JointTrackingOptions {
  double kp = 1562500.0;  ///< [1/s^2]
  double kd = 2500.0;     ///< [1/s]
};

/// The paper's attitude controller: a PD torque on the attitude error (from the
/// rotation matrix) plus a share of the weight as lift, allocated to the four EDFs.
struct PdThrustOptions {
  Vec3<double> kp = Vec3<double>(50.0, 20.0, 0.5);   ///< roll, pitch, yaw [N m / rad]
  Vec3<double> kd = Vec3<double>(7.0, 2.0, 0.05);    ///< roll, pitch, yaw [N m s / rad]
  double lift_share = 0.25;  ///< lift as a share of the weight m g [-]
};

}  // namespace hrom
