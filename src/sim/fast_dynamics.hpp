#pragma once
/// \file
/// The HROM's x_dot = f(x, u_L, T) for double only, arranged for the simulator's inner
/// loop (hrom-walk makes four of these per RK4 step, 140 000 per default walk). Private
/// to the simulator (src/sim, not installed). The generic dynamics<S>() in
/// core/dynamics.hpp stays the reference and the only path for AD scalars; this one
/// computes the same equations with the same terms and differs from it by round-off
/// only: tests/sim/test_fast_dynamics.cpp checks it against the reference's own spread
/// under one-ulp changes of x (about 1e-12 relative, from the stiff friction) and 1e-11
/// relative, for every type of kTerrainTypes. Which face pushes a foot, a beam side's
/// depth and the EDFs' wrench come from the reference's own helpers
/// (Terrain::contact_face, Terrain::side_depth, thrust_wrench), so a terrain or thruster
/// change has one place to go. Why it is faster:
/// - the model's constants are copied once into plain scalars (reciprocals of the
///   mass, v_s and eps; the beam's half width; the EDFs' wrench rows), and the EDFs'
///   wrench can be given once for all stages of a step (ThrustLoad);
/// - a foot above the surface or off the beam costs its position only: its velocity,
///   needed by the ground alone, is not computed;
/// - the ground's exp and tanh are the inline ones of fast_math.hpp;
/// - the ground's torques are summed in world axes, sum (R r_i) x f_i, and turned into
///   body axes once, instead of R^T f_i per foot (R r_i is on the way to p_W anyway);
/// - J q_dot is formed from the leg's products directly (J has a zero and repeats);
/// - the legs go two at a time, one diagonal pair per Eigen::Array2d (SSE2 register);
///   a pair with both feet in the air, half the pairs in a swing, stops after the
///   feet's heights;
/// - x_dot is written by whole packets (pack4, hrom/math/pack.hpp), because the RK4
///   step reads it by packets at once (docs/performance.md, "Store-to-load
///   forwarding").
#include "fast_math.hpp"
#include "hrom/core/ground.hpp"
#include "hrom/core/model.hpp"
#include "hrom/core/state.hpp"
#include "hrom/core/state_trig.hpp"
#include "hrom/core/thrusters.hpp"
#include "hrom/math/pack.hpp"

namespace hrom {

/// The ground's constants as the double fast path (fast_dynamics.hpp) uses them:
/// reciprocals instead of divisions, mu_c - mu_s once.
struct GroundFast {
  /// k [N/m], d [N s/m], mu_c, mu_c - mu_s, mu_v [N s/m], 1/v_s [s/m] and 1/eps [s/m].
  ///@{
  double stiffness, damping, mu_coulomb, mu_drop, mu_viscous, inv_stribeck_velocity, inv_smoothing;
  ///@}
  /// The constants of `g`, rearranged.
  explicit GroundFast(const Ground& g)
      : stiffness(g.stiffness), damping(g.damping), mu_coulomb(g.mu_coulomb),
        mu_drop(g.mu_coulomb - g.mu_static), mu_viscous(g.mu_viscous),
        inv_stribeck_velocity(1.0 / g.stribeck_velocity), inv_smoothing(1.0 / g.smoothing) {}

