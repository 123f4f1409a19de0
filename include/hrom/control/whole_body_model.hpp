#pragma once
/// \file
/// The whole-body plan's model (docs/whole_body.md): the full HROM x_dot = f(x, u_L, T)
/// of dynamics.hpp, 36 states in its layout (state.hpp), controls u = (u_L (12) joint
/// accelerations, T (4) EDF forces [N]), with the optimizer's smooth ground
/// (smooth_ground.hpp) in place of the simulator's hard one; and the feet's positions
/// and velocities as path rows, on which the trot's contact schedule becomes bounds.
///
/// Derivatives. The point z = (x, u, t) has 53 entries, more than one Dual2 holds
/// (collocation::kMaxDual2Directions). But mu^T f is a sum of terms that each read few of
/// them: one per leg (its ground force and moment: the body's pose and rates and the
/// leg's own 6 joint states, 17 entries), one for the body (Euler rates, EDF wrench,
/// gyroscopic torque: 10 entries), and linear terms (p_dot = v, q_dot, q_ddot = u_L)
/// whose Hessian is zero. hessian() takes each term's exact Hessian by Dual2 in its own
/// directions, through the same templated functions operator() sums; the feet's path
/// rows likewise, one leg at a time. The Jacobian is forward AD through operator().
#include <array>

#include "hrom/core/dynamics.hpp"
#include "hrom/core/kinematics.hpp"
#include "hrom/core/smooth_ground.hpp"
#include "hrom/math/dual2.hpp"

namespace hrom {

namespace whole_body {
/// Sizes: states, controls (u_L then T), and the point z = (x, u, t).
///@{
inline constexpr int kNx = StateLayout::nx;
inline constexpr int kNu = StateLayout::nu_legs + StateLayout::n_thrusters;
inline constexpr int kNz = kNx + kNu + 1;
///@}
/// Offset of the EDF forces in u.
inline constexpr int kThrust = StateLayout::nu_legs;
/// Path rows per leg: the foot's world y and height h above the top face, its world x
/// and y velocities (the slip while it stands), and y - h, -y - h (|y| plus the depth,
/// against the beam's half width: which face the ground's law pushes with).
inline constexpr int kFootRows = 6;
/// Path rows of the four feet.
inline constexpr int kPathRows = 4 * kFootRows;
/// Entries of z one leg's terms read: p_y, p_z, Phi (3), the leg's q (3), v_W (3), w_B
/// (3) and the leg's q_dot (3); ascending.
inline std::array<int, 17> leg_inputs(int leg) {
  const int q = StateLayout::q_L + 3 * leg, qd = StateLayout::qd_L + 3 * leg;
  return {1, 2, 3, 4, 5, q, q + 1, q + 2, 18, 19, 20, 21, 22, 23, qd, qd + 1, qd + 2};
}
/// Entries of z the body's terms read: Phi (3), w_B (3), T (4).
inline constexpr std::array<int, 10> kBodyInputs = {3, 4, 5, 21, 22, 23, 48, 49, 50, 51};

/// Adds the Hessian of s = fun(z) (a scalar) in the directions `inputs` (K entries of z,
/// the others held constant) into H (kNz x kNz, both triangles). fun takes the point as
/// Eigen::Matrix<Dual2<K>, kNz, 1>.
template <int K, class Fun>
void add_hessian_in(const Fun& fun, const Eigen::Matrix<double, kNz, 1>& z, const std::array<int, K>& inputs,
                    Eigen::Matrix<double, kNz, kNz>& H) {
  using D = Dual2<K>;
  Eigen::Matrix<D, kNz, 1> zz;
  for (int i = 0; i < kNz; ++i) zz(i) = D(z(i));
  for (int a = 0; a < K; ++a) zz(inputs[static_cast<std::size_t>(a)]).seed(a);
  const D s = fun(zz);
  const double* h = s.packed_hessian();
  if (h == nullptr) return;
  int k = 0;
  for (int a = 0; a < K; ++a)
    for (int b = 0; b <= a; ++b, ++k) {
      const int i = inputs[static_cast<std::size_t>(a)], j = inputs[static_cast<std::size_t>(b)];
      H(i, j) += h[k];
      if (i != j) H(j, i) += h[k];
    }
}
}  // namespace whole_body

/// One foot in the world: its offset r_B from the CoM (body axes), position p_W and
/// velocity v_W (world) [m, m/s].
template <class S>
struct WholeBodyFoot {
  Vec3<S> r_B;  ///< from the CoM, body axes [m]
  Vec3<S> p_W;  ///< position, world [m]
  Vec3<S> v_W;  ///< velocity, world [m/s]
};

/// The HROM with smooth ground as a collocation dynamics functor, x (36), u = (u_L, T)
/// (16); time-invariant.
struct WholeBodyOcpModel {
  /// State and control sizes.
  ///@{
  static constexpr int nx = whole_body::kNx;
  static constexpr int nu = whole_body::kNu;
  ///@}
  /// The robot; its ground constants are used through `smoothing`.
  Model model;
  /// The widths of the smooth ground's switches.
  GroundSmoothing smoothing;

