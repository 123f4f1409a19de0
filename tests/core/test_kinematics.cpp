#include <catch2/catch.hpp>
#include <random>

#include "hrom/core/kinematics.hpp"
#include "hrom/core/rotations.hpp"
#include "support/derivative_check.hpp"

using namespace hrom;

TEST_CASE("Z-Y-X rotation is orthonormal and its Euler angles round-trip", "[rotations]") {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> ang(-3.0, 3.0), pitch(-1.5, 1.5);
  for (int k = 0; k < 200; ++k) {
    const Vec3<double> Phi(ang(rng), pitch(rng), ang(rng));
    const Mat3<double> R = rotation_zyx(Phi);
    CHECK((R.transpose() * R - Mat3<double>::Identity()).norm() < 1e-14);
    CHECK(R.determinant() == Approx(1.0).margin(1e-14));
    const Mat3<double> R_ref = rot_z(Phi(0)) * rot_y(Phi(1)) * rot_x(Phi(2));
    CHECK((R - R_ref).norm() < 1e-14);
    CHECK((euler_zyx(R) - Phi).norm() < 1e-12);
  }
}

TEST_CASE("Euler-rate matrix gives the body angular velocity of R_dot = R skew(w_B)", "[rotations]") {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> ang(-1.2, 1.2);
  for (int k = 0; k < 50; ++k) {
    const Vec3<double> Phi(ang(rng), ang(rng), ang(rng)), Phi_dot(ang(rng), ang(rng), ang(rng));
    const double h = 1e-6;
    const Mat3<double> R_dot = (rotation_zyx<double>(Phi + h * Phi_dot) - rotation_zyx<double>(Phi - h * Phi_dot)) / (2 * h);
    const Mat3<double> W = rotation_zyx(Phi).transpose() * R_dot;  // skew(w_B)
    const Vec3<double> w_fd(W(2, 1), W(0, 2), W(1, 0));
    const EulerTrig<double> trig(Phi);
    CHECK((trig.euler_rate_matrix() * Phi_dot - w_fd).norm() < 1e-8);
    CHECK((trig.euler_rates(trig.euler_rate_matrix() * Phi_dot) - Phi_dot).norm() < 1e-12);
  }
}

TEST_CASE("attitude error is zero at the reference and about the small rotation", "[rotations]") {
  const Mat3<double> R0 = rotation_zyx(Vec3<double>(0.3, -0.2, 0.1));
  CHECK(attitude_error(R0, R0).norm() < 1e-15);
  const Vec3<double> e = attitude_error<double>(R0, R0 * rot_x(0.01) * rot_y(-0.02));
  CHECK(e(0) == Approx(0.01).epsilon(1e-3));
  CHECK(e(1) == Approx(-0.02).epsilon(1e-3));
  CHECK(std::abs(e(2)) < 1e-3);
}

TEST_CASE("leg forward kinematics matches Ry(phi) Rx(gamma) [0,0,-l]", "[kinematics]") {
  const Vec3<double> q(0.3, -0.2, 0.45);
  const Vec3<double> p_ref = rot_y(q(0)) * rot_x(q(1)) * Vec3<double>(0, 0, -q(2));
  CHECK((leg_forward_kinematics(q) - p_ref).norm() < 1e-15);
  // phi > 0 puts the foot behind the hip, gamma > 0 to the robot's left.
  CHECK(leg_forward_kinematics(Vec3<double>(0.2, 0, 0.5))(0) < 0);
  CHECK(leg_forward_kinematics(Vec3<double>(0, 0.2, 0.5))(1) > 0);
}

TEST_CASE("leg Jacobian equals finite differences", "[kinematics][derivatives]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> a(-1.0, 1.0), len(0.25, 0.55);
  for (int k = 0; k < 20; ++k) {
    const Vec3<double> q(a(rng), a(rng), len(rng));
    Vec3<double> p;
    Mat3<double> J;
    leg_kinematics(q, p, J);
    CHECK((p - leg_forward_kinematics(q)).norm() < 1e-15);
    auto f = [](const Eigen::VectorXd& qq, Eigen::VectorXd& y) { y = leg_forward_kinematics<double>(qq); };
    test::check_jacobian(f, q, J, 1e-8, "leg Jacobian");
  }
}


