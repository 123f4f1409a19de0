#pragma once
/// \file
/// Elementary rotations, Z-Y-X Euler angles and the Euler-rate matrix (docs/model.md §2):
/// R_WB = Rz(yaw) Ry(pitch) Rx(roll), w_B = E(Phi) Phi_dot with Phi = (yaw, pitch, roll).
#include <array>
#include <cmath>

#include "hrom/math/types.hpp"

namespace hrom {

/// Rotation about x by angle a [rad].
template <class S> Mat3<S> rot_x(const S& a) {
  using std::cos; using std::sin;
  const S c = cos(a), s = sin(a);
  Mat3<S> R;
  R << S(1), S(0), S(0), S(0), c, -s, S(0), s, c;
  return R;
}
/// Rotation about y by angle a [rad].
template <class S> Mat3<S> rot_y(const S& a) {
  using std::cos; using std::sin;
  const S c = cos(a), s = sin(a);
  Mat3<S> R;
  R << c, S(0), s, S(0), S(1), S(0), -s, S(0), c;
  return R;
}
/// Rotation about z by angle a [rad].
template <class S> Mat3<S> rot_z(const S& a) {
  using std::cos; using std::sin;
  const S c = cos(a), s = sin(a);
  Mat3<S> R;
  R << c, -s, S(0), s, c, S(0), S(0), S(0), S(1);
  return R;
}

/// Sines and cosines of (yaw, pitch, roll), computed once and shared by R and E.
template <class S> struct EulerTrig {
  /// cos and sin of yaw, pitch and roll.
  ///@{
  S cy, sy, cp, sp, cr, sr;
  ///@}
  /// From the Euler angles Phi = (yaw, pitch, roll) [rad].
  explicit EulerTrig(const Vec3<S>& Phi) {
    using std::cos; using std::sin;
    cy = cos(Phi(0)); sy = sin(Phi(0));
    cp = cos(Phi(1)); sp = sin(Phi(1));
    cr = cos(Phi(2)); sr = sin(Phi(2));
  }
  /// From sines and cosines computed elsewhere (yaw, pitch, roll).
  EulerTrig(const S& sin_yaw, const S& cos_yaw, const S& sin_pitch, const S& cos_pitch, const S& sin_roll,
            const S& cos_roll)
      : cy(cos_yaw), sy(sin_yaw), cp(cos_pitch), sp(sin_pitch), cr(cos_roll), sr(sin_roll) {}
  /// R_WB = Rz(yaw) Ry(pitch) Rx(roll): body axes to world axes.
  Mat3<S> rotation() const {
    Mat3<S> R;
    R << cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
         sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
         -sp,     cp * sr,                cp * cr;
    return R;
  }
  /// dR_WB / dyaw, dR_WB / dpitch and dR_WB / droll: [e_z]x R, Rz (dRy / dpitch) Rx and
  /// R [e_x]x.
  std::array<Mat3<S>, 3> rotation_derivatives() const {
    const Mat3<S> R = rotation();
    std::array<Mat3<S>, 3> dR;
    dR[0] << -R(1, 0), -R(1, 1), -R(1, 2), R(0, 0), R(0, 1), R(0, 2), S(0), S(0), S(0);
    dR[1] << -cy * sp, cy * cp * sr, cy * cp * cr,
             -sy * sp, sy * cp * sr, sy * cp * cr,
             -cp,      -sp * sr,     -sp * cr;
    dR[2] << S(0), R(0, 2), -R(0, 1), S(0), R(1, 2), -R(1, 1), S(0), R(2, 2), -R(2, 1);
    return dR;
  }
  /// E(Phi) with w_B = E Phi_dot (docs/model.md §2).
  Mat3<S> euler_rate_matrix() const {
    Mat3<S> E;
    E << -sp, S(0), S(1), cp * sr, cr, S(0), cp * cr, -sr, S(0);
    return E;
  }
  /// Phi_dot = E^-1 w_B in closed form; singular where cos(pitch) = 0.
  Vec3<S> euler_rates(const Vec3<S>& w_B) const {
    const S yaw_dot = (sr * w_B(1) + cr * w_B(2)) / cp;
    return Vec3<S>(yaw_dot, cr * w_B(1) - sr * w_B(2), w_B(0) + sp * yaw_dot);
  }
};

/// R_WB from Phi = (yaw, pitch, roll).
template <class S> Mat3<S> rotation_zyx(const Vec3<S>& Phi) { return EulerTrig<S>(Phi).rotation(); }

/// Z-Y-X Euler angles (yaw, pitch, roll) of a rotation matrix, pitch in [-pi/2, pi/2].
template <class S> Vec3<S> euler_zyx(const Mat3<S>& R) {
  using std::asin; using std::atan2;
  S s = -R(2, 0);
  if (s > S(1)) s = S(1);
  if (s < S(-1)) s = S(-1);
  return Vec3<S>(atan2(R(1, 0), R(0, 0)), asin(s), atan2(R(2, 1), R(2, 2)));
}

/// Skew-symmetric matrix with skew(a) b = a x b.
template <class S> Mat3<S> skew(const Vec3<S>& a) {
  Mat3<S> K;
  K << S(0), -a(2), a(1), a(2), S(0), -a(0), -a(1), a(0), S(0);
  return K;
}

/// Attitude error of R_WB relative to R_ref, in body axes: the vee of the
/// skew-symmetric part of R_ref^T R_WB, i.e. about (roll, pitch, yaw) errors for
/// small angles and sin-like for large ones (docs/model.md §2: from the rotation matrix,
/// never by subtracting angles).
template <class S> Vec3<S> attitude_error(const Mat3<S>& R_ref, const Mat3<S>& R_WB) {
  const Mat3<S> Re = R_ref.transpose() * R_WB;
  return Vec3<S>(Re(2, 1) - Re(1, 2), Re(0, 2) - Re(2, 0), Re(1, 0) - Re(0, 1)) * S(0.5);
}

}  // namespace hrom
