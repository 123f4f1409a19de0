#pragma once
/// Derivatives of a small vector function of one point z (size NZ) by forward AD:
/// value, Jacobian (AD<NZ>, fixed-size when NZ is) and the weighted Hessian
/// d^2 (w^T F)/dz^2 by second-order forward AD (Dual2, or Eigen's nested
/// AutoDiffScalar). The transcription calls these once per knot and once per
/// midpoint, and composes interval blocks by the chain rule, instead of
/// differentiating a whole interval (2nx+2nu+1 directions) at once.
///
/// `fun` is a generic callable `fun(const Matrix<S,NZ,1>& z, Matrix<S,NO,1>& out)`
/// for every scalar S; `out` arrives sized (no) and zeroed.
#include <Eigen/Core>
#include <vector>

#include "hrom/math/autodiff.hpp"
#include "hrom/math/dual2.hpp"

namespace hrom::collocation {

/// Value (no) and Jacobian (no x nz) of fun at z.
template <int NO, int NZ, class Fun>
void point_jacobian(const Fun& fun, const Eigen::Matrix<double, NZ, 1>& z, Eigen::Index no,
                    Eigen::Matrix<double, NO, 1>& value, Eigen::Matrix<double, NO, NZ>& jacobian) {
  using A = AD<NZ>;
  const Eigen::Index nz = z.size();
  Eigen::Matrix<A, NZ, 1> za(nz);
  for (Eigen::Index i = 0; i < nz; ++i) {
    za(i).value() = z(i);
    za(i).derivatives() = Eigen::Matrix<double, NZ, 1>::Unit(nz, i);
  }
  Eigen::Matrix<A, NO, 1> out(no);
  for (Eigen::Index k = 0; k < no; ++k) out(k) = A(0.0);
  fun(za, out);
  value.resize(no);
  jacobian.setZero(no, nz);
  for (Eigen::Index k = 0; k < no; ++k) {
    value(k) = out(k).value();
    // A constant output has an empty derivative vector when NZ is dynamic.
    if (out(k).derivatives().size() == nz) jacobian.row(k) = out(k).derivatives().transpose();
  }
}

/// Value (no) and Jacobian (no x nz) of fun at z when fun depends on the entries `inputs`
/// of z only (at most ND of them; the other columns are zero): AD<ND> scalars, so a
/// point of another size can reuse the AD type of one already compiled.
template <int ND, int NO, int NZ, class Fun>
void point_jacobian_in(const Fun& fun, const Eigen::Matrix<double, NZ, 1>& z, Eigen::Index no,
                       const std::vector<int>& inputs, Eigen::Matrix<double, NO, 1>& value,
                       Eigen::Matrix<double, NO, NZ>& jacobian) {
  using A = AD<ND>;
  const Eigen::Index nz = z.size();
  const Eigen::Index nd = static_cast<Eigen::Index>(inputs.size());
  Eigen::Matrix<A, NZ, 1> za(nz);
  for (Eigen::Index i = 0; i < nz; ++i) za(i) = A(z(i), Eigen::Matrix<double, ND, 1>::Zero(ND));
  for (Eigen::Index a = 0; a < nd && a < ND; ++a) za(inputs[static_cast<std::size_t>(a)]).derivatives()(a) = 1.0;
  Eigen::Matrix<A, NO, 1> out(no);
  for (Eigen::Index k = 0; k < no; ++k) out(k) = A(0.0);
  fun(za, out);
  value.resize(no);
  jacobian.setZero(no, nz);
  for (Eigen::Index k = 0; k < no; ++k) {
    value(k) = out(k).value();
    if (out(k).derivatives().size() != ND) continue;  // a constant output
    for (Eigen::Index a = 0; a < nd && a < ND; ++a)
      jacobian(k, inputs[static_cast<std::size_t>(a)]) = out(k).derivatives()(a);
  }
}

/// Value of fun at z with doubles (no AD overhead).
template <int NO, int NZ, class Fun>
void point_value(const Fun& fun, const Eigen::Matrix<double, NZ, 1>& z, Eigen::Index no,
                 Eigen::Matrix<double, NO, 1>& value) {
  value.setZero(no);
  fun(z, value);
}

/// Largest direction count for which second-order AD scalars stay fixed-size: one
/// nested scalar holds (n+1)^2 doubles, and a vector of them lives on the stack.
inline constexpr int kMaxFixedSecondOrderDirections = 20;

/// Hessian (nz x nz, symmetric) of w^T fun(z), w of size no, by forward-over-forward AD
/// with Eigen's nested AutoDiffScalar (SecondOrderAD::nested_forward).
template <int NO, int NZ, class Fun>
void nested_weighted_hessian(const Fun& fun, const Eigen::Matrix<double, NZ, 1>& z,
                            const Eigen::Matrix<double, NO, 1>& w,
                            Eigen::Matrix<double, NZ, NZ>& hessian) {
  constexpr int ND =
      (NZ != Eigen::Dynamic && NZ <= kMaxFixedSecondOrderDirections) ? NZ : Eigen::Dynamic;
  using Inner = AD<ND>;
  using Outer = Eigen::AutoDiffScalar<Eigen::Matrix<Inner, ND, 1>>;
  const Eigen::Index nz = z.size();
  const Eigen::Index no = w.size();
  const Eigen::Matrix<double, ND, 1> zero = Eigen::Matrix<double, ND, 1>::Zero(nz);
  Eigen::Matrix<Outer, ND, 1> zz(nz);
  for (Eigen::Index i = 0; i < nz; ++i) {
    zz(i).value() = Inner(z(i), Eigen::Matrix<double, ND, 1>::Unit(nz, i));
    zz(i).derivatives().resize(nz);
    for (Eigen::Index k = 0; k < nz; ++k) zz(i).derivatives()(k) = Inner(k == i ? 1.0 : 0.0, zero);
  }
  Eigen::Matrix<Outer, NO, 1> out(no);
  for (Eigen::Index k = 0; k < no; ++k) out(k) = Outer(Inner(0.0, zero));
  fun(zz, out);
  hessian.setZero(nz, nz);
  for (Eigen::Index k = 0; k < no; ++k) {
    if (w(k) == 0.0 || out(k).derivatives().size() != nz) continue;
    for (Eigen::Index i = 0; i < nz; ++i) {
      const auto& second = out(k).derivatives()(i).derivatives();
      if (second.size() == nz) hessian.row(i) += w(k) * second.transpose();
    }
  }
  hessian = 0.5 * (hessian + hessian.transpose()).eval();
}

/// nested_weighted_hessian when fun depends on the entries `inputs` of z only (the others are
/// held constant): second-order AD in inputs.size() directions instead of nz, so the
/// cost per operation drops by (nz + 1)^2 / (n_inputs + 1)^2. Entries outside the
/// inputs' rows and columns are zero. Falls back to the full Hessian when there are
/// more inputs than kMaxFixedSecondOrderDirections.
template <int NO, int NZ, class Fun>
void nested_weighted_hessian_subset(const Fun& fun, const Eigen::Matrix<double, NZ, 1>& z,
                                   const Eigen::Matrix<double, NO, 1>& w, const std::vector<int>& inputs,
                                   Eigen::Matrix<double, NZ, NZ>& hessian) {
  constexpr int kMax = kMaxFixedSecondOrderDirections;
  const Eigen::Index nz = z.size();
  const Eigen::Index nd = static_cast<Eigen::Index>(inputs.size());
  if (nd > kMax || nd == 0) {
    if (nd == 0) {
      hessian.setZero(nz, nz);
      return;
    }
    nested_weighted_hessian<NO, NZ>(fun, z, w, hessian);
    return;
  }
  using D = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMax, 1>;
  using Inner = Eigen::AutoDiffScalar<D>;
  using Outer = Eigen::AutoDiffScalar<Eigen::Matrix<Inner, Eigen::Dynamic, 1, 0, kMax, 1>>;
  const D zero = D::Zero(nd);
  Eigen::Matrix<Outer, NZ, 1> zz(nz);
  for (Eigen::Index i = 0; i < nz; ++i) {
    zz(i).value() = Inner(z(i), zero);
    zz(i).derivatives().resize(nd);
    for (Eigen::Index k = 0; k < nd; ++k) zz(i).derivatives()(k) = Inner(0.0, zero);
  }
  for (Eigen::Index k = 0; k < nd; ++k) {
    const int i = inputs[static_cast<std::size_t>(k)];
    zz(i).value().derivatives()(k) = 1.0;
    zz(i).derivatives()(k).value() = 1.0;
  }
  const Eigen::Index no = w.size();
  Eigen::Matrix<Outer, NO, 1> out(no);
  for (Eigen::Index k = 0; k < no; ++k) out(k) = Outer(Inner(0.0, zero));
  fun(zz, out);
  hessian.setZero(nz, nz);
  for (Eigen::Index k = 0; k < no; ++k) {
    if (w(k) == 0.0 || out(k).derivatives().size() != nd) continue;
    for (Eigen::Index a = 0; a < nd; ++a) {
      const auto& second = out(k).derivatives()(a).derivatives();
      if (second.size() != nd) continue;
      for (Eigen::Index b = 0; b < nd; ++b)
        hessian(inputs[static_cast<std::size_t>(a)], inputs[static_cast<std::size_t>(b)]) += w(k) * second(b);
    }
  }
  hessian = 0.5 * (hessian + hessian.transpose()).eval();
}

/// Largest fixed direction count for Dual2: its Hessian has N (N + 1) / 2 doubles, and
/// the inputs and intermediates of one evaluation live on the stack.
inline constexpr int kMaxDual2Directions = 32;
/// Directions of the Dual2 that point_weighted_hessian_subset uses for a few inputs.
inline constexpr int kSubsetDirections = 8;

namespace detail {
/// Adds the packed lower triangle `packed` (n (n + 1) / 2 entries) into `hessian` at
/// rows and columns index(0 .. n-1), both triangles.
template <class Mat, class Index>
void add_packed(const double* packed, int n, const Index& index, Mat& hessian) {
  int k = 0;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b <= a; ++b, ++k) {
      hessian(index(a), index(b)) += packed[k];
      if (a != b) hessian(index(b), index(a)) += packed[k];
    }
}

/// w^T fun(z)'s Hessian by Dual2<ND>, added into `hessian`: in all nz = ND directions
/// when `inputs` is null, else in the directions inputs (entries of z, at most ND).
template <int ND, int NO, int NZ, class Fun>
void dual2_weighted_hessian(const Fun& fun, const Eigen::Matrix<double, NZ, 1>& z,
                            const Eigen::Matrix<double, NO, 1>& w, const std::vector<int>* inputs,
                            Eigen::Matrix<double, NZ, NZ>& hessian) {
  using D = Dual2<ND>;
  const Eigen::Index nz = z.size();
  const int nd = inputs == nullptr ? ND : static_cast<int>(inputs->size());
  const auto index = [inputs](int a) { return inputs == nullptr ? a : (*inputs)[static_cast<std::size_t>(a)]; };
  Eigen::Matrix<D, NZ, 1> zz(nz);
  for (Eigen::Index i = 0; i < nz; ++i) zz(i) = D(z(i));
  for (int a = 0; a < nd && a < ND; ++a) zz(index(a)).seed(a);
  const Eigen::Index no = w.size();
  Eigen::Matrix<D, NO, 1> out(no);
  for (Eigen::Index k = 0; k < no; ++k) out(k) = D(0.0);
  fun(zz, out);
  double acc[D::kPacked] = {};
  for (Eigen::Index k = 0; k < no; ++k) {
    const double wk = w(k);
    const double* hk = out(k).packed_hessian();
    if (wk == 0.0 || hk == nullptr) continue;
    for (int p = 0; p < D::kPacked; ++p) acc[p] += wk * hk[p];
  }
  add_packed(acc, nd, index, hessian);
}
}  // namespace detail

