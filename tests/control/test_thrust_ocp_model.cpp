#include <catch2/catch.hpp>
#include <random>

#include "hrom/control/thrust_ocp_model.hpp"
#include "hrom/io/config.hpp"
#include "hrom/sim/walk.hpp"
#include "support/derivative_check.hpp"

using namespace hrom;

TEST_CASE("smooth ground tends to the hard ground as the smoothing widths vanish", "[ground][smooth]") {
  const Ground g;
  Terrain beam;
  GroundSmoothing sm;
  sm.penetration = 1e-7;
  sm.force = 1e-6;
  sm.edge = 1e-7;
  sm.friction = g.smoothing;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> y(-0.08, 0.08), z(-0.004, 0.002), v(-0.2, 0.2);
  int compared = 0;
  for (int k = 0; k < 500; ++k) {
    const Vec3<double> p(0.3, y(rng), z(rng)), vel(v(rng), v(rng), v(rng));
    if (std::abs(std::abs(p(1)) - 0.05) < 1e-4 || std::abs(p(2)) < 1e-5) continue;  // away from the switches
    const Vec3<double> hard = ground_force(g, beam, p, vel).force_W;
    const Vec3<double> soft = smooth_ground_force(g, sm, beam, p, vel);
    CHECK((hard - soft).norm() < 1e-4 * (1.0 + hard.norm()));
    ++compared;
  }
  CHECK(compared > 400);
}

TEST_CASE("thrust OCP model: AD Jacobian equals finite differences", "[control][derivatives]") {
  const Config cfg;
  const TrotGait gait = make_gait(cfg);
  const JointTrajectoryTable table(gait, 3.5);
  ThrustOcpModel f;
  f.model = cfg.model;
  f.legs = &table;
  constexpr int nx = ThrustOcpModel::nx, nu = ThrustOcpModel::nu, nz = nx + nu + 1;
  using ADS = AD<nz>;
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> a(-1, 1);
  for (int trial = 0; trial < 8; ++trial) {
    Eigen::VectorXd z(nz);
    z << 0.01 * a(rng), 0.005 * a(rng), 0.4675 + 0.001 * a(rng), 0.02 * a(rng), 0.02 * a(rng), 0.02 * a(rng),
        0.1 + 0.02 * a(rng), 0.01 * a(rng), 0.01 * a(rng), 0.1 * a(rng), 0.1 * a(rng), 0.1 * a(rng),
        1.0 + 0.05 * a(rng), 10.0 + a(rng), 0.3 * a(rng), 0.3 * a(rng), 0.01 * a(rng), 0.2 + 3.0 * std::abs(a(rng));
    Eigen::Matrix<ADS, nx, 1> x_ad, xd_ad;
    Eigen::Matrix<ADS, nu, 1> u_ad;
    for (int i = 0; i < nx; ++i) x_ad(i) = ADS(z(i), nz, i);
    for (int i = 0; i < nu; ++i) u_ad(i) = ADS(z(nx + i), nz, nx + i);
    f(x_ad, u_ad, ADS(z(nz - 1), nz, nz - 1), xd_ad);
    Eigen::MatrixXd J(nx, nz);
    for (int i = 0; i < nx; ++i) J.row(i) = xd_ad(i).derivatives().transpose();
    auto fd = [&](const Eigen::VectorXd& zz, Eigen::VectorXd& y) {
      Eigen::Matrix<double, nx, 1> xd;
      f(Eigen::Matrix<double, nx, 1>(zz.head(nx)), Eigen::Matrix<double, nu, 1>(zz.segment(nx, nu)), zz(nz - 1), xd);
      y = xd;
    };
    // The smooth contact bends on a 0.5 mm scale, so central differences with a 6e-6 m
    // step carry a relative truncation error of about (6e-6 / 5e-4)^2 = 1.4e-4.
    test::check_jacobian(fd, z, J, 5e-4, "thrust OCP model Jacobian");
  }
}

TEST_CASE("thrust OCP model agrees with the full HROM dynamics when the legs follow the gait", "[control]") {
  Config cfg;
  const TrotGait gait = make_gait(cfg);
  const JointTrajectoryTable table(gait, 3.5);
  ThrustOcpModel f;
  f.model = cfg.model;
  f.legs = &table;
  f.smoothing.penetration = 1e-7;
  f.smoothing.force = 1e-6;
  f.smoothing.edge = 1e-7;
  f.smoothing.friction = cfg.model.ground.smoothing;
  // A state of the PD walk, its legs exactly on the table at a sample time (k ms).
  for (double t : {0.8, 1.6, 2.35}) {
    State x = initial_state(cfg);
    x(2) = 0.4675;
    vel(x) = Vec3<double>(0.1, 0.0, 0.0);
    Eigen::Matrix<double, 12, 1> q, dq;
    table.evaluate(t, q, dq);
    legs(x) = q;
    legs_dot(x) = dq;
    const Vec4<double> wrench(10.0, 0.1, -0.05, 0.0);
    const Vec4<double> T = wrench_to_forces(cfg.model.thrusters) * wrench;
    State xd;
    const LegInputVec<double> uL = LegInputVec<double>::Zero();
    dynamics<double>(cfg.model, x, uL, T, xd);
    Eigen::Matrix<double, 13, 1> xb, xbd;
    xb << pos(x), euler(x), vel(x), omega(x), 1.0;
    f(xb, Eigen::Matrix<double, 4, 1>(wrench), t, xbd);
    CHECK((xbd.segment<3>(6) - vel(xd)).norm() < 1e-3 * (1.0 + vel(xd).norm()));
    CHECK((xbd.segment<3>(9) - omega(xd)).norm() < 1e-3 * (1.0 + omega(xd).norm()));
    CHECK((xbd.segment<3>(3) - euler(xd)).norm() < 1e-12);
  }
}
