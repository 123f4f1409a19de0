// The interior point's LDL^T (src/solvers/interior_point/supernodal_ldlt.hpp) against
// MUMPS (tests/collocation/mumps_oracle.hpp), a factorization that pivots, on KKT
// matrices of the interior point's shape [[H + Sigma + dx I, J^T], [J, -D]]: H indefinite
// and singular in places, J with duplicated and nearly dependent rows, barrier terms
// Sigma and D spanning 1e-8..1e8, a tiny regularization on equality rows. Over the
// inertia correction's sweep of dx, and next to the dx where the inertia changes, hrom's
// inertia must be MUMPS's wherever its factorization's error cannot decide a sign
// (compare()), and its solution MUMPS's to what the condition number allows. On
// hand-made matrices: the pivot threshold refuses a factorization whose rounding would
// report a minimum's inertia at a saddle, and singular matrices are refused.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "collocation/mumps_oracle.hpp"
#include "solvers/interior_point/supernodal_ldlt.hpp"  // the solver's private factorization (src/)

using hrom::solvers::SupernodalLdlt;
using hrom::solvers::test::mumps_factorize;
using hrom::solvers::test::MumpsFactorization;

namespace {

// The interior point's settings (InteriorPointOptions' defaults).
constexpr double kPivotTolerance = 1e-10;        // pivot_tolerance
constexpr double kResidualRatioSingular = 1e-5;  // residual_ratio_singular

/// What hrom's LDL^T makes of a symmetric matrix K (dense, n + m), factorized in a given
/// order with the threshold on the variables' pivots, as the interior point does
/// (KktPattern, Solve::factorize_with_inertia and Solve::kkt_solve in solver.cpp).
struct HromFactorization {
  bool ok = false;        ///< factorize() succeeded
  bool rejected = false;  ///< it failed on the pivot threshold
  int negative = 0, positive = 0;
  Eigen::VectorXd x0;     ///< K^{-1} b by the factors alone
  Eigen::VectorXd x;      ///< K^{-1} b after up to three steps of iterative refinement
  double ratio = 0.0;     ///< the solver's refined residual ratio |b - K x| / (|K| |x| + |b|), max norms
};

/// perm: the new position of each row (as Eigen's AMD gives it); `variables`: how many
/// of the first rows are variables (the rest constraint rows, whose pivots the
/// threshold does not check).
HromFactorization hrom_factorize(const Eigen::MatrixXd& K, const Eigen::VectorXi& perm, int variables,
                                 double pivot_tolerance, const Eigen::VectorXd& b) {
  const int dim = static_cast<int>(K.rows());
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(dim, dim);
  std::vector<char> checked(dim, 0);
  for (int i = 0; i < dim; ++i) {
    for (int j = 0; j < dim; ++j) P(perm(i), perm(j)) = K(i, j);
    checked[perm(i)] = i < variables;
  }
  // The pattern the solver would have: every structural entry, and the whole diagonal.
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j < dim; ++j)
    for (int i = 0; i <= j; ++i)
      if (P(i, j) != 0.0 || i == j) t.emplace_back(i, j, P(i, j));
  Eigen::SparseMatrix<double> U(dim, dim);
  U.setFromTriplets(t.begin(), t.end());
  U.makeCompressed();
  SupernodalLdlt ldlt;
  ldlt.analyze(U);
  HromFactorization f;
  f.ok = ldlt.factorize(U, pivot_tolerance, &checked);
  f.rejected = ldlt.pivot_rejected();
  if (!f.ok) return f;
  f.negative = static_cast<int>((ldlt.pivots().array() < 0.0).count());
  f.positive = static_cast<int>((ldlt.pivots().array() > 0.0).count());
  Eigen::VectorXd bp(dim);
  for (int i = 0; i < dim; ++i) bp(perm(i)) = b(i);
  Eigen::VectorXd xp = bp;
  ldlt.solve_in_place(xp);
  f.x0.resize(dim);
  for (int i = 0; i < dim; ++i) f.x0(i) = xp(perm(i));
  const double scale = 1.0 + bp.lpNorm<Eigen::Infinity>();
  for (int k = 0; k < 3; ++k) {
    Eigen::VectorXd r = bp - P * xp;
    if (!(r.lpNorm<Eigen::Infinity>() > 1e-12 * scale)) break;
    ldlt.solve_in_place(r);
    xp += r;
  }
  const Eigen::VectorXd r = bp - P * xp;
  const double denominator = P.cwiseAbs().maxCoeff() * xp.lpNorm<Eigen::Infinity>() + bp.lpNorm<Eigen::Infinity>();
  f.ratio = r.lpNorm<Eigen::Infinity>() / denominator;
  if (!std::isfinite(f.ratio)) f.ratio = std::numeric_limits<double>::infinity();
  f.x.resize(dim);
  for (int i = 0; i < dim; ++i) f.x(i) = xp(perm(i));
  return f;
}

