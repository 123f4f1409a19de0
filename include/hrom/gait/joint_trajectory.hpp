#pragma once
/// \file
/// The gait's joint references as a table in gait time, evaluable for any scalar:
/// the thrust optimizer differentiates the leg motion with respect to time (and so
/// to t_f) through the same cubic Hermite interpolant the table stores. Past its end
/// the table repeats its last gait cycle, as the gait itself does (TrotGait::foot), so
/// a horizon that reaches past the walk sees the legs walk on, not stop.
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "hrom/core/state.hpp"
#include "hrom/gait/trot_gait.hpp"
#include "hrom/math/autodiff.hpp"

namespace hrom {

/// The twelve joints' references sampled in gait time, with a cubic Hermite
/// interpolant between samples (see the file comment).
class JointTrajectoryTable {
 public:
  JointTrajectoryTable() = default;
  /// Samples gait.joints() every `step` seconds of gait time over [0, duration], or
  /// over two gait cycles if that is longer (the last cycle must lie past every first
  /// touch-down to be a period of the gait).
  JointTrajectoryTable(const TrotGait& gait, double duration, double step = 1e-3)
      : step_(step), period_(gait.cycle_time()), serial_(next_serial()) {
    if (!(step > 0.0) || !(duration > 0.0))
      throw std::invalid_argument("JointTrajectoryTable: step and duration must be > 0");
    const long n = static_cast<long>(std::ceil(std::max(duration, 2.0 * period_) / step));
    q_.resize(n + 1);
    q_dot_.resize(n + 1);
    for (long k = 0; k <= n; ++k) {
      for (int i = 0; i < 4; ++i) {
        const JointReference r = gait.joints(i, k * step);
        q_[k].segment<3>(3 * i) = r.q;
        q_dot_[k].segment<3>(3 * i) = r.q_dot;
      }
    }
  }

  /// The sampling step in gait time [s].
  double step() const { return step_; }
  /// Which sampling this table holds: a number no other sampled table in the process has
  /// had, kept by its copies (they hold the same samples); 0 for an empty table. The
  /// tables never change after they are sampled, so (serial, s) names a value of
  /// taylor(s): the thrust model memoizes its legs by it (cached_leg_taylor).
  std::uint64_t serial() const { return serial_; }
  /// The gait cycle the table repeats past its end [s].
  double period() const { return period_; }
  /// How far s [s] is shifted back to land in the table: 0 inside it, whole periods past
  /// its end.
  double wrap_shift(double s) const {
    const double end = duration();
    return s < end ? 0.0 : period_ * (std::floor((s - end) / period_) + 1.0);
  }
  /// Taylor coefficients of the interpolant at gait time s [s]: q(s + d) = sum_k c[k] d^k
  /// exactly for |d| inside s's cubic piece (k = 0..3; 12 joints each). Before s = 0
  /// q is held at its first sample (c[1..3] = 0), as evaluate() holds it.
  void taylor(double s, std::array<JointVec<double>, 4>& c) const {
    const long last = static_cast<long>(q_.size()) - 1;
    s -= wrap_shift(s);
    if (!(s > 0.0)) {
      c[0] = q_[0];
      c[1].setZero();
      c[2].setZero();
      c[3].setZero();
      return;
    }
    const long k = std::min(last - 1, static_cast<long>(s / step_));
    const double u = (s - static_cast<double>(k) * step_) / step_, u2 = u * u;
    const double h = step_;
    for (int j = 0; j < 12; ++j) {
      const double q0 = q_[k](j), q1 = q_[k + 1](j);
      const double v0 = h * q_dot_[k](j), v1 = h * q_dot_[k + 1](j);
      // p(u) = q0 + v0 u + a u^2 + b u^3 on this piece.
      const double a = -3.0 * q0 - 2.0 * v0 + 3.0 * q1 - v1;
      const double b = 2.0 * q0 + v0 - 2.0 * q1 + v1;
      c[0](j) = q0 + u * (v0 + u * (a + u * b));
      c[1](j) = (v0 + 2.0 * a * u + 3.0 * b * u2) / h;
      c[2](j) = (a + 3.0 * b * u) / (h * h);
      c[3](j) = b / (h * h * h);
    }
  }
  /// The gait time the samples cover [s].
  double duration() const { return step_ * static_cast<double>(q_.size() - 1); }

  /// Joints q(s) and their rates dq/ds (12 each) at gait time s [s], by the cubic
  /// Hermite interpolant of the samples (C1 in s); held constant before s = 0 and
  /// repeating the last gait cycle past the table's end.
  template <class S>
  void evaluate(const S& s_in, Eigen::Matrix<S, 12, 1>& q, Eigen::Matrix<S, 12, 1>& q_dot) const {
    const S s = s_in - S(wrap_shift(value(s_in)));
    const double sv = value(s);
    const long last = static_cast<long>(q_.size()) - 1;
    if (!(sv > 0.0)) {
      q = q_[0].template cast<S>();
      q_dot.setZero();
      return;
    }
    const long k = std::min(last - 1, static_cast<long>(sv / step_));
    const S u = (s - S(k * step_)) / step_;
    const S u2 = u * u, u3 = u2 * u;
    const S h00 = S(2) * u3 - S(3) * u2 + S(1), h10 = u3 - S(2) * u2 + u;
    const S h01 = S(-2) * u3 + S(3) * u2, h11 = u3 - u2;
    const S d00 = (S(6) * u2 - S(6) * u) / step_, d10 = (S(3) * u2 - S(4) * u + S(1)) / step_;
    const S d01 = (S(-6) * u2 + S(6) * u) / step_, d11 = (S(3) * u2 - S(2) * u) / step_;
    for (int j = 0; j < 12; ++j) {
      const double q0 = q_[k](j), q1 = q_[k + 1](j);
      const double v0 = step_ * q_dot_[k](j), v1 = step_ * q_dot_[k + 1](j);
      q(j) = h00 * q0 + h10 * v0 + h01 * q1 + h11 * v1;
      q_dot(j) = d00 * q0 + d10 * v0 + d01 * q1 + d11 * v1;
    }
  }

 private:
  static std::uint64_t next_serial() {
    static std::atomic<std::uint64_t> last{0};
    return ++last;
  }
  double step_ = 1e-3;
  double period_ = 0.0;
  std::uint64_t serial_ = 0;
  std::vector<JointVec<double>> q_, q_dot_;
};

}  // namespace hrom
