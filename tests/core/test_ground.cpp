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
  // 0.5 mm deep, 1 mm from the edge: nearer the top than the side, so the top carries it.
  CHECK(ground_force(g, beam, Vec3<double>(1.0, 0.049, -0.0005), v).force_W(2) > 0);
  CHECK(ground_force(g, beam, Vec3<double>(1.0, -0.049, -0.0005), v).force_W(2) > 0);
  const auto off = ground_force(g, beam, Vec3<double>(1.0, 0.051, -0.01), v);
  CHECK_FALSE(off.in_contact);
  CHECK(off.force_W.norm() == 0.0);
  CHECK(ground_force(g, beam, Vec3<double>(1.0, -0.2, -0.3), v).force_W.norm() == 0.0);
  Terrain none;
  none.type = TerrainType::none;
  CHECK(ground_force(g, none, Vec3<double>(0, 0, -0.1), v).force_W.norm() == 0.0);
}

TEST_CASE("a foot below the beam's top that meets its side is pushed sideways, never up", "[ground][terrain]") {
  const Ground g;
  Terrain beam;
  beam.type = TerrainType::beam;
  beam.width = 0.05;
  beam.depth = 0.15;
  // The case: a foot 0.137 m below the top, 0.1 mm inside the edge, moving inward.
  for (double side : {1.0, -1.0}) {
    const Vec3<double> p(0.3, side * 0.0249, -0.137);
    const Vec3<double> v(0.02, -side * 0.05, -0.01);  // sliding in, forward and down
    const FootContact<double> c = ground_force(g, beam, p, v);
    REQUIRE(c.in_contact);
    CHECK(c.face == ContactFace::side);
    // Normal force: k depth + d depth_rate along the outward normal, depth 1e-4 m.
    const double u_n = g.stiffness * 1e-4 + g.damping * 0.05;
    CHECK(c.force_W(1) == Approx(side * u_n).epsilon(1e-9));
    // Friction on the face's tangents x and z oppose the sliding, by the same law.
    CHECK(c.force_W(0) == Approx(friction_force(g, v(0), u_n)).epsilon(1e-12));
    CHECK(c.force_W(2) == Approx(friction_force(g, v(2), u_n)).epsilon(1e-12));
    CHECK(c.force_W(2) > 0.0);  // friction against sinking, far below the m g the top would give
    CHECK(c.force_W(2) < 0.6 * u_n + g.mu_viscous * 0.01 + 1e-12);
  }
  // Leaving the side fast: the side pushes, never pulls.
  const FootContact<double> leaving =
      ground_force(g, beam, Vec3<double>(0.0, 0.0249, -0.05), Vec3<double>(0.0, 1.0, 0.0));
  CHECK(leaving.face == ContactFace::side);
  CHECK(leaving.force_W(1) == 0.0);
  // Below the sides' depth there is nothing, inside the footprint or not.
  CHECK_FALSE(ground_force(g, beam, Vec3<double>(0.0, 0.0, -0.151), Vec3<double>(Vec3<double>::Zero())).in_contact);
  CHECK(beam.contact_face(0.0, 0.0, -0.149) == ContactFace::side);  // nearer a side (0.025) than the top
  // The nearest face decides: depth under the top against the distance to the side.
  CHECK(beam.contact_face(0.0, 0.020, -0.0049) == ContactFace::top);
  CHECK(beam.contact_face(0.0, 0.020, -0.0051) == ContactFace::side);
  CHECK(beam.contact_face(0.0, 0.026, -0.001) == ContactFace::none);
  CHECK(beam.contact_face(0.0, 0.0, 0.0) == ContactFace::none);  // on the surface, not in it
}

TEST_CASE("a flat ground has no sides: a foot deep in it is pushed up", "[ground][terrain]") {
  const Ground g;
  Terrain flat;
  flat.type = TerrainType::flat;
  flat.depth = 0.01;  // used by beam only
  const FootContact<double> c = ground_force(g, flat, Vec3<double>(0.0, 5.0, -0.2), Vec3<double>(Vec3<double>::Zero()));
  CHECK(c.face == ContactFace::top);
  CHECK(c.force_W(2) == Approx(g.stiffness * 0.2));
}
