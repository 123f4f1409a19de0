#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "hrom/core/dynamics.hpp"
#include "hrom/integrators/rk4.hpp"
#include "hrom/math/autodiff.hpp"
#include "support/derivative_check.hpp"

using namespace hrom;

namespace {

/// A standing pose: legs straight down with length l, body at rest, level.
State standing_state(const Model& m, double z_body) {
  State x = State::Zero();
  pos(x) = Vec3<double>(0, 0, z_body);
  for (int i = 0; i < 4; ++i) leg(x, i) = Vec3<double>(0, 0, m.nominal_leg_length);
  return x;
}

/// Energy and world angular momentum of the body (legs massless).
double kinetic_energy(const Model& m, const State& x) {
  const Vec3<double> w = omega(x);
  return 0.5 * m.mass * vel(x).squaredNorm() + 0.5 * w.dot(m.inertia_B() * w);
}
Vec3<double> angular_momentum_W(const Model& m, const State& x) {
  return rotation_zyx<double>(euler(x)) * (m.inertia_B() * omega(x));
}

}  // namespace

TEST_CASE("free fall on terrain none follows z0 - g t^2 / 2 to round-off", "[dynamics]") {
  Model m;
  m.terrain.type = TerrainType::none;
  State x = standing_state(m, 2.0);
  vel(x) = Vec3<double>(0.3, -0.1, 0.5);
  const State x0 = x;
  const ThrustVec<double> T = ThrustVec<double>::Zero();
  const LegInputVec<double> uL = LegInputVec<double>::Zero();
  auto f = [&](const State& s, double, State& sd) { dynamics(m, s, uL, T, sd); };
  const double dt = 1e-3, t = rk4_integrate(f, 0.0, dt, 1000, x);
  const double g = 9.81;
  CHECK(t == Approx(1.0));
  CHECK(x(2) == Approx(2.0 + 0.5 * t - 0.5 * g * t * t).margin(1e-12));
  CHECK(x(0) == Approx(0.3 * t).margin(1e-12));
  CHECK(x(1) == Approx(-0.1 * t).margin(1e-12));
  CHECK(x(20) == Approx(0.5 - g * t).margin(1e-12));
  CHECK((euler(x) - euler(x0)).norm() == 0.0);
}

TEST_CASE("torque-free asymmetric body conserves energy and momentum at RK4's order", "[dynamics]") {
  Model m;
  m.terrain.type = TerrainType::none;
  m.gravity_W.setZero();
  Mat3<double> I;
  I << 0.03, 0.002, -0.001, 0.002, 0.05, 0.003, -0.001, 0.003, 0.08;
  m.set_inertia(I);
  State x0 = standing_state(m, 1.0);
  euler(x0) = Vec3<double>(0.1, 0.2, -0.3);
  omega(x0) = Vec3<double>(2.0, -1.0, 1.5);
  const ThrustVec<double> T = ThrustVec<double>::Zero();
  const LegInputVec<double> uL = LegInputVec<double>::Zero();
  auto f = [&](const State& s, double, State& sd) { dynamics(m, s, uL, T, sd); };
  const double E0 = kinetic_energy(m, x0);
  const Vec3<double> L0 = angular_momentum_W(m, x0);

  double errE[2], errL[2];
  const double dts[2] = {0.02, 0.01};
  for (int k = 0; k < 2; ++k) {
    State x = x0;
    const long n = std::lround(2.0 / dts[k]);
    rk4_integrate(f, 0.0, dts[k], n, x);
    REQUIRE(std::abs(x(4)) < 1.3);  // stayed clear of the Euler singularity
    errE[k] = std::abs(kinetic_energy(m, x) - E0);
    errL[k] = (angular_momentum_W(m, x) - L0).norm();
  }
  INFO("energy errors " << errE[0] << " -> " << errE[1] << ", momentum errors " << errL[0] << " -> "
                        << errL[1]);
  CHECK(errE[1] < 1e-5 * E0);
  CHECK(errL[1] < 1e-5 * L0.norm());
  CHECK(errE[0] / errE[1] > 12.0);
  CHECK(errE[0] / errE[1] < 22.0);
  CHECK(errL[0] / errL[1] > 12.0);
  CHECK(errL[0] / errL[1] < 22.0);
}