/// How second derivatives are taken: Dual2 (default; fixed sizes up to
/// kMaxDual2Directions) or Eigen's nested AutoDiffScalar (always available, kept as the
/// reference the benchmark compares against and for run-time sizes).
enum class SecondOrderAD {
  dual2,          ///< hrom::Dual2, one pass per point, packed symmetric Hessian
  nested_forward  ///< Eigen::AutoDiffScalar of AutoDiffScalar (forward over forward)
};

/// Hessian (nz x nz, symmetric) of w^T fun(z), w of size no: Dual2 when M is dual2 and
/// NZ is fixed and at most kMaxDual2Directions, else nested forward AD.
template <int NO, int NZ, SecondOrderAD M = SecondOrderAD::dual2, class Fun>
void point_weighted_hessian(const Fun& fun, const Eigen::Matrix<double, NZ, 1>& z,
                            const Eigen::Matrix<double, NO, 1>& w,
                            Eigen::Matrix<double, NZ, NZ>& hessian) {
  if constexpr (M == SecondOrderAD::dual2 && NZ != Eigen::Dynamic && NZ <= kMaxDual2Directions) {
    hessian.setZero();
    detail::dual2_weighted_hessian<NZ, NO, NZ>(fun, z, w, nullptr, hessian);
  } else {
    nested_weighted_hessian<NO, NZ>(fun, z, w, hessian);
  }
}

