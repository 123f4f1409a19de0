#pragma once
/// \file
/// MUMPS (Debian's sequential libdmumps_seq) as an independent factorization of a
/// symmetric matrix, for the tests of the interior point's LDL^T: a multifrontal LDL^T
/// with threshold pivoting (1x1 and 2x2 pivots, CNTL(1)), its own ordering and scaling,
/// and null-pivot detection. It reports the inertia as MUMPS counts it and solves.
/// MUMPS keeps global state and is not thread-safe: the tests make one instance at a time,
/// on the test's own thread, and free it (JOB = -2) before the next.
#include <dmumps_c.h>

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

namespace hrom::solvers::test {

/// What MUMPS says of a symmetric matrix.
struct MumpsFactorization {
  bool ok = false;        ///< the factorization ended without error (INFOG(1) >= 0)
  int error = 0;          ///< INFOG(1): 0, a warning (> 0) or the error (< 0)
  int negative = 0;       ///< INFOG(12): negative pivots
  int null_pivots = 0;    ///< INFOG(28): pivots found null (ICNTL(24) = 1)
  Eigen::VectorXd x;      ///< K^{-1} b (when ok and a right-hand side was given)
};

/// Factorizes the symmetric dense A (n x n; its lower triangle is read, without its
/// zeros) by MUMPS with symmetric indefinite pivoting (SYM = 2) and, when b (n) is
/// non-empty, solves A x = b. Null pivots are detected (ICNTL(24) = 1) with MUMPS's
/// default threshold, and counted apart from the negative ones.
inline MumpsFactorization mumps_factorize(const Eigen::MatrixXd& A, const Eigen::VectorXd& b = {}) {
  const int n = static_cast<int>(A.rows());
  if (A.cols() != n || (b.size() != 0 && b.size() != n))
    throw std::invalid_argument("mumps_factorize: A must be square and b empty or of its size");
  std::vector<MUMPS_INT> irn, jcn;
  std::vector<double> a;
  for (int j = 0; j < n; ++j)
    for (int i = j; i < n; ++i)
      if (A(i, j) != 0.0) {
        irn.push_back(i + 1);  // MUMPS counts from 1
        jcn.push_back(j + 1);
        a.push_back(A(i, j));
      }
  DMUMPS_STRUC_C id{};
  id.job = -1;  // initialize
  id.par = 1;   // the host works (the only process)
  id.sym = 2;   // general symmetric: LDL^T with 1x1 and 2x2 pivots
  id.comm_fortran = -987654;  // USE_COMM_WORLD, which the sequential library ignores
  dmumps_c(&id);
  if (id.infog[0] < 0) throw std::runtime_error("MUMPS: JOB=-1 failed, INFOG(1) " + std::to_string(id.infog[0]));
  id.icntl[0] = -1;  // ICNTL(1..4): no output
  id.icntl[1] = -1;
  id.icntl[2] = -1;
  id.icntl[3] = 0;
  id.icntl[12] = 1;  // ICNTL(13): the root factorized like any front, its pivots counted in INFOG(12)
  id.icntl[23] = 1;  // ICNTL(24): detect null pivots (INFOG(28))
  id.n = n;
  id.nnz = static_cast<MUMPS_INT8>(a.size());
  id.irn = irn.data();
  id.jcn = jcn.data();
  id.a = a.data();
  MumpsFactorization f;
  id.job = 4;  // analysis and factorization
  dmumps_c(&id);
  f.error = id.infog[0];
  f.ok = id.infog[0] >= 0;
  f.negative = id.infog[11];
  f.null_pivots = id.infog[27];
  if (f.ok && b.size() == n) {
    f.x = b;
    id.rhs = f.x.data();
    id.nrhs = 1;
    id.lrhs = n;
    id.job = 3;  // solve
    dmumps_c(&id);
    if (id.infog[0] < 0) {
      f.ok = false;
      f.error = id.infog[0];
    }
  }
  id.job = -2;  // free MUMPS's instance
  dmumps_c(&id);
  return f;
}

}  // namespace hrom::solvers::test
