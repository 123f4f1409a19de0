#pragma once
/// \file
/// The sines and cosines of a state's 11 angles (yaw, pitch, roll, and phi, gamma of
/// each leg): as libm calls, a large part of the cost of one dynamics evaluation.
/// `StateTrig::exact(x)` computes them; `StageTrigCache` serves the RK4 stages and
/// steps, whose states differ by small angles, with the angle-addition formulas and a
/// short series for the small differences (exact to round-off; a difference above
/// 1e-2 rad falls back to sin/cos).
#include <array>
#include <cmath>

#include "hrom/core/state.hpp"
#include "hrom/math/pack.hpp"

namespace hrom {

/// The sines and cosines of a state's 11 angles for scalar S, in the order the fast
/// path reads them.
template <class S> struct StateTrigTpl {
  /// Number of angles: yaw, pitch, roll and (phi, gamma) of four legs.
  static constexpr int n = 11;
  /// s(k), c(k): sine and cosine of angle k. k = 0..7: phi and gamma of the legs by
  /// diagonal pairs, phi(i) and gamma(i) below, so that a pair's two legs sit side by
  /// side (the fast path loads them as one Eigen::Array2d, and each such load lies
  /// inside one packet of four); then yaw, pitch, roll at kYaw, kPitch, kRoll. Entry 11
  /// pads the 11 angles to 3 packets of four or 6 of two (sin 0, cos 1).
  ///@{
  Eigen::Array<S, 12, 1> s, c;
  ///@}

  /// Index of leg i's phi and gamma: pair (FR, HL) at 0, 1 (phi) and 2, 3 (gamma), pair
  /// (HR, FL) at 4, 5 and 6, 7.
  ///@{
  static constexpr int pair_of(int i) { return (i == FR || i == HL) ? 0 : 1; }
  static constexpr int lane_of(int i) { return (i == FR || i == HR) ? 0 : 1; }
  static constexpr int phi(int i) { return 4 * pair_of(i) + lane_of(i); }
  static constexpr int gamma(int i) { return 2 + 4 * pair_of(i) + lane_of(i); }
  ///@}
  /// Index of the Z-Y-X Euler angles.
  ///@{
  static constexpr int kYaw = 8, kPitch = 9, kRoll = 10;
  ///@}

  /// Where angle k sits in the state vector.
  static constexpr std::array<int, n> kIndex = {
      StateLayout::q_L + 3 * FR + 0,   StateLayout::q_L + 3 * HL + 0,   StateLayout::q_L + 3 * FR + 1,
      StateLayout::q_L + 3 * HL + 1,   StateLayout::q_L + 3 * HR + 0,   StateLayout::q_L + 3 * FL + 0,
      StateLayout::q_L + 3 * HR + 1,   StateLayout::q_L + 3 * FL + 1,   StateLayout::euler + 0,
      StateLayout::euler + 1,          StateLayout::euler + 2};
  /// Angle k of state x [rad].
  static const S& angle(const StateVec<S>& x, int k) { return x(kIndex[k]); }
  /// All 11 by sin and cos of x's angles.
  static StateTrigTpl exact(const StateVec<S>& x) {
    using std::cos; using std::sin;
    StateTrigTpl t;
    for (int k = 0; k < n; ++k) {
      const S a = angle(x, k);
      t.s(k) = sin(a);
      t.c(k) = cos(a);
    }
    t.s(n) = S(0);
    t.c(n) = S(1);
    return t;
  }
};
/// The sines and cosines in doubles.
using StateTrig = StateTrigTpl<double>;

/// Per-step cache: call new_step() before each RK4 step, then get(x) at each stage.
///
/// Stage states of one step differ from the step's first by small angles d, so
/// sin(a0 + d), cos(a0 + d) come from the first stage's by the angle-addition
/// formulas with short series for sin d, cos d (truncation below 2e-18 for
/// |d| <= 1e-2; a larger d falls back to sin/cos). Consecutive steps are close too:
/// the first stage of a step comes the same way from the previous step's first
/// stage, and from sin/cos only every kExactEvery steps, which bounds the round-off
/// carried from step to step (test_state_trig.cpp: below 2e-15 absolute on random
/// walks of the angles; about 1e-16 is typical).
class StageTrigCache {
 public:
  /// Steps between exact sin/cos evaluations of the first stage.
  static constexpr int kExactEvery = 16;