TEST_CASE("standing still on flat ground or a beam's top settles at m g / (4 k)", "[dynamics][ground]") {
  Model m;
  m.terrain.type = GENERATE(TerrainType::flat, TerrainType::beam);
  m.terrain.width = 0.10;  // the hips' width, 0.09 m, fits with 5 mm to spare
  State x = standing_state(m, m.nominal_leg_length);
  const ThrustVec<double> T = ThrustVec<double>::Zero();
  const JointVec<double> q0 = legs(x);
  auto f = [&](const State& s, double, State& sd) {
    const LegInputVec<double> uL = -400.0 * (legs(s) - q0) - 40.0 * legs_dot(s);
    dynamics(m, s, uL, T, sd);
  };
  rk4_integrate(f, 0.0, 1e-4, 15000, x);
  DynamicsData data;
  State xd;
  const LegInputVec<double> no_input = LegInputVec<double>::Zero();
  dynamics(m, x, no_input, T, xd, &data);
  const double mg = m.mass * 9.81;
  double fz = 0.0;
  for (int i = 0; i < 4; ++i) {
    REQUIRE(data.contacts[i].face == ContactFace::top);
    fz += data.contacts[i].force_W(2);
    CHECK(data.feet[i].p_W(2) == Approx(-mg / (4 * m.ground.stiffness)).epsilon(1e-6));
    CHECK(data.contacts[i].force_W.head<2>().norm() < 1e-9);
  }
  CHECK(fz == Approx(mg).epsilon(1e-8));
  CHECK(vel(x).norm() < 1e-8);
  CHECK(omega(x).norm() < 1e-8);
}

TEST_CASE("dynamics agree for double and AutoDiffScalar, and the AD Jacobian equals finite differences",
          "[dynamics][derivatives]") {
  HromDynamics dyn;
  dyn.model.terrain.type = TerrainType::flat;
  constexpr int nx = HromDynamics::nx, nu = HromDynamics::nu, nz = nx + nu;
  using ADS = AD<nz>;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> a(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    State x = State::Zero();
    for (int i = 0; i < nx; ++i) x(i) = 0.3 * a(rng);
    for (int i = 0; i < 4; ++i) leg(x, i)(2) = 0.45 + 0.05 * a(rng);
    // Low enough that some feet touch the ground, with speeds well clear of zero.
    x(2) = 0.40 + 0.04 * a(rng);
    Eigen::Matrix<double, nu, 1> u;
    for (int i = 0; i < nu; ++i) u(i) = (i < 12 ? 5.0 : 8.0 + 8.0 * a(rng)) * a(rng);

    Eigen::Matrix<double, nx, 1> xd;
    dyn(x, u, 0.0, xd);
    Eigen::Matrix<ADS, nx, 1> x_ad;
    Eigen::Matrix<ADS, nu, 1> u_ad;
    for (int i = 0; i < nx; ++i) x_ad(i) = ADS(x(i), nz, i);
    for (int i = 0; i < nu; ++i) u_ad(i) = ADS(u(i), nz, nx + i);
    Eigen::Matrix<ADS, nx, 1> xd_ad;
    dyn(x_ad, u_ad, ADS(0.0), xd_ad);
    Eigen::MatrixXd J(nx, nz);
    for (int i = 0; i < nx; ++i) {
      CHECK(xd_ad(i).value() == Approx(xd(i)).margin(1e-12));
      J.row(i) = xd_ad(i).derivatives().transpose();
    }
    Eigen::VectorXd z(nz);
    z << x, u;
    auto f = [&](const Eigen::VectorXd& zz, Eigen::VectorXd& y) {
      Eigen::Matrix<double, nx, 1> yy;
      dyn(Eigen::Matrix<double, nx, 1>(zz.head(nx)), Eigen::Matrix<double, nu, 1>(zz.tail(nu)), 0.0, yy);
      y = yy;
    };
    test::check_jacobian(f, z, J, 1e-6, "HROM dynamics Jacobian");
  }
}
