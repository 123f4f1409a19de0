// The interior point's supernodal LDL^T (src/solvers/interior_point/supernodal_ldlt.hpp)
// against Eigen's SimplicialLDLT on the same order: the same pivots (so the same
// inertia) and the same solutions, on random quasi-definite KKT-like matrices whose
// elimination trees have chains (supernodes) and branches, and the refusals.
#include <catch2/catch.hpp>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <random>
#include <stdexcept>

#include "solvers/interior_point/supernodal_ldlt.hpp"  // the solver's private factorization (src/)

using hrom::solvers::SupernodalLdlt;
using SpMat = Eigen::SparseMatrix<double>;

namespace {

/// [H + I, J^T; J, -delta I] with H positive semi-definite (a banded stage structure
/// and random couplings) and J of `m` random rows, permuted by AMD as the solver does;
/// returns its upper triangle. Quasi-definite, so LDL^T exists in any order, with n
/// positive and m negative pivots.
SpMat random_kkt(int n, int m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> a(-1.0, 1.0);
  std::uniform_int_distribution<int> col(0, n - 1);
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = std::max(0, i - 3); j <= i; ++j) G(i, j) = a(rng);  // H = G G^T, banded
  Eigen::MatrixXd H = G * G.transpose() + Eigen::MatrixXd::Identity(n, n);
  const int dim = n + m;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(dim, dim);
  A.topLeftCorner(n, n) = H;
  for (int r = 0; r < m; ++r) {
    // A stage's defect: a few neighbouring columns, and one far one (a branch).
    const int c0 = (r * n) / m;
    for (int c = c0; c < std::min(n, c0 + 4); ++c) A(n + r, c) = A(c, n + r) = a(rng);
    const int far = col(rng);
    A(n + r, far) = A(far, n + r) = a(rng);
    A(n + r, n + r) = -1e-3;
  }
  SpMat full = A.sparseView();
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse;
  Eigen::AMDOrdering<int>()(full, inverse);
  const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> p = inverse.inverse();
  const Eigen::VectorXi& perm = p.indices();  // new position of row i
  Eigen::MatrixXd permuted(dim, dim);
  for (int i = 0; i < dim; ++i)
    for (int j = 0; j < dim; ++j) permuted(perm(i), perm(j)) = A(i, j);
  const Eigen::MatrixXd upper_dense = permuted.triangularView<Eigen::Upper>();
  SpMat upper = upper_dense.sparseView();
  upper.makeCompressed();
  return upper;
}

}  // namespace

TEST_CASE("supernodal LDL^T: Eigen's pivots and solutions on quasi-definite matrices", "[interior_point][ldlt]") {
  for (unsigned seed : {1u, 2u, 3u}) {
    for (auto [n, m] : {std::pair{6, 3}, std::pair{60, 40}, std::pair{200, 150}}) {
      INFO("seed " << seed << ", n " << n << ", m " << m);
      const SpMat K = random_kkt(n, m, seed);
      Eigen::SimplicialLDLT<SpMat, Eigen::Upper, Eigen::NaturalOrdering<int>> eigen;
      eigen.compute(K);
      REQUIRE(eigen.info() == Eigen::Success);
      SupernodalLdlt ldlt;
      ldlt.analyze(K);
      CHECK(ldlt.supernodes() < K.rows());  // some columns do share a block
      REQUIRE(ldlt.factorize(K));
      const Eigen::VectorXd& D = ldlt.pivots();
      CHECK((D - eigen.vectorD()).cwiseAbs().maxCoeff() < 1e-10 * eigen.vectorD().cwiseAbs().maxCoeff());
      CHECK((D.array() < 0.0).count() == m);
      std::mt19937 rng(seed);
      std::uniform_real_distribution<double> a(-1.0, 1.0);
      Eigen::VectorXd b(K.rows());
      for (Eigen::Index i = 0; i < b.size(); ++i) b(i) = a(rng);
      Eigen::VectorXd x = b;
      ldlt.solve_in_place(x);
      const Eigen::VectorXd x_eigen = eigen.solve(b);
      CHECK((x - x_eigen).norm() < 1e-10 * x_eigen.norm());
      const Eigen::VectorXd residual = b - K.selfadjointView<Eigen::Upper>() * x;
      CHECK(residual.lpNorm<Eigen::Infinity>() < 1e-10 * (1.0 + b.lpNorm<Eigen::Infinity>()));
      // New values on the same pattern: refactorized, not re-analysed.
      SpMat K2 = K;
      for (Eigen::Index k = 0; k < K2.nonZeros(); ++k) K2.valuePtr()[k] *= 1.5;
      REQUIRE(ldlt.factorize(K2));
      CHECK((ldlt.pivots() - 1.5 * eigen.vectorD()).cwiseAbs().maxCoeff() < 1e-9 * eigen.vectorD().cwiseAbs().maxCoeff());
    }
  }
}

TEST_CASE("supernodal LDL^T: a zero pivot and a wrong pattern are refused", "[interior_point][ldlt]") {
  // [[1, 1], [1, 1]]: the second pivot is 1 - 1 = 0.
  SpMat K(2, 2);
  K.insert(0, 0) = 1.0;
  K.insert(0, 1) = 1.0;
  K.insert(1, 1) = 1.0;
  K.makeCompressed();
  SupernodalLdlt ldlt;
  ldlt.analyze(K);
  CHECK_FALSE(ldlt.factorize(K));
  K.coeffRef(1, 1) = 2.0;
  CHECK(ldlt.factorize(K));
  CHECK(ldlt.pivots()(1) == Approx(1.0));
  SpMat other(3, 3);
  other.setIdentity();
  other.makeCompressed();
  CHECK_THROWS_AS(ldlt.factorize(other), std::invalid_argument);
  Eigen::VectorXd wrong(3);
  CHECK_THROWS_AS(ldlt.solve_in_place(wrong), std::invalid_argument);
}
