// The simulator's double fast path (src/sim/fast_dynamics.hpp, with GroundFast) against
// the generic reference dynamics<double>() / ground_force(): the same numbers to
// round-off on random states with feet on and off the ground and the beam.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "hrom/core/dynamics.hpp"
#include "sim/fast_dynamics.hpp"  // the simulator's private fast path (src/)

using namespace hrom;

namespace {

/// A random state near standing: some feet in the ground, some above it, some off the
/// beam, all moving.
State random_state(const Model& m, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State x = State::Zero();
  pos(x) = Vec3<double>(0.3 * u(rng), 0.04 * u(rng), m.nominal_leg_length - 0.003 + 0.01 * u(rng));
  euler(x) = Vec3<double>(0.3 * u(rng), 0.1 * u(rng), 0.1 * u(rng));
  for (int i = 0; i < 4; ++i) leg(x, i) = Vec3<double>(0.3 * u(rng), 0.15 * u(rng), m.nominal_leg_length + 0.01 * u(rng));
  vel(x) = Vec3<double>(0.2 * u(rng), 0.05 * u(rng), 0.05 * u(rng));
  omega(x) = Vec3<double>(0.5 * u(rng), 0.5 * u(rng), 0.2 * u(rng));
  for (int k = 0; k < 12; ++k) legs_dot(x)(k) = 0.5 * u(rng);
  return x;
}

/// Largest |a - b| / (1 + |b|) over the entries.
double max_rel_diff(const State& a, const State& b) {
  return ((a - b).array().abs() / (1.0 + b.array().abs())).maxCoeff();
}

}  // namespace

// The stiff friction (d tanh(v / eps) / dv = 1 / eps = 100 s/m) makes x_dot sensitive to
// the last bit of the feet's velocities, so "to round-off" is measured against the
// reference's own spread: dynamics<double> at x and at x with every entry moved by one
// ulp. The fast path must stay within a few times that spread (and 1e-11 relative).
TEST_CASE("FastDynamics equals dynamics<double> to round-off", "[fast_dynamics]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // Every terrain type (a type added to kTerrainTypes is checked here at once), and the
  // beam once more with its sides only 8 mm deep, so that some feet are below them.
  std::vector<std::pair<TerrainType, bool>> cases;  // (type, shallow)
  for (const auto& type_name : kTerrainTypes) cases.emplace_back(type_name.first, false);
  cases.emplace_back(TerrainType::beam, true);
  for (const auto& [type, shallow] : cases) {
    Model m;
    m.terrain.type = type;
    m.terrain.height = 0.002;
    if (shallow) m.terrain.depth = 0.008;
    Mat3<double> I;  // a full inertia, so no term hides behind a zero
    I << 0.03, 0.002, -0.001, 0.002, 0.07, 0.003, -0.001, 0.003, 0.08;
    m.set_inertia(I);
    const FastDynamics fast(m);
    int feet_in_contact = 0, feet_total = 0, feet_on_side = 0;
    double worst = 0.0, spread = 0.0;
    for (int n = 0; n < 2000; ++n) {
      const State x = random_state(m, rng);
      LegInputVec<double> uL;
      for (int k = 0; k < 12; ++k) uL(k) = 50.0 * u(rng);
      ThrustVec<double> T;
      for (int k = 0; k < 4; ++k) T(k) = 10.0 + 9.0 * u(rng);
      State ref, got, got_load;
      DynamicsData data;
      dynamics<double>(m, x, uL, T, ref, &data);
      fast(x, uL, T, got, StateTrig::exact(x));
      fast(x, uL, fast.thrust(T), got_load, StateTrig::exact(x));
      for (const auto& c : data.contacts) {
        feet_in_contact += c.in_contact;
        feet_on_side += c.face == ContactFace::side;
      }
      feet_total += 4;
      worst = std::max(worst, max_rel_diff(got, ref));
      State x_ulp = x, ref_ulp;
      for (int k = 0; k < x.size(); ++k) x_ulp(k) = std::nextafter(x(k), 2.0 * x(k));
      dynamics<double>(m, x_ulp, uL, T, ref_ulp);
      spread = std::max(spread, max_rel_diff(ref_ulp, ref));
      REQUIRE(got_load == got);  // the ThrustLoad overload is the same arithmetic
    }
    INFO("terrain " << to_string(type) << (shallow ? " (shallow)" : "") << ": " << feet_in_contact << " of " << feet_total
                    << " feet in contact, " << feet_on_side << " on a side, max relative difference " << worst
                    << ", the reference's one-ulp spread " << spread);
    CHECK(worst <= 4.0 * spread + 1e-15);
    CHECK(worst < 1e-11);
    if (type == TerrainType::beam) CHECK(feet_on_side > feet_total / 400);  // the sides are covered too
    else CHECK(feet_on_side == 0);
    if (type == TerrainType::none) CHECK(feet_in_contact == 0);
    else if (shallow) CHECK(feet_in_contact > feet_total / 20);  // many feet are below the sides
    else {
      CHECK(feet_in_contact > feet_total / 10);     // both cases well covered
      CHECK(feet_in_contact < 4 * feet_total / 5);
    }
  }
}

TEST_CASE("GroundFast's friction and normal force equal ground_force to 1e-14", "[fast_dynamics][ground]") {
  Ground g;
  g.mu_static = 0.7;
  g.stribeck_velocity = 0.02;
  const GroundFast gf(g);
  Terrain flat;
  flat.type = TerrainType::flat;
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int n = 0; n < 100000; ++n) {
    const double scale = std::pow(10.0, -4.0 + 4.0 * (0.5 + 0.5 * u(rng)));  // |v| from 1e-4 to 1 m/s
    const Vec3<double> p(0.0, 0.0, -0.004 * (0.5 + 0.5 * u(rng)));
    const Vec3<double> v(scale * u(rng), scale * u(rng), 0.05 * u(rng));
    const FootContact<double> c = ground_force(g, flat, p, v);
    REQUIRE(c.in_contact);
    const double u_z = gf.normal(p(2), v(2));
    REQUIRE(u_z == c.force_W(2));
    const Eigen::Array2d f = gf.friction(Eigen::Array2d(v(0), v(1)), Eigen::Array2d(u_z, u_z));
    for (int a = 0; a < 2; ++a) {
      const double ref = c.force_W(a);
      worst = std::max(worst, std::abs(f(a) - ref) / (std::abs(ref) + 1e-300));
      REQUIRE(f(a) == gf.friction(v(a), u_z));  // two lanes = the scalar call
    }
  }
  INFO("max relative difference " << worst);
  CHECK(worst < 1e-14);
}