/// The AMD order of K's pattern (the solver's), as the new position of each row.
Eigen::VectorXi amd_order(const Eigen::MatrixXd& K) {
  const Eigen::MatrixXd pattern =
      (K.array() != 0.0).cast<double>().matrix() + Eigen::MatrixXd::Identity(K.rows(), K.cols());
  const Eigen::SparseMatrix<double> S = pattern.sparseView();
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse;
  Eigen::AMDOrdering<int>()(S, inverse);
  const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> p = inverse.inverse();
  return p.indices();
}

/// K's symmetric equilibration (Ruiz: five passes of dividing row and column i by the
/// square root of row i's largest entry): s (dim) with diag(s) K diag(s) of entries at
/// most about 1 in every row. The barrier terms spread K's entries over 16 decades, so
/// its plain condition number says nothing about how well a solution is determined; the
/// equilibrated matrix's does, in the equilibrated unknowns x / s.
Eigen::VectorXd equilibration(const Eigen::MatrixXd& K) {
  Eigen::VectorXd s = Eigen::VectorXd::Ones(K.rows());
  for (int pass = 0; pass < 5; ++pass) {
    const Eigen::MatrixXd Ks = s.asDiagonal() * K * s.asDiagonal();
    for (Eigen::Index i = 0; i < K.rows(); ++i) {
      const double row = Ks.row(i).cwiseAbs().maxCoeff();
      if (row > 0.0) s(i) /= std::sqrt(row);
    }
  }
  return s;
}

/// The inertia, the 2-norm and the 2-norm condition number of a symmetric matrix, from
/// its eigenvalues.
struct Spectrum {
  int negative = 0, positive = 0;
  double norm = 0.0, condition = 0.0;
};
Spectrum spectrum(const Eigen::MatrixXd& A) {
  const Eigen::VectorXd lambda =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues();
  Spectrum s;
  s.negative = static_cast<int>((lambda.array() < 0.0).count());
  s.positive = static_cast<int>((lambda.array() > 0.0).count());
  const double smallest = lambda.cwiseAbs().minCoeff();
  s.norm = lambda.cwiseAbs().maxCoeff();
  s.condition = smallest > 0.0 ? s.norm / smallest : std::numeric_limits<double>::infinity();
  return s;
}

/// The normwise backward error |b - A x| / (|A| |x| + |b|) (2-norms; norm_A = |A|_2),
/// plus dim eps, what rounding in computing the residual may hide of it (Higham 2002, 7.1).
double backward_error(const Eigen::MatrixXd& A, double norm_A, const Eigen::VectorXd& x, const Eigen::VectorXd& b) {
  const double computed = (b - A * x).norm() / (norm_A * x.norm() + b.norm());
  return computed + static_cast<double>(A.rows()) * std::numeric_limits<double>::epsilon();
}

/// An interior-point KKT matrix's parts: H (n x n, symmetric), Sigma (n, the bound
/// terms), J (m x n) and D (m, the constraint rows' diagonal, D + dc on equality rows).
struct KktParts {
  Eigen::MatrixXd H, J;
  Eigen::VectorXd sigma, d;
  Eigen::MatrixXd matrix(double dx) const {
    const Eigen::Index n = H.rows(), m = J.rows();
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
    K.topLeftCorner(n, n) = H;
    K.topLeftCorner(n, n).diagonal() += sigma + Eigen::VectorXd::Constant(n, dx);
    K.bottomLeftCorner(m, n) = J;
    K.topRightCorner(n, m) = J.transpose();
    K.bottomRightCorner(m, m).diagonal() = -d;
    return K;
  }
};