/// The same Hessian when fun depends on the entries `inputs` of z only (the others are
/// held constant): second-order AD in inputs.size() directions instead of nz. Entries
/// outside the inputs' rows and columns are zero. With Dual2 a few inputs (at most
/// kSubsetDirections) of a larger point take Dual2<kSubsetDirections>; otherwise, and
/// for more inputs than that, the full Hessian.
template <int NO, int NZ, SecondOrderAD M = SecondOrderAD::dual2, class Fun>
void point_weighted_hessian_subset(const Fun& fun, const Eigen::Matrix<double, NZ, 1>& z,
                                   const Eigen::Matrix<double, NO, 1>& w, const std::vector<int>& inputs,
                                   Eigen::Matrix<double, NZ, NZ>& hessian) {
  if constexpr (M == SecondOrderAD::dual2) {
    const Eigen::Index nz = z.size();
    if (inputs.empty()) {
      hessian.setZero(nz, nz);
    } else if constexpr (NZ != Eigen::Dynamic && NZ <= kSubsetDirections) {
      point_weighted_hessian<NO, NZ, M>(fun, z, w, hessian);  // as cheap as the subset
    } else if (static_cast<int>(inputs.size()) <= kSubsetDirections) {
      hessian.setZero(nz, nz);
      detail::dual2_weighted_hessian<kSubsetDirections, NO, NZ>(fun, z, w, &inputs, hessian);
    } else {
      point_weighted_hessian<NO, NZ, M>(fun, z, w, hessian);
    }
  } else {
    nested_weighted_hessian_subset<NO, NZ>(fun, z, w, inputs, hessian);
  }
}

}  // namespace hrom::collocation
