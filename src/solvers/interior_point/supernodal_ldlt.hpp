#pragma once
/// \file
/// LDL^T without pivoting of a sparse symmetric matrix by supernodes, for the interior
/// point's KKT systems (solver.cpp): the matrix comes already in its elimination order
/// (AMD, computed once per pattern), its pattern is analysed once, and every Newton step
/// factorizes new values on it. Columns with the same pattern below them (a fundamental
/// supernode: a chain in the elimination tree) are stored as one dense column-major
/// block, so that the updates between them are small dense products instead of one
/// scattered update per entry, which is how Eigen's SimplicialLDLT works. On the MPC's
/// KKT matrix (dimension 872, nnz(L) 15 848, 232 supernodes) a factorization takes about
/// half of SimplicialLDLT's time (docs/collocation.md, "hrom's interior-point solver").
///
/// Without pivoting the factorization exists for any symmetric order when the matrix is
/// quasi-definite, which the interior point's regularization makes it; the signs of D
/// then give the inertia, which is exact when the factorization is (Sylvester's law).
/// Its accuracy is what the relative pivot threshold of factorize() guards: a pivot tiny
/// beside its column is refused, not used. tests/collocation/test_ldlt_mumps.cpp compares
/// the inertia and the solutions with MUMPS's (which pivots) on ill-conditioned KKT matrices.
#include <Eigen/Sparse>
#include <vector>

namespace hrom::solvers {

/// A supernodal LDL^T of one sparsity pattern, refactorized with new values (see the
/// file comment). One object holds one factorization: do not use it from two threads.
class SupernodalLdlt {
 public:
  /// Analyses the pattern of K: its upper triangle (diagonal included), n x n,
  /// compressed, in the order to eliminate in. The later calls take matrices of exactly
  /// this pattern (the same outer and inner index arrays).
  void analyze(const Eigen::SparseMatrix<double>& K);
  /// Factorizes K = L D L^T (L unit lower triangular). Returns false when a pivot is
  /// zero or not finite, or (pivot_tolerance > 0) smaller than pivot_tolerance times the
  /// largest entry below it in its column, before the division: then some entry of L
  /// would exceed 1 / pivot_tolerance, and without pivoting the factorization's inertia
  /// and solutions could not be trusted (pivot_rejected() says which). D is then
  /// incomplete.
  /// `checked` (size n, when given) limits the threshold to the pivots it marks.
  bool factorize(const Eigen::SparseMatrix<double>& K, double pivot_tolerance = 0.0,
                 const std::vector<char>* checked = nullptr);
  /// Whether the last factorize() failed on the relative pivot threshold (not on a zero
  /// or non-finite pivot).
  bool pivot_rejected() const { return pivot_rejected_; }
  /// The pivots D (n) of the last factorization.
  const Eigen::VectorXd& pivots() const { return D_; }
  /// x := K^{-1} x (n) with the last factorization.
  void solve_in_place(Eigen::VectorXd& x) const;
  /// How many supernodes the pattern has (its number of dense blocks).
  int supernodes() const { return static_cast<int>(first_.size()) - 1; }
  /// Entries stored for L, the supernodes' blocks including their diagonal rows.
  long stored_entries() const { return static_cast<long>(values_.size()); }

 private:
  /// Supernode d's contribution to supernode s: its block's rows p1 .. p2 - 1 lie in
  /// s's columns, and its rows from p1 on are in s's rows at rel_[rel + i - p1].
  struct Update {
    int d, p1, p2;
    long rel;
  };
  int n_ = 0;
  std::vector<int> first_;              // supernode s: columns first_[s] .. first_[s + 1] - 1
  std::vector<std::vector<int>> rows_;  // supernode s's rows, ascending (its columns first)
  std::vector<long> offset_;            // start of supernode s's block in values_
  std::vector<long> map_;               // K's entry p lands in values_[map_[p]]
  std::vector<std::vector<Update>> updates_;  // by target supernode
  std::vector<int> rel_;
  std::vector<double> values_;          // the blocks: L below the diagonal, column-major
  std::vector<double> product_, scaled_;  // workspace of one update: a column of it, D_d L_d^T's rows
  Eigen::VectorXd D_;
  bool pivot_rejected_ = false;
};

}  // namespace hrom::solvers