/// A random KKT of the shape of the MPC's (stages: a banded H, defect rows over a few
/// neighbouring columns and one far one), made hard: H indefinite (entries of either
/// sign on its band), every fifth variable without curvature, variables and rows scaled
/// by 10^U(-2, 2) and 10^U(-2, 2), Sigma = 10^U(-8, 8) on half the variables (those
/// with bounds) and 0 on the rest, half the rows equalities (D = dc = 1e-8 mu^(1/4) at
/// mu = 0.1, as the solver's), the others inequalities (D = 1 / Sigma_s + dc, Sigma_s =
/// 10^U(-8, 8)); the last row a copy of the first and the one before it a copy of the
/// second, 1e-9 apart.
KktParts random_hard_kkt(int n, int m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> a(-1.0, 1.0), decades(-1.0, 1.0);
  std::uniform_int_distribution<int> col(0, n - 1);
  KktParts p;
  Eigen::VectorXd cs(n), rs(m);
  for (int i = 0; i < n; ++i) cs(i) = std::pow(10.0, 2.0 * decades(rng));
  for (int i = 0; i < m; ++i) rs(i) = std::pow(10.0, 2.0 * decades(rng));
  p.H = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - 3); j <= i; ++j)
      if (i % 5 != 0 && j % 5 != 0) p.H(i, j) = p.H(j, i) = a(rng) * cs(i) * cs(j);
  p.sigma = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; i += 2) p.sigma(i) = std::pow(10.0, 8.0 * decades(rng));
  p.J = Eigen::MatrixXd::Zero(m, n);
  for (int r = 0; r < m; ++r) {
    const int c0 = (r * n) / m;
    for (int c = c0; c < std::min(n, c0 + 3); ++c) p.J(r, c) = a(rng) * rs(r) * cs(c);
    const int far = col(rng);
    p.J(r, far) = a(rng) * rs(r) * cs(far);
  }
  p.J.row(m - 1) = p.J.row(0);
  p.J.row(m - 2) = p.J.row(1);
  for (int c = 0; c < n; ++c)
    if (p.J(1, c) != 0.0) p.J(m - 2, c) *= 1.0 + 1e-9 * a(rng);
  const double dc = 1e-8 * std::pow(0.1, 0.25);
  p.d.resize(m);
  for (int r = 0; r < m; ++r) p.d(r) = r % 2 == 0 ? dc : 1.0 / std::pow(10.0, 8.0 * decades(rng)) + dc;
  return p;
}


/// What the comparisons found, over a test case.
struct Tally {
  int compared = 0;       // matrices
  int trusted = 0;        // of them, factorized by hrom with kappa omega_0 <= 0.1 (compare())
  int solved = 0;         // of those, with solutions compared (kappa below 1e10)
  int right_both = 0;     // of inertia (n, m) by MUMPS, and by hrom
  int refused_right = 0;  // of inertia (n, m) by MUMPS, refused by hrom (or another inertia)
  int untrusted_wrong = 0;  // hrom's inertia not MUMPS's, where kappa omega_0 > 0.1
  double smallest_wrong = std::numeric_limits<double>::infinity();  // the smallest kappa omega_0 of those
};

