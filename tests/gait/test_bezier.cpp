#include <catch2/catch.hpp>
#include <random>

#include "hrom/gait/bezier.hpp"

using namespace hrom;

namespace {
Bezier7 random_curve(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  Bezier7 b;
  for (auto& p : b.control) p = Vec3<double>(u(rng), u(rng), u(rng));
  return b;
}
}  // namespace

TEST_CASE("Bezier curve interpolates its end points with the end tangents 6 (P1 - P0)", "[gait][bezier]") {
  const Bezier7 b = random_curve(1);
  CHECK((b.evaluate(0.0).p - b.control[0]).norm() < 1e-15);
  CHECK((b.evaluate(1.0).p - b.control[6]).norm() < 1e-15);
  CHECK((b.evaluate(0.0).dp - 6.0 * (b.control[1] - b.control[0])).norm() < 1e-13);
  CHECK((b.evaluate(1.0).dp - 6.0 * (b.control[6] - b.control[5])).norm() < 1e-13);
  CHECK((b.evaluate(0.0).ddp - 30.0 * (b.control[2] - 2.0 * b.control[1] + b.control[0])).norm() < 1e-12);
}

TEST_CASE("Bezier derivatives equal finite differences of the curve", "[gait][bezier][derivatives]") {
  const Bezier7 b = random_curve(2);
  const double h = 1e-5;
  for (double s : {0.1, 0.33, 0.5, 0.8, 0.97}) {
    const CurvePoint c = b.evaluate(s);
    const Vec3<double> dp_fd = (b.evaluate(s + h).p - b.evaluate(s - h).p) / (2 * h);
    const Vec3<double> ddp_fd = (b.evaluate(s + h).dp - b.evaluate(s - h).dp) / (2 * h);
    CHECK((c.dp - dp_fd).norm() < 1e-8);
    CHECK((c.ddp - ddp_fd).norm() < 1e-7);
  }
}

TEST_CASE("equally spaced control points give a straight line at constant speed", "[gait][bezier]") {
  Bezier7 b;
  for (int k = 0; k < 7; ++k) b.control[k] = Vec3<double>(0.1 * k, -0.05 * k, 0.0);
  for (double s : {0.0, 0.2, 0.7, 1.0}) {
    const CurvePoint c = b.evaluate(s);
    CHECK((c.p - Vec3<double>(0.6 * s, -0.3 * s, 0)).norm() < 1e-14);
    CHECK((c.dp - Vec3<double>(0.6, -0.3, 0)).norm() < 1e-13);
    CHECK(c.ddp.norm() < 1e-12);
  }
}
