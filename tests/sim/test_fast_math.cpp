// fast::exp, fast::expm1, fast::tanh (src/sim/fast_math.hpp) against long double references,
// to the bound the header states (relative error below 1e-15), and their two-lane
// forms against the scalar ones (bit for bit).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "sim/fast_math.hpp"  // private to the simulator (src/)

using namespace hrom;

namespace {

constexpr double kBound = 1e-15;  // the relative error fast_math.hpp states

double rel_err(double f, long double ref) { return ref == 0.0L ? std::abs(f) : double(fabsl((f - ref) / ref)); }

/// Arguments that cover the ranges: uniform on [lo, hi], and tiny ones of both signs.
std::vector<double> samples(double lo, double hi, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi), unit(-1.0, 1.0);
  std::vector<double> x;
  for (int i = 0; i < n; ++i) x.push_back(u(rng));
  for (int i = 0; i < n / 4; ++i) x.push_back(std::ldexp(unit(rng), -int(rng() % 60)));
  for (double v : {0.0, -0.0, 1e-300, -1e-300, 0.5 * M_LN2, -0.5 * M_LN2, M_LN2, -M_LN2, 1.0, -1.0})
    x.push_back(v);
  return x;
}

}  // namespace

TEST_CASE("fast::exp is exp to 1e-15 relative on [-708, 709]", "[fast_math]") {
  double worst = 0.0;
  for (double x : samples(-708.0, 709.0, 400000, 1)) worst = std::max(worst, rel_err(fast::exp(x), expl(x)));
  for (double x : samples(-40.0, 0.0, 200000, 2)) worst = std::max(worst, rel_err(fast::exp(x), expl(x)));
  // Both sides of the polynomial's range |x| <= 1/64.
  for (double x : samples(-0.05, 0.05, 200000, 9)) worst = std::max(worst, rel_err(fast::exp(x), expl(x)));
  INFO("max relative error " << worst);
  CHECK(worst < kBound);
  CHECK(fast::exp(0.0) == 1.0);
  // Below -708 the argument is clamped: a tiny positive number, as exp() is there.
  CHECK(fast::exp(-1000.0) > 0.0);
  CHECK(fast::exp(-1000.0) < 4e-308);
}

TEST_CASE("fast::expm1 is expm1 to 1e-15 relative, also for tiny arguments", "[fast_math]") {
  double worst = 0.0;
  for (double x : samples(-708.0, 709.0, 400000, 3)) worst = std::max(worst, rel_err(fast::expm1(x), expm1l(x)));
  for (double x : samples(-3.0, 3.0, 200000, 4)) worst = std::max(worst, rel_err(fast::expm1(x), expm1l(x)));
  INFO("max relative error " << worst);
  CHECK(worst < kBound);
}

TEST_CASE("fast::tanh is tanh to 1e-15 relative on all of R, odd, saturating at +-1", "[fast_math]") {
  double worst = 0.0;
  for (double x : samples(-30.0, 30.0, 400000, 5)) worst = std::max(worst, rel_err(fast::tanh(x), tanhl(x)));
  for (double x : samples(-2.0, 2.0, 200000, 6)) worst = std::max(worst, rel_err(fast::tanh(x), tanhl(x)));
  // Both sides of the polynomial's range |x| <= 1/8.
  for (double x : samples(-0.3, 0.3, 200000, 10)) worst = std::max(worst, rel_err(fast::tanh(x), tanhl(x)));
  INFO("max relative error " << worst);
  CHECK(worst < kBound);
  CHECK(fast::tanh(400.0) == 1.0);
  CHECK(fast::tanh(-1e6) == -1.0);
  CHECK(fast::tanh(1e-300) == 1e-300);
  CHECK(!std::signbit(fast::tanh(0.0)));
  CHECK(std::signbit(fast::tanh(-0.0)));
  for (double x : {0.01, 0.3, 2.0, 19.0}) CHECK(fast::tanh(-x) == -fast::tanh(x));
}

TEST_CASE("the two-lane exp and tanh equal the scalar ones bit for bit", "[fast_math]") {
  // Lanes on either side of the polynomials' ranges, in all four combinations.
  const std::vector<double> a = samples(-800.0, 800.0, 20000, 7), b = samples(-0.3, 0.3, 20000, 8);
  for (size_t i = 0; i < a.size(); ++i) {
    for (const Eigen::Array2d& x : {Eigen::Array2d(a[i], b[i]), Eigen::Array2d(b[i], a[i]),
                                   Eigen::Array2d(b[i], 0.1 * b[i]), Eigen::Array2d(a[i], 0.5 * a[i])}) {
      const Eigen::Array2d e = fast::exp(x), t = fast::tanh(x);
      REQUIRE(e(0) == fast::exp(x(0)));
      REQUIRE(e(1) == fast::exp(x(1)));
      REQUIRE(t(0) == fast::tanh(x(0)));
      REQUIRE(t(1) == fast::tanh(x(1)));
    }
  }
}
