#pragma once
/// The HROM's x_dot = f(x, u_L, T) for double only, arranged for the simulator's inner
/// loop (hrom-walk makes four of these per RK4 step, 140 000 per default walk). The
/// generic dynamics<S>() in dynamics.hpp stays the reference and the only path for
/// AD scalars; this one computes the same equations with the same terms and differs
/// from it by round-off only (test_fast_dynamics.cpp checks 1e-12 relative). Why it
/// is faster:
/// - the model's constants are copied once into plain scalars (reciprocals of the
///   mass, v_s and eps; the beam's half width; the EDFs' wrench rows);
/// - a foot above the surface or off the beam costs its position only: its velocity,
///   needed by the ground alone, is not computed;
/// - the ground's exp and tanh are the inline ones of fast_math.hpp;
/// - the ground's torques are summed in world axes, sum (R r_i) x f_i, and turned into
///   body axes once, instead of R^T f_i per foot (R r_i is on the way to p_W anyway);
/// - J q_dot is formed from the leg's products directly (J has a zero and repeats).
#include "hrom/core/ground.hpp"
#include "hrom/core/model.hpp"
#include "hrom/core/state.hpp"
#include "hrom/core/state_trig.hpp"

namespace hrom {

class FastDynamics {
 public:
  explicit FastDynamics(const Model& model)
      : ground_(model.ground), inv_mass_(1.0 / model.mass), gravity_(model.gravity_W),
        inertia_(model.inertia_B()), inertia_inv_(model.inertia_inv_B()), height_(model.terrain.height) {
    for (int i = 0; i < kNumLegs; ++i)
      for (int a = 0; a < 3; ++a) hip_[a][i] = model.hip_B[i](a);
    // Beam: |y| <= width / 2 as in Terrain::has_surface; flat: always; none: never.
    surface_ = model.terrain.type != TerrainType::none;
    beam_ = model.terrain.type == TerrainType::beam;
    half_width_ = 0.5 * model.terrain.width;
    for (int i = 0; i < 4; ++i) {
      thrust_mx_[i] = model.thrusters.position_B[i](1);
      thrust_my_[i] = model.thrusters.position_B[i](0);
      thrust_mz_[i] = model.thrusters.spin(i) * model.thrusters.torque_coefficient;
    }
  }