/// The KKT matrix K (n variables, then m constraint rows) and a right-hand side b
/// through hrom's LDL^T (in AMD order, the pivot threshold on), MUMPS and the
/// eigenvalues, with the checks of the file comment. Returns whether MUMPS finds the
/// inertia (n, m); hrom_right: whether hrom reports it.
///
/// When hrom's inertia must be MUMPS's: the signs of D are exactly the inertia of the
/// computed L D L^T = K + E (Sylvester), whose eigenvalues are within |E| of K's (Weyl),
/// so in the equilibrated matrix they are K's inertia where |E| / |K| is below 1 / kappa.
/// The backward error omega_0 of a solve by the factors alone (before refinement)
/// estimates |E| / |K|: the inertia is required where kappa omega_0 <= 0.1. Without
/// pivoting |E| is not small in general, and where kappa omega_0 exceeds 1 (an
/// eigenvalue within the factorization's error of zero, next to the dx where the
/// inertia changes) hrom does report other inertias than MUMPS's, both more and fewer
/// negative pivots.
bool compare(const Eigen::MatrixXd& K, int n, int m, const Eigen::VectorXd& b, Tally& tally, bool& hrom_right) {
  const Eigen::VectorXd s = equilibration(K);
  const Eigen::MatrixXd Ks = s.asDiagonal() * K * s.asDiagonal();
  const Eigen::VectorXd bs = s.asDiagonal() * b;
  const Spectrum sp = spectrum(Ks);  // the same inertia as K's (Sylvester)
  INFO("condition number after equilibration " << sp.condition << ", eigenvalues: " << sp.negative << " negative, "
                                               << sp.positive << " positive");
  const MumpsFactorization mumps = mumps_factorize(K, b);
  const HromFactorization hrom = hrom_factorize(K, amd_order(K), n, kPivotTolerance, b);
  const double omega0 = hrom.ok ? backward_error(Ks, sp.norm, hrom.x0.cwiseQuotient(s), bs) : 0.0;
  INFO("MUMPS: INFOG(1) " << mumps.error << ", " << mumps.negative << " negative, " << mumps.null_pivots
                          << " null pivots; hrom: " << (hrom.ok ? "factorized" : hrom.rejected ? "rejected" : "refused")
                          << ", " << hrom.negative << " negative, kappa omega_0 " << sp.condition * omega0
                          << ", residual ratio " << hrom.ratio);
  REQUIRE(mumps.ok);
  ++tally.compared;
  // The oracle agrees with the eigenvalues wherever they determine the inertia.
  if (sp.condition < 1e12) {
    CHECK(mumps.null_pivots == 0);
    CHECK(mumps.negative == sp.negative);
  }
  const bool mumps_right = mumps.null_pivots == 0 && mumps.negative == m;
  hrom_right = hrom.ok && hrom.negative == m;
  if (mumps_right) ++(hrom_right ? tally.right_both : tally.refused_right);
  if (!hrom.ok) return mumps_right;
  const bool trusted = sp.condition * omega0 <= 0.1;
  if (!trusted) {
    if (hrom.negative != mumps.negative) {
      ++tally.untrusted_wrong;
      tally.smallest_wrong = std::min(tally.smallest_wrong, sp.condition * omega0);
    }
    return mumps_right;
  }
  ++tally.trusted;
  // Factorized with an error below what decides a sign: MUMPS's inertia (so never the
  // inertia (n, m) where MUMPS finds another one)...
  CHECK(hrom.negative == mumps.negative);
  CHECK(hrom.positive + hrom.negative == n + m);
  if (sp.condition > 1e10) return mumps_right;
  // ... and the same solution, in the equilibrated unknowns x / s, to what the condition
  // number allows: a solution of backward error omega is within kappa omega (|x| +
  // |x_exact|) of the exact one, so the two are within 2 kappa (omega_hrom + omega_mumps)
  // |x| to first order. hrom's refinement ends with a backward error below Ipopt's
  // residual_ratio_max (1e-10), and the solver's own test passes.
  ++tally.solved;
  const Eigen::VectorXd xh = hrom.x.cwiseQuotient(s), xm = mumps.x.cwiseQuotient(s);
  const double omega_h = backward_error(Ks, sp.norm, xh, bs), omega_m = backward_error(Ks, sp.norm, xm, bs);
  INFO("backward errors: hrom " << omega_h << ", MUMPS " << omega_m);
  CHECK(omega_h < 1e-10);
  CHECK((xh - xm).norm() <= 2.0 * sp.condition * (omega_h + omega_m) * xm.norm());
  CHECK(hrom.ratio < kResidualRatioSingular);
  return mumps_right;
}

/// A right-hand side of entries U(-1, 1).
Eigen::VectorXd random_rhs(int dim, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> a(-1.0, 1.0);
  Eigen::VectorXd b(dim);
  for (int i = 0; i < dim; ++i) b(i) = a(rng);
  return b;
}

}  // namespace

