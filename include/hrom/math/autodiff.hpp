#pragma once
/// \file
/// Automatic-differentiation scalars and the scalar-generic helpers that let one
/// templated function serve both double and AD: `value(s)` strips derivatives
/// (for branches, which must not depend on derivative parts) and `seed()` builds
/// AD vectors whose derivative directions are the unit vectors.
#include <Eigen/Core>  // before the AutoDiff module, which does not include it itself
#include <unsupported/Eigen/AutoDiff>

#include "hrom/math/types.hpp"

namespace hrom {

/// Forward-mode AD scalar with N derivative directions (Eigen::Dynamic allowed).
template <int N> using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;
/// AD scalar with a run-time number of derivative directions.
using ADX = AD<Eigen::Dynamic>;

/// Plain value of a scalar: the identity for arithmetic types...
///@{
inline double value(double s) { return s; }
inline float value(float s) { return s; }
///@}
/// ...and the value part (recursively, for nested AD) of an AutoDiffScalar.
template <class Der>
inline auto value(const Eigen::AutoDiffScalar<Der>& s) {
  return value(s.value());
}

/// Convert a double into scalar type S (an AD scalar gets zero derivatives).
template <class S>
inline S scalar(double v) { return S(v); }

/// AD vector of size n whose i-th entry has value x(i) and derivative e_i,
/// followed by zeros: derivatives span `total` directions starting at `offset`.
template <class ADS, class Derived>
Eigen::Matrix<ADS, Eigen::Dynamic, 1> seed(const Eigen::MatrixBase<Derived>& x,
                                           Eigen::Index offset, Eigen::Index total) {
  Eigen::Matrix<ADS, Eigen::Dynamic, 1> out(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    out(i).value() = x(i);
    out(i).derivatives() = ADS::DerType::Zero(total);
    out(i).derivatives()(offset + i) = 1.0;
  }
  return out;
}

}  // namespace hrom
