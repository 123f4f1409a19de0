#pragma once
/// \file
/// Bezier curves of any degree in R^3, with first and second derivatives in the
/// curve parameter s in [0, 1]. The gait uses degree 6 (7 control points).
#include <array>

#include "hrom/math/types.hpp"

namespace hrom {

/// A point on a curve and its derivatives with respect to s.
struct CurvePoint {
  Vec3<double> p = Vec3<double>::Zero();    ///< B(s)
  Vec3<double> dp = Vec3<double>::Zero();   ///< dB/ds
  Vec3<double> ddp = Vec3<double>::Zero();  ///< d^2B/ds^2
};

/// A Bezier curve in R^3 with N control points (degree N - 1), s in [0, 1].
template <int N>
struct Bezier {
  static_assert(N >= 3, "a Bezier curve with two derivatives needs at least 3 control points");
  std::array<Vec3<double>, N> control;  ///< control points P_0 .. P_{N-1}

  /// B(s) = sum_k C(n, k) s^k (1 - s)^(n-k) P_k, n = N - 1, and its derivatives, from one
  /// pass of de Casteljau's algorithm: with b_k the points of the level that has three,
  /// B'' = n (n - 1) (b_2 - 2 b_1 + b_0); one level on, with two points c_k,
  /// B' = n (c_1 - c_0) and B = (1 - s) c_0 + s c_1.
  CurvePoint evaluate(double s) const {
    constexpr int n = N - 1;
    std::array<Vec3<double>, N> pts = control;
    reduce_to(pts, 3, s);
    CurvePoint out;
    out.ddp = (n * (n - 1)) * (pts[2] - 2.0 * pts[1] + pts[0]);
    reduce_to(pts, 2, s, 3);
    out.dp = n * (pts[1] - pts[0]);
    out.p = (1.0 - s) * pts[0] + s * pts[1];
    return out;
  }
  /// B(s) alone.
  Vec3<double> position(double s) const {
    std::array<Vec3<double>, N> pts = control;
    reduce_to(pts, 1, s);
    return pts[0];
  }

 private:
  /// De Casteljau's algorithm (numerically stable repeated linear interpolation) from the
  /// points pts[0 .. m) of the current level down to the level of `m_end` points.
  static void reduce_to(std::array<Vec3<double>, N>& pts, int m_end, double s, int m = N) {
    for (int r = m - 1; r >= m_end; --r)
      for (int k = 0; k < r; ++k) pts[k] = (1.0 - s) * pts[k] + s * pts[k + 1];
  }
};

/// The gait's curves: degree 6, 7 control points.
using Bezier7 = Bezier<7>;

}  // namespace hrom