TEST_CASE("LDL^T against MUMPS: inertia and solutions of hard KKT matrices over the inertia correction",
          "[interior_point][ldlt][mumps]") {
  Tally tally;
  for (auto [n, m] : {std::pair{30, 20}, std::pair{90, 60}}) {
    for (unsigned seed = 1; seed <= 6; ++seed) {
      INFO("n " << n << ", m " << m << ", seed " << seed);
      const KktParts parts = random_hard_kkt(n, m, seed);
      const Eigen::VectorXd b = random_rhs(n + m, 100 + seed);
      // The inertia correction's dx: none, then 1e-4 growing 100x (Ipopt's first sweep).
      double last_wrong = 0.0, first_right_mumps = -1.0, first_right_hrom = -1.0;
      for (double dx = 0.0; dx < 1e9; dx = dx == 0.0 ? 1e-4 : 100.0 * dx) {
        INFO("dx " << dx);
        bool hrom_right = false;
        const bool mumps_right = compare(parts.matrix(dx), n, m, b, tally, hrom_right);
        if (mumps_right && first_right_mumps < 0.0) first_right_mumps = dx;
        if (!mumps_right) last_wrong = dx;
        if (hrom_right && first_right_hrom < 0.0) first_right_hrom = dx;
      }
      INFO("first dx with the inertia (n, m): MUMPS " << first_right_mumps << ", hrom " << first_right_hrom);
      // Both reach the inertia (n, m) within the sweep, hrom (which refuses what it
      // cannot trust) not before MUMPS and at most one step after.
      REQUIRE(first_right_mumps > 0.0);
      REQUIRE(first_right_hrom >= first_right_mumps);
      CHECK(first_right_hrom <= 100.0 * first_right_mumps);
      // Where the inertia changes to (n, m) an eigenvalue crosses zero: the matrices on
      // either side, close to singular, are where an unpivoted LDL^T would first report
      // the wrong inertia. dx_star by bisection (in log dx) on MUMPS's inertia.
      double lo = std::max(last_wrong, 1e-6), hi = first_right_mumps;
      for (int k = 0; k < 40 && hi / lo > 1.0 + 1e-10; ++k) {
        const double mid = std::sqrt(lo * hi);
        bool unused = false;
        (compare(parts.matrix(mid), n, m, b, tally, unused) ? hi : lo) = mid;
      }
      for (double offset : {-1e-2, -1e-5, -1e-8, 1e-8, 1e-5, 1e-2}) {
        INFO("dx = dx_star (1 + " << offset << "), dx_star " << hi);
        bool unused = false;
        compare(parts.matrix(hi * (1.0 + offset)), n, m, b, tally, unused);
      }
    }
  }
  INFO(tally.compared << " matrices, " << tally.trusted << " factorized within the error that decides the inertia, "
                      << tally.solved << " solutions compared; inertia (n, m): " << tally.right_both
                      << " found by both, " << tally.refused_right << " by MUMPS only; " << tally.untrusted_wrong
                      << " other inertias than MUMPS's, at kappa omega_0 from " << tally.smallest_wrong);
  // Most of the comparisons decide something: the inertia of most, the solution of many.
  CHECK(tally.trusted >= tally.compared / 2);
  CHECK(tally.solved >= tally.compared / 2);
  CHECK(tally.right_both > 2 * tally.refused_right);
}

TEST_CASE("LDL^T against MUMPS: the pivot threshold refuses a factorization that would hide a saddle",
          "[interior_point][ldlt][mumps]") {
  // Variables y1, y2, z and one equality row c = y1, with H = [[0, p, 0], [p, h, w],
  // [0, w, 1]]: y1's curvature is dx alone, the constraint's null space is (y2, z), and
  // y2's curvature there is h + dx - p^2 dc + O(dc^2 / dx): with p = 256, h = 2^-13 and the
  // solver's dc (5.6e-9 at mu = 0.1), negative (-2.5e-4) for dx below 2.5e-4, so K has
  // two negative eigenvalues. Eliminated in the order y1, c, y2, z (an order AMD may
  // give), at dx = 2^-40 y1's pivot is tiny beside its column (p), c's pivot -dc - 1/dx
  // rounds to -1/dx, losing dc, and y2's update from y1 and c, p^2 / dx - p^2 / dx, is
  // exact: y2's pivot comes out h + dx > 0, the pivot of the matrix without dc. Every
  // other operation is exact (powers of two), so the factorization without the
  // threshold reports the inertia (3, 1) of a minimum at a saddle, whatever the
  // arithmetic's rounding mode or fused multiply-adds, on a matrix whose inertia
  // MUMPS and the eigenvalues agree on.
  const double p = 256.0, h = std::ldexp(1.0, -13), w = std::ldexp(1.0, -20), tiny = std::ldexp(1.0, -40);
  KktParts parts;
  parts.H = (Eigen::MatrixXd(3, 3) << 0.0, p, 0.0, p, h, w, 0.0, w, 1.0).finished();
  parts.sigma = Eigen::VectorXd::Zero(3);
  parts.J = (Eigen::MatrixXd(1, 3) << 1.0, 0.0, 0.0).finished();
  parts.d = Eigen::VectorXd::Constant(1, 1e-8 * std::pow(0.1, 0.25));
  const Eigen::VectorXi order = (Eigen::VectorXi(4) << 0, 2, 3, 1).finished();  // new positions of y1, y2, z, c
  const Eigen::VectorXd b = (Eigen::VectorXd(4) << 1.0, -1.0, 0.5, 0.25).finished();
  {
    const Eigen::MatrixXd K = parts.matrix(tiny);
    const Spectrum sp = spectrum(K);
    INFO("condition number " << sp.condition);
    CHECK(sp.condition < 1e12);  // where MUMPS's inertia is the eigenvalues' in compare()
    CHECK(sp.negative == 2);
    const MumpsFactorization mumps = mumps_factorize(K, b);
    REQUIRE(mumps.ok);
    CHECK(mumps.null_pivots == 0);
    CHECK(mumps.negative == 2);
    const HromFactorization plain = hrom_factorize(K, order, 3, 0.0, b);
    REQUIRE(plain.ok);
    CHECK(plain.negative == 1);  // the wrong inertia, (3, 1), that the threshold exists for
    const HromFactorization guarded = hrom_factorize(K, order, 3, kPivotTolerance, b);
    CHECK_FALSE(guarded.ok);
    CHECK(guarded.rejected);
  }
  // The inertia correction's sweep from there: with the threshold, hrom's inertia is
  // MUMPS's at every dx it factorizes, and (3, 1) first at the same dx.
  double first_mumps = -1.0, first_hrom = -1.0;
  for (double dx = tiny; dx < 1e3; dx *= 64.0) {
    INFO("dx " << dx);
    const Eigen::MatrixXd K = parts.matrix(dx);
    const MumpsFactorization mumps = mumps_factorize(K, b);
    const HromFactorization hrom = hrom_factorize(K, order, 3, kPivotTolerance, b);
    REQUIRE(mumps.ok);
    CHECK(mumps.negative == spectrum(K).negative);
    if (hrom.ok) CHECK(hrom.negative == mumps.negative);
    if (mumps.negative == 1 && first_mumps < 0.0) first_mumps = dx;
    if (hrom.ok && hrom.negative == 1 && first_hrom < 0.0) first_hrom = dx;
  }
  CHECK(first_mumps == std::ldexp(1.0, -10));  // 2^-40 64^5, the first above 2.5e-4
  CHECK(first_hrom == first_mumps);
}

