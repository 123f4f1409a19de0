#include <catch2/catch.hpp>
#include <random>

#include "hrom/core/thrusters.hpp"

using namespace hrom;

TEST_CASE("thrust wrench is A T and pushes along body +z", "[thrusters]") {
  const Thrusters th;
  const ThrustVec<double> T(1.0, 2.0, 3.0, 4.0);
  const Vec6<double> w = thrust_wrench(th, T);
  CHECK(w(0) == 0.0);
  CHECK(w(1) == 0.0);
  CHECK(w(2) == Approx(10.0));
  const Vec4<double> w4(w(2), w(3), w(4), w(5));
  CHECK((th.allocation_matrix() * T - w4).norm() < 1e-14);
  // Left EDFs (FL, HL at y > 0) make positive roll torque, front ones negative pitch.
  CHECK(thrust_wrench(th, ThrustVec<double>(0, 0, 1, 1))(3) > 0);
  CHECK(thrust_wrench(th, ThrustVec<double>(1, 0, 1, 0))(4) < 0);
}

TEST_CASE("allocation reproduces a feasible wrench exactly", "[thrusters]") {
  const Thrusters th;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> f(0.5, th.max_force - 0.5);
  for (int k = 0; k < 100; ++k) {
    const Vec4<double> T(f(rng), f(rng), f(rng), f(rng));
    const Vec4<double> w = th.allocation_matrix() * T;
    const Allocation a = allocate_thrust(th, w);
    CHECK_FALSE(a.saturated);
    CHECK((a.forces_N - T).norm() < 1e-10);
    CHECK((a.achieved - w).norm() < 1e-10);
  }
}

TEST_CASE("allocation keeps every force in bounds and roll/pitch first when infeasible", "[thrusters]") {
  const Thrusters th;
  const double Tmax = th.max_force;
  SECTION("too much lift: lift is cut, roll and pitch still met") {
    const Allocation a = allocate_thrust(th, Vec4<double>(100.0, 0.3, -0.2, 0.0));
    CHECK(a.saturated);
    CHECK(a.roll_pitch_met);
    CHECK(a.achieved(1) == Approx(0.3).margin(1e-9));
    CHECK(a.achieved(2) == Approx(-0.2).margin(1e-9));
    // The most lift these torques leave: FL = HL = Tmax, FR = Tmax - 1, HR = Tmax - 2.
    CHECK(a.achieved(0) == Approx(4 * Tmax - 3.0).margin(0.01));
    CHECK((a.forces_N.array() >= 0.0).all());
    CHECK((a.forces_N.array() <= Tmax).all());
  }
  SECTION("negative lift with a roll wish: roll met, lift as low as it goes") {
    const Allocation a = allocate_thrust(th, Vec4<double>(-5.0, 0.5, 0.0, 0.0));
    CHECK(a.saturated);
    CHECK(a.roll_pitch_met);
    CHECK(a.achieved(1) == Approx(0.5).margin(1e-9));
    CHECK((a.forces_N.array() >= 0.0).all());
    CHECK(a.achieved(0) == Approx(0.5 / 0.1).margin(1e-6));  // two left EDFs, nothing else
  }
  SECTION("roll torque beyond reach: saturates at the most the EDFs make") {
    const Allocation a = allocate_thrust(th, Vec4<double>(20.0, 10.0, 0.0, 0.0));
    CHECK(a.saturated);
    CHECK_FALSE(a.roll_pitch_met);
    CHECK((a.forces_N.array() >= -1e-12).all());
    CHECK((a.forces_N.array() <= Tmax + 1e-12).all());
    CHECK(a.achieved(1) == Approx(2 * Tmax * 0.1).margin(1e-6));
  }
  SECTION("random wishes never leave the bounds") {
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> fz(-20, 120), m(-6, 6), mz(-1, 1);
    for (int k = 0; k < 200; ++k) {
      const Allocation a = allocate_thrust(th, Vec4<double>(fz(rng), m(rng), m(rng), mz(rng)));
      CHECK((a.forces_N.array() >= -1e-12).all());
      CHECK((a.forces_N.array() <= Tmax + 1e-12).all());
      CHECK((th.allocation_matrix() * a.forces_N - a.achieved).norm() < 1e-9);
    }
  }
}