  /// Foot `leg` of state x (36, any scalar) with R = R_WB of x's Euler angles.
  template <class S, class X>
  WholeBodyFoot<S> foot(const X& x, const Mat3<S>& R, int leg) const {
    using std::cos;
    using std::sin;
    const int q0 = StateLayout::q_L + 3 * leg, qd0 = StateLayout::qd_L + 3 * leg;
    Vec3<S> p_H;
    Mat3<S> J;
    leg_kinematics<S>(x(q0 + 2), sin(x(q0)), cos(x(q0)), sin(x(q0 + 1)), cos(x(q0 + 1)), p_H, J);
    WholeBodyFoot<S> f;
    for (int k = 0; k < 3; ++k) f.r_B(k) = S(model.hip_B[leg](k)) + p_H(k);
    const Vec3<S> p(x(0), x(1), x(2)), v(x(18), x(19), x(20)), w(x(21), x(22), x(23));
    const Vec3<S> qd(x(qd0), x(qd0 + 1), x(qd0 + 2));
    f.p_W = p + R * f.r_B;
    f.v_W = v + R * (w.cross(f.r_B) + J * qd);
    return f;
  }

  /// Leg `leg`'s ground force f_W (world) [N] and its moment m_B about the CoM (body
  /// axes) [N m], for state x (36) with R = R_WB.
  template <class S, class X>
  void leg_wrench(const X& x, const Mat3<S>& R, int leg, Vec3<S>& f_W, Vec3<S>& m_B) const {
    const WholeBodyFoot<S> ft = foot<S>(x, R, leg);
    const GroundTpl<S> ground = model.ground.template cast<S>();
    f_W = smooth_ground_force(ground, smoothing, model.terrain, ft.p_W, ft.v_W);
    m_B = ft.r_B.cross(R.transpose() * f_W);
  }

  /// The body's terms besides the legs for state x (36) and EDF forces T (4): the Euler
  /// rates, the EDFs' force (world) and torque (body axes), the gyroscopic torque
  /// -w x I w.
  template <class S, class X, class T4>
  void body_terms(const X& x, const T4& T, const Mat3<S>& R, Vec3<S>& euler_rates, Vec3<S>& f_W,
                  Vec3<S>& m_B) const {
    const Vec3<S> Phi(x(3), x(4), x(5)), w(x(21), x(22), x(23));
    const EulerTrig<S> trig(Phi);
    euler_rates = trig.euler_rates(w);
    S fz(0.0), mx(0.0), my(0.0), mz(0.0);
    const Thrusters& th = model.thrusters;
    for (int i = 0; i < 4; ++i) {
      fz += T(i);
      mx += S(th.position_B[i](1)) * T(i);
      my -= S(th.position_B[i](0)) * T(i);
      mz += S(th.spin(i) * th.torque_coefficient) * T(i);
    }
    f_W = R.col(2) * fz;
    const Mat3<double>& I = model.inertia_B();
    Vec3<S> Iw;
    for (int k = 0; k < 3; ++k) Iw(k) = S(I(k, 0)) * w(0) + S(I(k, 1)) * w(1) + S(I(k, 2)) * w(2);
    m_B = Vec3<S>(mx, my, mz) - w.cross(Iw);
  }

  /// x_dot (36) for x (36), u = (u_L (12), T (4)) and time t (unused) [s].
  template <class S>
  void operator()(const Eigen::Matrix<S, nx, 1>& x, const Eigen::Matrix<S, nu, 1>& u, const S& /*t*/,
                  Eigen::Matrix<S, nx, 1>& xdot) const {
    const Mat3<S> R = rotation_zyx<S>(Vec3<S>(x(3), x(4), x(5)));
    Vec3<S> rates, f_W, m_B;
    const Eigen::Matrix<S, 4, 1> T = u.template tail<4>();
    body_terms<S>(x, T, R, rates, f_W, m_B);
    for (int i = 0; i < 4; ++i) {
      Vec3<S> f, m;
      leg_wrench<S>(x, R, i, f, m);
      f_W += f;
      m_B += m;
    }
    const Mat3<double>& I_inv = model.inertia_inv_B();
    const S inv_m(1.0 / model.mass);
    for (int k = 0; k < 3; ++k) {
      xdot(k) = x(18 + k);
      xdot(3 + k) = rates(k);
      xdot(18 + k) = S(model.gravity_W(k)) + f_W(k) * inv_m;
      xdot(21 + k) = S(I_inv(k, 0)) * m_B(0) + S(I_inv(k, 1)) * m_B(1) + S(I_inv(k, 2)) * m_B(2);
    }
    for (int k = 0; k < 12; ++k) {
      xdot(StateLayout::q_L + k) = x(StateLayout::qd_L + k);
      xdot(StateLayout::qd_L + k) = u(k);
    }
  }