  /// friction_force(g, v, u_z) [N] for sliding velocity v [m/s] and normal force u_z [N]:
  /// the same formula with fast::exp / fast::tanh and the reciprocals, so it equals
  /// friction_force to round-off (1e-14 relative; test_fast_dynamics.cpp).
  double friction(double v, double u_z) const {
    const double r = v * inv_stribeck_velocity;
    const double s = mu_coulomb - mu_drop * fast::exp(-(r * r));
    return -s * u_z * fast::tanh(v * inv_smoothing) - mu_viscous * v;
  }
  /// friction(v(j), u_z(j)) [N] for two feet or axes j = 0, 1 at once (they share one
  /// register in fast::exp / fast::tanh): exactly the two scalar calls.
  Eigen::Array2d friction(const Eigen::Array2d& v, const Eigen::Array2d& u_z) const {
    const Eigen::Array2d r = v * inv_stribeck_velocity;
    const Eigen::Array2d s = mu_coulomb - mu_drop * fast::exp(-(r * r));
    return -s * u_z * fast::tanh(v * inv_smoothing) - mu_viscous * v;
  }
  /// Normal force [N] for a foot at depth z < 0 [m] below the surface, sinking at z_dot.
  double normal(double z, double z_dot) const {
    const double u_z = -stiffness * z - damping * z_dot;
    return u_z < 0.0 ? 0.0 : u_z;  // the surface pushes, never pulls
  }
};


/// x_dot = f(x, u_L, T) of the HROM for double, fast: the simulator's path (see the file
/// comment for how it differs from dynamics<double>()).
class FastDynamics {
 public:
  /// Copies what it needs of `model`; a later change to the model is not seen.
  explicit FastDynamics(const Model& model)
      : ground_(model.ground), terrain_(model.terrain), thrusters_(model.thrusters), inv_mass_(1.0 / model.mass),
        gravity_(model.gravity_W), inertia_(model.inertia_B()), inertia_inv_(model.inertia_inv_B()),
        height_(model.terrain.height) {
    for (int pr = 0; pr < 2; ++pr)
      for (int a = 0; a < 3; ++a) hip_[pr][a] = Eigen::Array2d(model.hip_B[kPairs[pr][0]](a), model.hip_B[kPairs[pr][1]](a));
  }

  /// The EDFs' wrench at the CoM in body axes for forces T (4) [N], as thrust_wrench()
  /// (its f_x, f_y are zero): the same for every stage while T is held.
  struct ThrustLoad {
    /// f_z [N] and m_x, m_y, m_z [N m] of the EDFs at the CoM, body axes.
    ///@{
    double f_z, m_x, m_y, m_z;
    ///@}
  };
  /// The wrench of EDF forces T (4) [N]: thrust_wrench()'s.
  ThrustLoad thrust(const ThrustVec<double>& T) const {
    const Vec6<double> w = thrust_wrench(thrusters_, T);
    return ThrustLoad{w(2), w(3), w(4), w(5)};
  }

  /// x_dot (36) for state x (36), joint accelerations u_L (12) and EDF forces T (4) [N],
  /// given the sines and cosines `sc` of x's angles (state_trig.hpp): what
  /// dynamics<double>(model, x, u_L, T, xdot, nullptr, sc) returns, to round-off.
  void operator()(const State& x, const LegInputVec<double>& u_L, const ThrustVec<double>& T, State& xdot,
                  const StateTrig& sc) const {
    (*this)(x, u_L, thrust(T), xdot, sc);
  }

