#include <catch2/catch.hpp>

#include "hrom/core/ground.hpp"

using namespace hrom;

TEST_CASE("Stribeck coefficient: static at rest, Coulomb when sliding", "[ground]") {
  const Ground g;
  CHECK(stribeck_coefficient(g, 0.0) == Approx(g.mu_static).margin(1e-15));
  CHECK(stribeck_coefficient(g, 100 * g.stribeck_velocity) == Approx(g.mu_coulomb).margin(1e-12));
  CHECK(stribeck_coefficient(g, -100 * g.stribeck_velocity) == Approx(g.mu_coulomb).margin(1e-12));
  // Monotone between the two for mu_static > mu_coulomb.
  CHECK(stribeck_coefficient(g, g.stribeck_velocity) < g.mu_static);
  CHECK(stribeck_coefficient(g, g.stribeck_velocity) > g.mu_coulomb);
}

TEST_CASE("friction opposes sliding on both axes", "[ground]") {
  const Ground g;
  Terrain flat;
  flat.type = TerrainType::flat;
  for (double vx : {-0.3, -0.01, 0.002, 0.05, 1.0})
    for (double vy : {-0.2, 0.0, 0.04}) {
      const auto c = ground_force(g, flat, Vec3<double>(0, 0, -0.002), Vec3<double>(vx, vy, 0));
      REQUIRE(c.in_contact);
      CHECK(c.force_W(0) * vx < 0);
      if (vy != 0) CHECK(c.force_W(1) * vy < 0);
      CHECK(c.force_W(2) == Approx(g.stiffness * 0.002));
      // Sliding fast: Coulomb times normal force plus viscous.
      if (std::abs(vx) >= 0.05)
        CHECK(std::abs(c.force_W(0)) ==
              Approx(g.mu_coulomb * c.force_W(2) * std::tanh(std::abs(vx) / g.smoothing) +
                     g.mu_viscous * std::abs(vx)).epsilon(1e-3));
    }
}

TEST_CASE("normal force: spring-damper below the surface, never pulling, zero above", "[ground]") {
  const Ground g;
  Terrain flat;
  flat.type = TerrainType::flat;
  flat.height = 0.1;
  auto c = ground_force(g, flat, Vec3<double>(0, 0, 0.101), Vec3<double>(0, 0, -1));
  CHECK_FALSE(c.in_contact);
  CHECK(c.force_W.norm() == 0.0);
  c = ground_force(g, flat, Vec3<double>(0, 0, 0.099), Vec3<double>(0, 0, -0.1));
  CHECK(c.force_W(2) == Approx(g.stiffness * 0.001 + g.damping * 0.1));
  // Leaving fast: -k z - d z_dot < 0 is clamped to zero.
  c = ground_force(g, flat, Vec3<double>(0, 0, 0.099), Vec3<double>(0, 0, 1.0));
  CHECK(c.force_W(2) == 0.0);
}

TEST_CASE("a foot over the beam's edge gets no force, on the beam it does", "[ground][terrain]") {
  const Ground g;
  Terrain beam;
  beam.type = TerrainType::beam;
  beam.width = 0.10;
  const Vec3<double> v = Vec3<double>::Zero();
  CHECK(ground_force(g, beam, Vec3<double>(1.0, 0.049, -0.01), v).force_W(2) > 0);
  CHECK(ground_force(g, beam, Vec3<double>(1.0, -0.049, -0.01), v).force_W(2) > 0);
  const auto off = ground_force(g, beam, Vec3<double>(1.0, 0.051, -0.01), v);
  CHECK_FALSE(off.in_contact);
  CHECK(off.force_W.norm() == 0.0);
  CHECK(ground_force(g, beam, Vec3<double>(1.0, -0.2, -0.3), v).force_W.norm() == 0.0);
  Terrain none;
  none.type = TerrainType::none;
  CHECK(ground_force(g, none, Vec3<double>(0, 0, -0.1), v).force_W.norm() == 0.0);
}