  /// The Hessian H (53 x 53, both triangles) of mu^T f in z = (x, u, t) at x (36), u
  /// (16), t, for weights mu (36): the legs' and the body's terms each in their own
  /// directions (see the file comment); the linear rows add nothing.
  void hessian(const Eigen::Matrix<double, nx, 1>& x, const Eigen::Matrix<double, nu, 1>& u, double t,
               const Eigen::Matrix<double, nx, 1>& mu, Eigen::Matrix<double, whole_body::kNz, whole_body::kNz>& H) const {
    using namespace whole_body;
    Eigen::Matrix<double, kNz, 1> z;
    z << x, u, t;
    H.setZero();
    const Vec3<double> mu_v = mu.segment<3>(18) / model.mass;
    const Vec3<double> mu_w = model.inertia_inv_B().transpose() * mu.segment<3>(21);
    const Vec3<double> mu_rates = mu.segment<3>(3);
    for (int i = 0; i < 4; ++i) {
      add_hessian_in<17>(
          [&](const auto& zz) {
            using S = typename std::decay_t<decltype(zz)>::Scalar;
            const Mat3<S> R = rotation_zyx<S>(Vec3<S>(zz(3), zz(4), zz(5)));
            Vec3<S> f, m;
            leg_wrench<S>(zz, R, i, f, m);
            return S(f.dot(mu_v.cast<S>()) + m.dot(mu_w.cast<S>()));
          },
          z, leg_inputs(i), H);
    }
    add_hessian_in<10>(
        [&](const auto& zz) {
          using S = typename std::decay_t<decltype(zz)>::Scalar;
          const Mat3<S> R = rotation_zyx<S>(Vec3<S>(zz(3), zz(4), zz(5)));
          const Eigen::Matrix<S, 4, 1> T = zz.template segment<4>(nx + kThrust);
          Vec3<S> rates, f, m;
          body_terms<S>(zz, T, R, rates, f, m);
          return S(rates.dot(mu_rates.cast<S>()) + f.dot(mu_v.cast<S>()) + m.dot(mu_w.cast<S>()));
        },
        z, kBodyInputs, H);
  }
};

/// The feet as path rows g (24): per leg FR HR FL HL, the foot's world y [m], its
/// height h above the terrain's top face [m], its world x and y velocities [m/s], and
/// y - h, -y - h [m]. The contact schedule is their bounds knot by knot
/// (whole_body_ocp.hpp).
struct WholeBodyFeet {
  /// The model whose feet these are (its kinematics, terrain height).
  WholeBodyOcpModel model;

  /// Rows of one leg for state x (36) with R = R_WB.
  template <class S, class X>
  Eigen::Matrix<S, whole_body::kFootRows, 1> leg_rows(const X& x, const Mat3<S>& R, int leg) const {
    const WholeBodyFoot<S> f = model.foot<S>(x, R, leg);
    Eigen::Matrix<S, whole_body::kFootRows, 1> g;
    const S h = f.p_W(2) - S(model.model.terrain.height);
    g << f.p_W(1), h, f.v_W(0), f.v_W(1), f.p_W(1) - h, -f.p_W(1) - h;
    return g;
  }
  /// g (24) at x (36), u (16, unused).
  template <class X, class U, class G>
  void operator()(const X& x, const U& /*u*/, G& g) const {
    using S = typename G::Scalar;
    const Mat3<S> R = rotation_zyx<S>(Vec3<S>(S(x(3)), S(x(4)), S(x(5))));
    for (int i = 0; i < 4; ++i) g.template segment<whole_body::kFootRows>(whole_body::kFootRows * i) = leg_rows<S>(x, R, i);
  }
  /// The Hessian H (53 x 53) of w^T g (w: 24) at x (36), u (16), one leg at a time.
  void hessian(const Eigen::Matrix<double, whole_body::kNx, 1>& x, const Eigen::Matrix<double, whole_body::kNu, 1>& u,
               const Eigen::VectorXd& w, Eigen::Matrix<double, whole_body::kNz, whole_body::kNz>& H) const {
    using namespace whole_body;
    Eigen::Matrix<double, kNz, 1> z;
    z << x, u, 0.0;
    H.setZero();
    for (int i = 0; i < 4; ++i) {
      const Eigen::Matrix<double, kFootRows, 1> wi = w.segment<kFootRows>(kFootRows * i);
      if (wi.isZero(0.0)) continue;
      add_hessian_in<17>(
          [&](const auto& zz) {
            using S = typename std::decay_t<decltype(zz)>::Scalar;
            const Mat3<S> R = rotation_zyx<S>(Vec3<S>(zz(3), zz(4), zz(5)));
            return S(leg_rows<S>(zz, R, i).dot(wi.cast<S>()));
          },
          z, leg_inputs(i), H);
    }
  }
};

}  // namespace hrom
