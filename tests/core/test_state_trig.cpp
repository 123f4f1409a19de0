// StageTrigCache (core/state_trig.hpp): the sines and cosines it serves over many RK4
// steps, carried from step to step by the angle-addition series, stay within the bound
// its comment states (2e-15 absolute) of std::sin / std::cos.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "hrom/core/state_trig.hpp"

using namespace hrom;

namespace {

/// Largest |sin - std::sin|, |cos - std::cos| over the 11 angles of x.
double max_trig_error(const StateTrig& t, const State& x) {
  double e = 0.0;
  for (int k = 0; k < StateTrig::n; ++k) {
    const double a = StateTrig::angle(x, k);
    e = std::max({e, std::abs(t.s(k) - std::sin(a)), std::abs(t.c(k) - std::cos(a))});
  }
  return e;
}

}  // namespace

TEST_CASE("StageTrigCache stays within 2e-15 of sin/cos over long random walks", "[state_trig]") {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  StageTrigCache cache;
  State x = State::Zero();
  for (int k = 0; k < StateTrig::n; ++k) x(StateTrig::kIndex[k]) = 3.0 * u(rng);
  double worst = 0.0;
  for (int step = 0; step < 20000; ++step) {
    cache.new_step();
    // The step's four stages: the first at x, then three at small offsets.
    State s = x;
    for (int stage = 0; stage < 4; ++stage) {
      worst = std::max(worst, max_trig_error(cache.get(s), s));
      s = x;
      // Offsets for the long series (up to 4e-3 rad) and, every other step, the short one (4e-4).
      for (int k = 0; k < StateTrig::n; ++k) s(StateTrig::kIndex[k]) += (step % 2 ? 4e-3 : 4e-4) * u(rng);
    }
    // Steps of up to 5e-3 or 4e-4 rad, and now and then a jump past the series' range.
    const double h = step % 997 == 0 ? 0.5 : (step % 3 ? 4e-4 : 5e-3);
    for (int k = 0; k < StateTrig::n; ++k) x(StateTrig::kIndex[k]) += h * u(rng);
  }
  INFO("max absolute error " << worst);
  CHECK(worst < 2e-15);
}

TEST_CASE("StateTrig's pair layout: each diagonal pair's angles side by side", "[state_trig]") {
  for (int i = 0; i < 4; ++i) {
    CHECK(StateTrig::kIndex[StateTrig::phi(i)] == StateLayout::q_L + 3 * i);
    CHECK(StateTrig::kIndex[StateTrig::gamma(i)] == StateLayout::q_L + 3 * i + 1);
  }
  CHECK(StateTrig::phi(HL) == StateTrig::phi(FR) + 1);
  CHECK(StateTrig::phi(FL) == StateTrig::phi(HR) + 1);
  CHECK(StateTrig::gamma(HL) == StateTrig::gamma(FR) + 1);
  CHECK(StateTrig::gamma(FL) == StateTrig::gamma(HR) + 1);
  // Each pair starts at an even entry, so its two-lane load lies inside one packet of
  // two or four (a load across two packets' stores is not forwarded: pack.hpp).
  for (int i : {FR, HR}) {
    CHECK(StateTrig::phi(i) % 2 == 0);
    CHECK(StateTrig::gamma(i) % 2 == 0);
  }
  CHECK(StateTrig::kIndex[StateTrig::kYaw] == StateLayout::euler + 0);
  CHECK(StateTrig::kIndex[StateTrig::kPitch] == StateLayout::euler + 1);
  CHECK(StateTrig::kIndex[StateTrig::kRoll] == StateLayout::euler + 2);
}

TEST_CASE("StageTrigCache's first stage is exact sin/cos after a reset of the series", "[state_trig]") {
  StageTrigCache cache;
  State x = State::Zero();
  for (int k = 0; k < StateTrig::n; ++k) x(StateTrig::kIndex[k]) = 0.1 * (k + 1);
  cache.new_step();
  const StateTrig& t = cache.get(x);
  const StateTrig e = StateTrig::exact(x);
  for (int k = 0; k < StateTrig::n; ++k) {
    CHECK(t.s(k) == e.s(k));
    CHECK(t.c(k) == e.c(k));
  }
}
