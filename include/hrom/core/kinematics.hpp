#pragma once
/// \file
/// Leg and foot kinematics (paper eq. foot_pos, docs/model.md §3).
///
/// One leg, in hip axes (parallel to body axes, origin at the hip):
///   p_H(phi, gamma, l) = Ry(phi) Rx(gamma) [0, 0, -l]^T
///                      = (-l sin(phi) cos(gamma), l sin(gamma), -l cos(phi) cos(gamma))
/// phi swings the leg fore-aft (positive: foot backwards), gamma sideways
/// (positive: foot to +y, the robot's left), l is the hip-to-foot length.
/// In the world: p_F = p_B + R_WB (hip_B + p_H).
#include <cmath>
#include <string>

#include "hrom/core/model.hpp"
#include "hrom/core/rotations.hpp"

namespace hrom {

/// Foot position in hip axes [m] for joints q = (phi, gamma, l).
template <class S> Vec3<S> leg_forward_kinematics(const Vec3<S>& q) {
  using std::cos; using std::sin;
  const S cphi = cos(q(0)), sphi = sin(q(0)), cgam = cos(q(1)), sgam = sin(q(1));
  return Vec3<S>(-q(2) * sphi * cgam, q(2) * sgam, -q(2) * cphi * cgam);
}

/// Foot position in hip axes and its Jacobian d p_H / d q (3x3) from the leg length l
/// and the sines and cosines of phi and gamma.
template <class S>
void leg_kinematics(const S& l, const S& sphi, const S& cphi, const S& sgam, const S& cgam, Vec3<S>& p_H,
                    Mat3<S>& J) {
  p_H << -l * sphi * cgam, l * sgam, -l * cphi * cgam;
  J << -l * cphi * cgam, l * sphi * sgam, -sphi * cgam,
       S(0),             l * cgam,        sgam,
       l * sphi * cgam,  l * cphi * sgam, -cphi * cgam;
}

/// Foot position in hip axes and its Jacobian d p_H / d q (3x3) for q = (phi, gamma, l).
template <class S> void leg_kinematics(const Vec3<S>& q, Vec3<S>& p_H, Mat3<S>& J) {
  using std::cos; using std::sin;
  leg_kinematics<S>(q(2), sin(q(0)), cos(q(0)), sin(q(1)), cos(q(1)), p_H, J);
}

/// Joint rates q_dot = J^-1 v and accelerations q_ddot = J^-1 (a - J_dot q_dot) that move
/// the foot at p_H (hip axes [m], off the leg's axis x = z = 0) with velocity v and
/// acceleration a ([m/s], [m/s^2]), at the joints leg_inverse_kinematics(p_H) gives.
/// Closed form (docs/model.md §3): J's columns lie along orthonormal directions, so no
/// 3x3 solve; and the angles' sines and cosines come from p_H itself (sin(phi) = -x/rho,
/// cos(phi) = -z/rho, sin(gamma) = y/l, cos(gamma) = rho/l, rho = hypot(x, z)), so no
/// trigonometry on top of the inverse kinematics'.
inline void leg_joint_rates(const Vec3<double>& p_H, const Vec3<double>& v, const Vec3<double>& a,
                            Vec3<double>& q_dot, Vec3<double>& q_ddot) {
  const double l = p_H.norm(), rho = std::hypot(p_H(0), p_H(2));
  const double sp = -p_H(0) / rho, cp = -p_H(2) / rho, sg = p_H(1) / l, cg = rho / l;
  const double lc = rho;  // l cos(gamma)
  const Vec3<double> e_phi(-cp, 0.0, sp), e_gam(sp * sg, cg, cp * sg), d(-sp * cg, sg, -cp * cg);
  const double phi_d = e_phi.dot(v) / lc, gam_d = e_gam.dot(v) / l, l_d = d.dot(v);
  q_dot = Vec3<double>(phi_d, gam_d, l_d);
  // J_dot q_dot along e_phi, e_gamma and d.
  const double c_phi = 2.0 * phi_d * (l_d * cg - l * sg * gam_d);
  const double c_gam = 2.0 * l_d * gam_d + l * cg * sg * phi_d * phi_d;
  const double c_d = -l * (cg * cg * phi_d * phi_d + gam_d * gam_d);
  q_ddot = Vec3<double>((e_phi.dot(a) - c_phi) / lc, (e_gam.dot(a) - c_gam) / l, d.dot(a) - c_d);
}

/// Why an inverse-kinematics query failed (or `ok`).
enum class IkStatus { ok, too_short, too_long, phi_out_of_range, gamma_out_of_range };
/// The status in words, for messages ("ok", "leg length below length_min", ...).
inline const char* to_string(IkStatus s) {
  switch (s) {
    case IkStatus::ok: return "ok";
    case IkStatus::too_short: return "leg length below length_min";
    case IkStatus::too_long: return "leg length above length_max";
    case IkStatus::phi_out_of_range: return "|phi| above phi_max";
    case IkStatus::gamma_out_of_range: return "|gamma| above gamma_max";
  }
  return "?";
}

/// What leg_inverse_kinematics returns: the joints and whether they are within reach.
struct IkResult {
  Vec3<double> q = Vec3<double>::Zero();  ///< (phi, gamma, l), valid even when not reachable
  /// ok, or which limit the joints break.
  IkStatus status = IkStatus::ok;
  /// Whether status is ok.
  bool reachable() const { return status == IkStatus::ok; }
};

/// Closed-form inverse of leg_forward_kinematics: joints that put the foot at p_H
/// (hip axes, [m]), with the reach of `limits` checked. The branch is the one with
/// the foot below the hip's horizontal plane when cos(phi) > 0.
inline IkResult leg_inverse_kinematics(const Vec3<double>& p_H, const LegLimits& limits) {
  IkResult r;
  const double l = p_H.norm();
  const double gamma = std::atan2(p_H(1), std::hypot(p_H(0), p_H(2)));
  const double phi = std::atan2(-p_H(0), -p_H(2));
  r.q = Vec3<double>(phi, gamma, l);
  if (l < limits.length_min) r.status = IkStatus::too_short;
  else if (l > limits.length_max) r.status = IkStatus::too_long;
  else if (std::abs(phi) > limits.phi_max) r.status = IkStatus::phi_out_of_range;
  else if (std::abs(gamma) > limits.gamma_max) r.status = IkStatus::gamma_out_of_range;
  return r;
}

/// A test that a foot is within reach without the trigonometry of the inverse
/// kinematics, for checks over many foot positions (make_gait checks every millisecond
/// of a walk): surely_ok(p_H) is true only where leg_inverse_kinematics(p_H, limits)
/// reports ok, by the squared length and the tangents of the two angles
/// (tan(phi) = x / z, tan(gamma)^2 = y^2 / (x^2 + z^2)) against limits narrowed by 1e-9
/// (far above the round-off of either way). Near a limit, or for angle limits of 90°
/// and more, it says false: then ask leg_inverse_kinematics.
class LegReachTest {
 public:
  /// The test for these limits.
  explicit LegReachTest(const LegLimits& limits)
      : l2_min_(sq(limits.length_min * (1.0 + kMargin))), l2_max_(sq(limits.length_max * (1.0 - kMargin))),
        enabled_(limits.phi_max < kHalfPi - 1e-6 && limits.gamma_max < kHalfPi - 1e-6) {
    if (enabled_) {
      tan_phi_ = std::tan(limits.phi_max - kMargin);
      tan2_gamma_ = sq(std::tan(limits.gamma_max - kMargin));
    }
  }
  /// True only when the foot at p_H (hip axes [m]) is within every limit.
  bool surely_ok(const Vec3<double>& p_H) const {
    const double x2 = p_H(0) * p_H(0), y2 = p_H(1) * p_H(1), z2 = p_H(2) * p_H(2), l2 = x2 + y2 + z2;
    return enabled_ && l2 > l2_min_ && l2 < l2_max_ && -p_H(2) > 0.0 && std::abs(p_H(0)) < tan_phi_ * -p_H(2) &&
           y2 < tan2_gamma_ * (x2 + z2);
  }

