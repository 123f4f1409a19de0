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

  /// B(s) = sum_k C(n, k) s^k (1 - s)^(n-k) P_k, n = N - 1, and its derivatives, which
  /// are Bezier curves of the control-point differences (n (P_{k+1} - P_k), ...).
  CurvePoint evaluate(double s) const {
    constexpr int n = N - 1;
    CurvePoint out;
    out.p = de_casteljau<N>(control, s);
    std::array<Vec3<double>, N - 1> d1;
    for (int k = 0; k < n; ++k) d1[k] = n * (control[k + 1] - control[k]);
    out.dp = de_casteljau<N - 1>(d1, s);
    std::array<Vec3<double>, N - 2> d2;
    for (int k = 0; k < n - 1; ++k) d2[k] = (n - 1) * (d1[k + 1] - d1[k]);
    out.ddp = de_casteljau<N - 2>(d2, s);
    return out;
  }

 private:
  /// De Casteljau's algorithm: numerically stable repeated linear interpolation.
  template <int M>
  static Vec3<double> de_casteljau(std::array<Vec3<double>, M> pts, double s) {
    for (int r = M - 1; r > 0; --r)
      for (int k = 0; k < r; ++k) pts[k] = (1.0 - s) * pts[k] + s * pts[k + 1];
    return pts[0];
  }
};

/// The gait's curves: degree 6, 7 control points.
using Bezier7 = Bezier<7>;

}  // namespace hrom