  /// x_dot (36) for state x (36), joint accelerations u_L (12) and EDF forces T (4) [N],
  /// given the sines and cosines `sc` of x's angles (state_trig.hpp): what
  /// dynamics<double>(model, x, u_L, T, xdot, nullptr, sc) returns, to round-off.
  void operator()(const State& x, const LegInputVec<double>& u_L, const ThrustVec<double>& T, State& xdot,
                  const StateTrig& sc) const {
    const auto& a = sc.sc;
    const double sy = a[0].s, cy = a[0].c, sp = a[1].s, cp = a[1].c, sr = a[2].s, cr = a[2].c;
    // R_WB = Rz Ry Rx, as EulerTrig::rotation().
    const double R00 = cy * cp, R01 = cy * sp * sr - sy * cr, R02 = cy * sp * cr + sy * sr;
    const double R10 = sy * cp, R11 = sy * sp * sr + cy * cr, R12 = sy * sp * cr - cy * sr;
    const double R20 = -sp, R21 = cp * sr, R22 = cp * cr;
    const double py = x(1), pz = x(2);  // the terrain does not depend on the foot's x
    const double vx = x(18), vy = x(19), vz = x(20);
    const double wx = x(21), wy = x(22), wz = x(23);

    double fx = 0.0, fy = 0.0, fz = 0.0;  // external force, world axes
    double mx = 0.0, my = 0.0, mz = 0.0;  // its torque about the CoM, world axes
    for (int i = 0; i < kNumLegs; ++i) {
      const double l = x(StateLayout::q_L + 3 * i + 2);
      const double sphi = a[3 + 2 * i].s, cphi = a[3 + 2 * i].c, sgam = a[4 + 2 * i].s, cgam = a[4 + 2 * i].c;
      const double sc_ = sphi * cgam, cc_ = cphi * cgam;
      // r_B = hip + p_H, p_H = (-l sin(phi) cos(gamma), l sin(gamma), -l cos(phi) cos(gamma)).
      const double rx = hip_[0][i] + -l * sc_, ry = hip_[1][i] + l * sgam, rz = hip_[2][i] + -l * cc_;
      // R r_B, and the foot p_W = p + R r_B.
      const double qx = R00 * rx + R01 * ry + R02 * rz;
      const double qy = R10 * rx + R11 * ry + R12 * rz;
      const double qz = R20 * rx + R21 * ry + R22 * rz;
      const double fy_W = py + qy;
      if (!surface_ || (beam_ && !(std::abs(fy_W) <= half_width_))) continue;
      const double z = (pz + qz) - height_;
      if (!(z < 0.0)) continue;
      // In contact: the foot's velocity v + R (w x r_B + J q_dot).
      const double pd = x(StateLayout::qd_L + 3 * i), gd = x(StateLayout::qd_L + 3 * i + 1),
                   ld = x(StateLayout::qd_L + 3 * i + 2);
      const double ss_ = sphi * sgam, cs_ = cphi * sgam;
      const double ux = (wy * rz - wz * ry) + ((-l * cc_) * pd + (l * ss_) * gd + -sc_ * ld);
      const double uy = (wz * rx - wx * rz) + ((l * cgam) * gd + sgam * ld);
      const double uz = (wx * ry - wy * rx) + ((l * sc_) * pd + (l * cs_) * gd + -cc_ * ld);
      const double fvx = vx + (R00 * ux + R01 * uy + R02 * uz);
      const double fvy = vy + (R10 * ux + R11 * uy + R12 * uz);
      const double fvz = vz + (R20 * ux + R21 * uy + R22 * uz);
      const double u_z = ground_.normal(z, fvz);
      double gx, gy;
      ground_.friction(fvx, fvy, u_z, gx, gy);
      fx += gx; fy += gy; fz += u_z;
      mx += qy * u_z - qz * gy;
      my += qz * gx - qx * u_z;
      mz += qx * gy - qy * gx;
    }
    // Torque into body axes: R^T m_W.
    double mbx = R00 * mx + R10 * my + R20 * mz;
    double mby = R01 * mx + R11 * my + R21 * mz;
    double mbz = R02 * mx + R12 * my + R22 * mz;
    // EDFs: force T_sum along body z, torques as thrust_wrench().
    double Tsum = 0.0;
    for (int i = 0; i < 4; ++i) {
      Tsum += T(i);
      mbx += thrust_mx_[i] * T(i);
      mby -= thrust_my_[i] * T(i);
      mbz += thrust_mz_[i] * T(i);
    }
    fx += R02 * Tsum; fy += R12 * Tsum; fz += R22 * Tsum;

    // Rigid body: p_ddot = g + f / m, w_dot = I^-1 (m_B - w x (I w)).
    const Vec3<double> w(wx, wy, wz);
    const Vec3<double> Iw = inertia_ * w;
    const Vec3<double> w_dot = inertia_inv_ * (Vec3<double>(mbx, mby, mbz) - w.cross(Iw));

    xdot(0) = vx; xdot(1) = vy; xdot(2) = vz;
    // Phi_dot = E^-1 w_B, as EulerTrig::euler_rates().
    const double yaw_dot = (sr * wy + cr * wz) / cp;
    xdot(3) = yaw_dot;
    xdot(4) = cr * wy - sr * wz;
    xdot(5) = wx + sp * yaw_dot;
    legs(xdot) = legs_dot(x);
    xdot(18) = gravity_(0) + fx * inv_mass_;
    xdot(19) = gravity_(1) + fy * inv_mass_;
    xdot(20) = gravity_(2) + fz * inv_mass_;
    omega(xdot) = w_dot;
    legs_dot(xdot) = u_L;
  }

 private:
  GroundFast ground_;
  double inv_mass_;
  Vec3<double> gravity_;
  Mat3<double> inertia_, inertia_inv_;
  double height_, half_width_;
  bool surface_, beam_;
  double hip_[3][kNumLegs];
  double thrust_mx_[4], thrust_my_[4], thrust_mz_[4];
};

}  // namespace hrom