TEST_CASE("LDL^T against MUMPS: singular KKT matrices are refused or fail the refined residual",
          "[interior_point][ldlt][mumps]") {
  // Where MUMPS finds null pivots, the interior point must not take the factorization
  // as one of inertia (n, m) with a solution that passes its residual test. In these
  // three the singularity is exact, and hrom meets an exact zero pivot.
  const KktParts base = random_hard_kkt(30, 20, 7);
  const int n = 30, m = 20;
  const Eigen::VectorXd b = random_rhs(n + m, 7);
  auto check_singular = [&](const KktParts& parts, double dx) {
    const Eigen::MatrixXd K = parts.matrix(dx);
    const MumpsFactorization mumps = mumps_factorize(K, b);
    const HromFactorization hrom = hrom_factorize(K, amd_order(K), n, kPivotTolerance, b);
    INFO("MUMPS: INFOG(1) " << mumps.error << ", " << mumps.negative << " negative, " << mumps.null_pivots
                            << " null pivots; hrom: " << (hrom.ok ? "factorized" : hrom.rejected ? "rejected" : "refused")
                            << ", " << hrom.negative << " negative, residual ratio " << hrom.ratio);
    REQUIRE(mumps.ok);
    CHECK(mumps.null_pivots > 0);
    CHECK_FALSE((hrom.ok && hrom.negative == m && hrom.ratio <= kResidualRatioSingular));
    CHECK_FALSE(hrom.ok);
    CHECK_FALSE(hrom.rejected);  // a zero pivot, not the threshold
  };
  SECTION("a variable without curvature, bound or constraint") {
    KktParts parts = base;
    const int free_variable = 10;  // one without curvature in random_hard_kkt; its bound term removed too
    parts.sigma(free_variable) = 0.0;
    parts.H.row(free_variable).setZero();
    parts.H.col(free_variable).setZero();
    parts.J.col(free_variable).setZero();
    check_singular(parts, 0.0);
  }
  SECTION("two copies of a variable") {
    KktParts parts = base;
    for (int dup : {3, 17}) {
      parts.H.row(dup + 1) = parts.H.row(dup);
      parts.H.col(dup + 1) = parts.H.col(dup);
      parts.sigma(dup + 1) = parts.sigma(dup) = 0.0;
      parts.J.col(dup + 1) = parts.J.col(dup);
    }
    // Positive definite on the rest, so that the copies are what makes it singular.
    for (int i = 0; i < n; ++i)
      if (i != 3 && i != 4 && i != 17 && i != 18) parts.sigma(i) += 1e4;
    check_singular(parts, 0.0);
  }
  SECTION("duplicated equality rows without their regularization") {
    KktParts parts = base;
    parts.d(0) = parts.d(m - 1) = 0.0;  // rows 0 and m - 1 are the same
    check_singular(parts, 1e4);
  }
}