 private:
  static constexpr double kMargin = 1e-9;
  static constexpr double kHalfPi = 1.5707963267948966;
  static double sq(double v) { return v * v; }
  double l2_min_, l2_max_, tan_phi_ = 0.0, tan2_gamma_ = 0.0;
  bool enabled_;
};

/// One foot's kinematics in the world.
template <class S> struct FootKinematics {
  Vec3<S> r_B;  ///< foot from the CoM, body axes [m]
  Vec3<S> p_W;  ///< foot position, world [m]
  Vec3<S> v_W;  ///< foot velocity, world [m/s]
};

/// World position and velocity of foot `i` for body pose (p_W, R_WB), body velocity
/// (v_W, w_B) and the leg's joints q, q_dot:
///   v_F = v_W + R_WB (w_B x r_B + J(q) q_dot).
/// `p_H`, `J` are the leg's foot position in hip axes and its Jacobian (leg_kinematics).
template <class S>
FootKinematics<S> foot_kinematics(const ModelTpl<S>& model, int i, const Vec3<S>& p_W,
                                  const Mat3<S>& R_WB, const Vec3<S>& v_W, const Vec3<S>& w_B,
                                  const Vec3<S>& p_H, const Mat3<S>& J, const Vec3<S>& q_dot) {
  FootKinematics<S> f;
  f.r_B = model.hip_B[i] + p_H;
  f.p_W = p_W + R_WB * f.r_B;
  f.v_W = v_W + R_WB * (w_B.cross(f.r_B) + J * q_dot);
  return f;
}

/// World position [m] of foot `i` of a 36-state x (see state.hpp) whose body
/// orientation R_WB is already known: p_F = p_B + R_WB (hip_B + p_H(q)).
template <class S>
Vec3<S> foot_position_W(const ModelTpl<S>& model, const StateVec<S>& x, const Mat3<S>& R_WB, int i) {
  return pos(x) + R_WB * (model.hip_B[i] + leg_forward_kinematics(Vec3<S>(leg(x, i))));
}

/// Foot kinematics of leg i straight from a 36-state x (see state.hpp).
template <class S>
FootKinematics<S> foot_kinematics(const ModelTpl<S>& model, const StateVec<S>& x, int i) {
  const Mat3<S> R = rotation_zyx<S>(euler(x));
  Vec3<S> p_H;
  Mat3<S> J;
  leg_kinematics<S>(leg(x, i), p_H, J);
  return foot_kinematics<S>(model, i, pos(x), R, vel(x), omega(x), p_H, J, leg_dot(x, i));
}

}  // namespace hrom