  /// Start a new RK4 step: the next get() is its first stage.
  void new_step() { have_base_ = false; }

  /// The sines and cosines of stage state x; valid until the next call.
  const StateTrig& get(const State& x) {
    // The angles gathered in registers (pack4): rotate() reads them by packets.
    Angles a;
    constexpr const std::array<int, StateTrig::n>& i = StateTrig::kIndex;
    pack4(a.data(), x(i[0]), x(i[1]), x(i[2]), x(i[3]));
    pack4(a.data() + 4, x(i[4]), x(i[5]), x(i[6]), x(i[7]));
    pack4(a.data() + 8, x(i[8]), x(i[9]), x(i[10]), 0.0);  // the 12th entry pads
    if (!have_base_) {
      have_base_ = true;
      if (steps_since_exact_ < kExactEvery && have_previous_ && rotate(a, base_s_, base_c_)) {
        ++steps_since_exact_;
      } else {
        for (int k = 0; k < StateTrig::n; ++k) {
          base_s_(k) = std::sin(a(k));
          base_c_(k) = std::cos(a(k));
        }
        base_s_(StateTrig::n) = 0.0;
        base_c_(StateTrig::n) = 1.0;
        steps_since_exact_ = 1;
        have_previous_ = true;
      }
      base_angle_ = a;
      out_.s = base_s_;
      out_.c = base_c_;
      return out_;
    }
    if (!rotate(a, out_.s, out_.c))
      for (int k = 0; k < StateTrig::n; ++k)
        if (!(std::abs(a(k) - base_angle_(k)) <= kMaxSeries)) {
          out_.s(k) = std::sin(a(k));
          out_.c(k) = std::cos(a(k));
        }
    return out_;
  }

 private:
  using Angles = Eigen::Array<double, 12, 1>;
  static constexpr double kMaxSeries = 1e-2;    ///< largest |d| for the series
  static constexpr double kShortSeries = 5e-4;  ///< largest |d| for the shorter one

  /// (s, c) = sines and cosines of the angles `a` from the base's by the series; false
  /// when some |a - base angle| is above kMaxSeries (those entries are then to be
  /// recomputed). Eigen array expressions: two angles to a register.
  bool rotate(const Angles& a, Angles& s, Angles& c) const {
    constexpr double s3 = 1.0 / 6, s5 = 1.0 / 120;
    constexpr double c2 = 0.5, c4 = 1.0 / 24, c6 = 1.0 / 720;
    const Angles d = a - base_angle_;
    const Angles d2 = d * d;
    const double d2_max = d2.maxCoeff();
    Angles sd, cd;
    if (d2_max <= kShortSeries * kShortSeries) {
      // |d| <= 5e-4, the common case: sin d = d - d^3/6 (next term d^5/120 <= 3e-19),
      // cos d = 1 - d^2/2 + d^4/24 (next term d^6/720 <= 3e-23).
      sd = d * (1.0 - d2 * s3);
      cd = 1.0 - d2 * (c2 - d2 * c4);
    } else {
      // |d| <= 1e-2: sin d = d - d^3/6 + d^5/120 (next term d^7/5040 <= 2e-18),
      // cos d = 1 - d^2/2 + d^4/24 - d^6/720 (next term d^8/40320 <= 3e-21).
      sd = d * (1.0 - d2 * (s3 - d2 * s5));
      cd = 1.0 - d2 * (c2 - d2 * (c4 - d2 * c6));
    }
    const Angles s_new = base_s_ * cd + base_c_ * sd;
    c = base_c_ * cd - base_s_ * sd;
    s = s_new;  // s may be base_s_
    return !(d2_max > kMaxSeries * kMaxSeries);
  }

  bool have_base_ = false, have_previous_ = false;
  int steps_since_exact_ = 0;
  Angles base_s_ = Angles::Zero(), base_c_ = Angles::Zero(), base_angle_ = Angles::Zero();
  StateTrig out_;
};

}  // namespace hrom
