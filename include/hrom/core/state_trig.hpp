#pragma once
/// The sines and cosines of a state's 11 angles (yaw, pitch, roll, and phi, gamma of
/// each leg): most of the cost of one dynamics evaluation. `StateTrig::exact(x)`
/// computes them; `StageTrigCache` serves the four stages of one RK4 step, whose
/// states differ by small angles, with one set of sin/cos calls per step and the
/// angle-addition formulas with a short series for the small differences (exact to
/// round-off; a difference above 1e-2 rad falls back to sin/cos).
#include <array>
#include <cmath>

#include "hrom/core/state.hpp"

namespace hrom {

template <class S> struct SinCos {
  S s, c;
};

template <class S> struct StateTrigTpl {
  static constexpr int n = 11;
  /// Index k of the angles: 0..2 yaw, pitch, roll; 3 + 2 i phi of leg i; 4 + 2 i gamma of leg i.
  std::array<SinCos<S>, n> sc;

  /// Where angle k sits in the state vector.
  static constexpr std::array<int, n> kIndex = {
      StateLayout::euler + 0, StateLayout::euler + 1, StateLayout::euler + 2,
      StateLayout::q_L + 0,   StateLayout::q_L + 1,   StateLayout::q_L + 3,
      StateLayout::q_L + 4,   StateLayout::q_L + 6,   StateLayout::q_L + 7,
      StateLayout::q_L + 9,   StateLayout::q_L + 10};
  static const S& angle(const StateVec<S>& x, int k) { return x(kIndex[k]); }
  static StateTrigTpl exact(const StateVec<S>& x) {
    using std::cos; using std::sin;
    StateTrigTpl t;
    for (int k = 0; k < n; ++k) {
      const S a = angle(x, k);
      t.sc[k] = {sin(a), cos(a)};
    }
    return t;
  }
};
using StateTrig = StateTrigTpl<double>;

/// Per-step cache: call new_step() before each RK4 step, then get(x) at each stage.
class StageTrigCache {
 public:
  void new_step() { have_base_ = false; }

  const StateTrig& get(const State& x) {
    if (!have_base_) {
      base_ = StateTrig::exact(x);
      for (int k = 0; k < StateTrig::n; ++k) base_angle_[k] = StateTrig::angle(x, k);
      have_base_ = true;
      return base_;
    }
    for (int k = 0; k < StateTrig::n; ++k) {
      const double a = StateTrig::angle(x, k), d = a - base_angle_[k];
      if (std::abs(d) > 1e-2) {
        current_.sc[k] = {std::sin(a), std::cos(a)};
        continue;
      }
      // sin(a0 + d), cos(a0 + d) with Taylor series for sin d, cos d in Horner form,
      // multiplications only (truncation below 1e-23 for |d| <= 1e-2).
      constexpr double s3 = 1.0 / 6, s5 = 1.0 / 120, s7 = 1.0 / 5040;
      constexpr double c2 = 0.5, c4 = 1.0 / 24, c6 = 1.0 / 720, c8 = 1.0 / 40320;
      const double d2 = d * d;
      const double sd = d * (1.0 - d2 * (s3 - d2 * (s5 - d2 * s7)));
      const double cd = 1.0 - d2 * (c2 - d2 * (c4 - d2 * (c6 - d2 * c8)));
      const SinCos<double>& b = base_.sc[k];
      current_.sc[k] = {b.s * cd + b.c * sd, b.c * cd - b.s * sd};
    }
    return current_;
  }

 private:
  bool have_base_ = false;
  StateTrig base_, current_;
  std::array<double, StateTrig::n> base_angle_{};
};

}  // namespace hrom