TEST_CASE("joint rates: J q_dot is the foot's velocity, and q_ddot its acceleration", "[kinematics][derivatives]") {
  // Along a joint path q(t) with known q_dot, q_ddot: the foot's v = J q_dot and
  // a = J q_ddot + J_dot q_dot (J_dot by central differences of J along the path) must
  // give those joint rates back.
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> a(-1.0, 1.0), len(0.25, 0.55);
  for (int k = 0; k < 50; ++k) {
    const Vec3<double> q(a(rng), 0.8 * a(rng), len(rng)), qd(a(rng), a(rng), 0.3 * a(rng)),
        qdd(5.0 * a(rng), 5.0 * a(rng), a(rng));
    Vec3<double> p, p_shifted;
    Mat3<double> J, Jp, Jm;
    leg_kinematics(q, p, J);
    const double h = 1e-6;
    leg_kinematics(Vec3<double>(q + h * qd), p_shifted, Jp);
    leg_kinematics(Vec3<double>(q - h * qd), p_shifted, Jm);
    const Vec3<double> v = J * qd, acc = J * qdd + (Jp - Jm) / (2.0 * h) * qd;
    Vec3<double> qd_out, qdd_out;
    leg_joint_rates(p, v, acc, qd_out, qdd_out);  // the foot at p_H(q)
    CHECK((qd_out - qd).norm() < 1e-12 * (1.0 + qd.norm()));
    CHECK((qdd_out - qdd).norm() < 1e-7 * (1.0 + qdd.norm()));
    // J^-1 v by an LU solve, the general way.
    CHECK((qd_out - J.partialPivLu().solve(v)).norm() < 1e-12 * (1.0 + qd.norm()));
  }
}
TEST_CASE("inverse kinematics round-trips over the reachable workspace", "[kinematics]") {
  const LegLimits lim;
  int n = 0;
  for (double phi = -lim.phi_max + 0.01; phi < lim.phi_max; phi += 0.1)
    for (double gamma = -lim.gamma_max + 0.01; gamma < lim.gamma_max; gamma += 0.1)
      for (double l = lim.length_min + 0.01; l < lim.length_max; l += 0.05) {
        const Vec3<double> q(phi, gamma, l);
        const IkResult r = leg_inverse_kinematics(leg_forward_kinematics(q), lim);
        REQUIRE(r.reachable());
        CHECK((r.q - q).norm() < 1e-12);
        ++n;
      }
  CHECK(n > 1000);
}

TEST_CASE("inverse kinematics reports unreachable feet and why", "[kinematics]") {
  const LegLimits lim;
  CHECK(leg_inverse_kinematics(Vec3<double>(0, 0, -0.05), lim).status == IkStatus::too_short);
  CHECK(leg_inverse_kinematics(Vec3<double>(0, 0, -0.9), lim).status == IkStatus::too_long);
  CHECK(leg_inverse_kinematics(Vec3<double>(-0.45, 0, -0.1), lim).status == IkStatus::phi_out_of_range);
  CHECK(leg_inverse_kinematics(Vec3<double>(0, 0.45, -0.2), lim).status == IkStatus::gamma_out_of_range);
}

TEST_CASE("foot velocity is the time derivative of foot position", "[kinematics][derivatives]") {
  Model model;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> a(-0.5, 0.5);
  State x = State::Zero();
  for (int i = 0; i < 36; ++i) x(i) = a(rng);
  for (int i = 0; i < 4; ++i) leg(x, i)(2) = 0.45;
  const double h = 1e-6;
  for (int i = 0; i < 4; ++i) {
    // Advance the positions along their rates: p, Phi by (v, Phi_dot), q_L by q_L_dot.
    const Vec3<double> Phi_dot = EulerTrig<double>(euler(x)).euler_rates(omega(x));
    State xp = x, xm = x;
    pos(xp) += h * vel(x); pos(xm) -= h * vel(x);
    euler(xp) += h * Phi_dot; euler(xm) -= h * Phi_dot;
    legs(xp) += h * legs_dot(x); legs(xm) -= h * legs_dot(x);
    const Vec3<double> v_fd =
        (foot_kinematics(model, xp, i).p_W - foot_kinematics(model, xm, i).p_W) / (2 * h);
    CHECK((foot_kinematics(model, x, i).v_W - v_fd).norm() < 1e-8);
    // The position-only helper is the same point.
    CHECK((foot_position_W(model, x, rotation_zyx<double>(euler(x)), i) - foot_kinematics(model, x, i).p_W).norm() <
          1e-15);
  }
}

TEST_CASE("the reach test without trigonometry never accepts a foot the inverse kinematics refuses",
          "[kinematics]") {
  LegLimits limits;
  limits.length_min = 0.2;
  limits.length_max = 0.6;
  limits.phi_max = 1.2;
  limits.gamma_max = 0.8;
  const LegReachTest test(limits);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0), tiny(-1e-8, 1e-8);
  int accepted = 0, refused_inside = 0;
  for (int k = 0; k < 200000; ++k) {
    // Joints around and on every limit, then a foot a hair away from there.
    Vec3<double> q(1.3 * u(rng), 0.9 * u(rng), 0.4 + 0.25 * u(rng));
    if (k % 4 == 1) q(0) = (u(rng) > 0 ? 1.0 : -1.0) * limits.phi_max;
    if (k % 4 == 2) q(1) = (u(rng) > 0 ? 1.0 : -1.0) * limits.gamma_max;
    if (k % 4 == 3) q(2) = u(rng) > 0 ? limits.length_max : limits.length_min;
    const Vec3<double> p = leg_forward_kinematics(q) + Vec3<double>(tiny(rng), tiny(rng), tiny(rng));
    const bool ok = leg_inverse_kinematics(p, limits).reachable();
    if (test.surely_ok(p)) {
      ++accepted;
      if (!ok) FAIL("accepted a foot the IK refuses: " << p.transpose());
    } else if (ok && k % 4 == 0) {
      ++refused_inside;
    }
  }
  CHECK(accepted > 40000);  // the shortcut does serve the interior
  CHECK(refused_inside < 200);  // and sends back only feet near a limit
  LegLimits wide = limits;
  wide.phi_max = 2.0;  // beyond 90 degrees: the tangent test does not hold, so it is off
  CHECK_FALSE(LegReachTest(wide).surely_ok(Vec3<double>(0.0, 0.0, -0.4)));
}