  /// The same with the EDFs' wrench `edf` = thrust(T) computed once for all stages.
  void operator()(const State& x, const LegInputVec<double>& u_L, const ThrustLoad& edf, State& xdot,
                  const StateTrig& sc) const {
    const double sy = sc.s(StateTrig::kYaw), cy = sc.c(StateTrig::kYaw), sp = sc.s(StateTrig::kPitch),
                 cp = sc.c(StateTrig::kPitch), sr = sc.s(StateTrig::kRoll), cr = sc.c(StateTrig::kRoll);
    // R_WB = Rz Ry Rx, as EulerTrig::rotation().
    const double R00 = cy * cp, R01 = cy * sp * sr - sy * cr, R02 = cy * sp * cr + sy * sr;
    const double R10 = sy * cp, R11 = sy * sp * sr + cy * cr, R12 = sy * sp * cr - cy * sr;
    const double R20 = -sp, R21 = cp * sr, R22 = cp * cr;
    const double px = x(0), py = x(1), pz = x(2);
    const double vx = x(18), vy = x(19), vz = x(20);
    const double wx = x(21), wy = x(22), wz = x(23);

    // The legs two at a time, one diagonal pair (which stand and swing together) per
    // Eigen::Array2d, so each operation below serves two legs.
    using A2 = Eigen::Array2d;
    A2 fx2 = A2::Zero(), fy2 = A2::Zero(), fz2 = A2::Zero();  // external force, world axes, per lane
    A2 mx2 = A2::Zero(), my2 = A2::Zero(), mz2 = A2::Zero();  // its torque about the CoM, world axes
    for (int pr = 0; pr < 2; ++pr) {
      const int i0 = kPairs[pr][0], i1 = kPairs[pr][1];
      const A2 l(x(StateLayout::q_L + 3 * i0 + 2), x(StateLayout::q_L + 3 * i1 + 2));
      // The pair's phi and gamma sit side by side in sc (StateTrig::phi, StateTrig::gamma).
      const A2 sphi = sc.s.segment<2>(4 * pr), cphi = sc.c.segment<2>(4 * pr);
      const A2 sgam = sc.s.segment<2>(2 + 4 * pr), cgam = sc.c.segment<2>(2 + 4 * pr);
      const A2 sc_ = sphi * cgam, cc_ = cphi * cgam;
      // r_B = hip + p_H, p_H = (-l sin(phi) cos(gamma), l sin(gamma), -l cos(phi) cos(gamma)).
      const A2 rx = hip_[pr][0] + -l * sc_, ry = hip_[pr][1] + l * sgam, rz = hip_[pr][2] + -l * cc_;
      // R r_B; the foot p_W = p + R r_B.
      const A2 qx = R00 * rx + R01 * ry + R02 * rz;
      const A2 qy = R10 * rx + R11 * ry + R12 * rz;
      const A2 qz = R20 * rx + R21 * ry + R22 * rz;
      const A2 foot_y = py + qy;
      const A2 z = (pz + qz) - height_;
      // The face that pushes each foot (lane j in bit j), by the terrain's own rule.
      int top = 0, side = 0;
      for (int j = 0; j < 2; ++j) {
        const ContactFace face = terrain_.contact_face(px + qx(j), foot_y(j), pz + qz(j));
        top |= int(face == ContactFace::top) << j;
        side |= int(face == ContactFace::side) << j;
      }
      if ((top | side) == 0) continue;  // both feet in the air: no force, no velocity needed
      const bool touch[2] = {(top & 1) != 0, (top & 2) != 0};
      const bool both = top == 3;
      // The feet's velocities v + R (w x r_B + J q_dot); J q_dot from the products above.
      const A2 pd(x(StateLayout::qd_L + 3 * i0), x(StateLayout::qd_L + 3 * i1));
      const A2 gd(x(StateLayout::qd_L + 3 * i0 + 1), x(StateLayout::qd_L + 3 * i1 + 1));
      const A2 ld(x(StateLayout::qd_L + 3 * i0 + 2), x(StateLayout::qd_L + 3 * i1 + 2));
      const A2 ss_ = sphi * sgam, cs_ = cphi * sgam;
      const A2 ux = (wy * rz - wz * ry) + (l * (ss_ * gd - cc_ * pd) - sc_ * ld);
      const A2 uy = (wz * rx - wx * rz) + (l * (cgam * gd) + sgam * ld);
      const A2 uz = (wx * ry - wy * rx) + (l * (sc_ * pd + cs_ * gd) - cc_ * ld);
      const A2 fvx = vx + (R00 * ux + R01 * uy + R02 * uz);
      const A2 fvy = vy + (R10 * ux + R11 * uy + R12 * uz);
      const A2 fvz = vz + (R20 * ux + R21 * uy + R22 * uz);
      // Ground: normal force (never pulling), friction on both axes; zero for a foot in the air.
      A2 u_z = -ground_.stiffness * z - ground_.damping * fvz;
      if (!both || u_z(0) < 0.0 || u_z(1) < 0.0)
        for (int j = 0; j < 2; ++j)
          if (!touch[j] || u_z(j) < 0.0) u_z(j) = 0.0;
      A2 gx = ground_.friction(fvx, u_z), gy = ground_.friction(fvy, u_z);
      if (!both)
        for (int j = 0; j < 2; ++j)
          if (!touch[j]) gx(j) = gy(j) = 0.0;
      for (int j = 0; j < 2; ++j) {
        if (!(side >> j & 1)) continue;
        // ground_force's side face: normal s e_y by the depth width/2 - s y, friction on x and z.
        double sgn = 1.0;
        const double depth = terrain_.side_depth(foot_y(j), sgn);  // sets sgn first
        const double u_n = ground_.normal(-depth, sgn * fvy(j));
        gx(j) = ground_.friction(fvx(j), u_n);
        gy(j) = sgn * u_n;
        u_z(j) = ground_.friction(fvz(j), u_n);
      }
      fx2 += gx; fy2 += gy; fz2 += u_z;
      mx2 += qy * u_z - qz * gy;
      my2 += qz * gx - qx * u_z;
      mz2 += qx * gy - qy * gx;
    }
    double fx = fx2.sum(), fy = fy2.sum(), fz = fz2.sum();
    const double mx = mx2.sum(), my = my2.sum(), mz = mz2.sum();
    // Torque into body axes, R^T m_W, plus the EDFs' torque; their force is along body z.
    const double mbx = (R00 * mx + R10 * my + R20 * mz) + edf.m_x;
    const double mby = (R01 * mx + R11 * my + R21 * mz) + edf.m_y;
    const double mbz = (R02 * mx + R12 * my + R22 * mz) + edf.m_z;
    fx += R02 * edf.f_z; fy += R12 * edf.f_z; fz += R22 * edf.f_z;

    // Rigid body: p_ddot = g + f / m, w_dot = I^-1 (m_B - w x (I w)).
    const Vec3<double> w(wx, wy, wz);
    const Vec3<double> Iw = inertia_ * w;
    const Vec3<double> w_dot = inertia_inv_ * (Vec3<double>(mbx, mby, mbz) - w.cross(Iw));

    // Phi_dot = E^-1 w_B, as EulerTrig::euler_rates().
    const double yaw_dot = (sr * wy + cr * wz) / cp;
    const double pitch_dot = cr * wy - sr * wz, roll_dot = wx + sp * yaw_dot;
    // x_dot = (v, Phi_dot, q_L_dot, p_ddot, w_dot, u_L), written by packets (pack4):
    // the RK4 step reads it by packets next.
    static_assert(StateLayout::euler == 3 && StateLayout::q_L == 6 && StateLayout::v_W == 18 &&
                      StateLayout::w_B == 21 && StateLayout::qd_L == 24,
                  "the packets below follow the state layout");
    double* o = xdot.data();
    pack4(o, vx, vy, vz, yaw_dot);
    pack4(o + 4, pitch_dot, roll_dot, x(24), x(25));
    pack4(o + 8, x(26), x(27), x(28), x(29));
    pack4(o + 12, x(30), x(31), x(32), x(33));
    pack4(o + 16, x(34), x(35), gravity_(0) + fx * inv_mass_, gravity_(1) + fy * inv_mass_);
    pack4(o + 20, gravity_(2) + fz * inv_mass_, w_dot(0), w_dot(1), w_dot(2));
    legs_dot(xdot) = u_L;
  }

 private:
  GroundFast ground_;
  Terrain terrain_;
  Thrusters thrusters_;
  double inv_mass_;
  Vec3<double> gravity_;
  Mat3<double> inertia_, inertia_inv_;
  double height_;
  /// The diagonal pairs: FR with HL, HR with FL.
  static constexpr int kPairs[2][2] = {{FR, HL}, {HR, FL}};
  Eigen::Array2d hip_[2][3];  ///< hip positions [pair][axis], one leg of the pair per entry
};

}  // namespace hrom
