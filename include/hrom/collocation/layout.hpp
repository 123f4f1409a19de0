#pragma once
/// \file
/// Decision-vector and constraint layout of the transcription:
///   Y = [x_0 .. x_N, u_0 .. u_N, t_f]            (size (N+1)(nx+nu) + 1; t_f last)
///   c = [defect_0 .. defect_{N-1},                (N nx rows)
///        g(x_0,u_0) .. g(x_N,u_N),                ((N+1) n_g rows, g >= 0)
///        r(x_0, x_N, t_f)]                        (n_r rows)
/// and the local variable slice of each interval, v_j = (x_j, u_j, x_{j+1}, u_{j+1}, t_f).
#include <Eigen/Core>

namespace hrom::collocation {

/// Where the transcription's variables and constraints sit in Y and c (see the file
/// comment): index arithmetic only, for nx states, nu controls, N intervals, ng path and
/// nr boundary constraints.
struct Layout {
  /// States, controls, intervals, path constraints per knot, boundary constraints.
  ///@{
  int nx = 0, nu = 0, N = 0, ng = 0, nr = 0;
  ///@}

  Layout() = default;
  /// The layout of these sizes.
  Layout(int nx_, int nu_, int N_, int ng_, int nr_) : nx(nx_), nu(nu_), N(N_), ng(ng_), nr(nr_) {}

  /// N + 1.
  int num_knots() const { return N + 1; }
  /// Size of Y: (N+1)(nx+nu) + 1.
  int num_variables() const { return (N + 1) * (nx + nu) + 1; }
  /// Size of c: N nx + (N+1) ng + nr.
  int num_constraints() const { return N * nx + (N + 1) * ng + nr; }
  /// First index of x_j, u_j and the index of t_f in Y.
  ///@{
  int state_index(int j) const { return j * nx; }
  int control_index(int j) const { return (N + 1) * nx + j * nu; }
  int tf_index() const { return (N + 1) * (nx + nu); }
  ///@}
  /// First row of defect_j, g at knot j, and of r.
  ///@{
  int defect_row(int j) const { return j * nx; }
  int path_row(int j) const { return N * nx + j * ng; }
  int boundary_row() const { return N * nx + (N + 1) * ng; }
  ///@}
  /// Size of an interval's local slice v_j.
  int interval_size() const { return 2 * (nx + nu) + 1; }
  /// Global index of entry k of v_j = (x_j, u_j, x_{j+1}, u_{j+1}, t_f).
  int interval_variable(int j, int k) const {
    const int nz = nx + nu;
    if (k == 2 * nz) return tf_index();
    const int knot = j + (k >= nz ? 1 : 0);
    const int r = k % nz;
    return r < nx ? state_index(knot) + r : control_index(knot) + (r - nx);
  }
  /// Global index of entry k of a knot's point z_j = (x_j, u_j, t) with t -> t_f.
  int knot_variable(int j, int k) const {
    if (k == nx + nu) return tf_index();
    return k < nx ? state_index(j) + k : control_index(j) + (k - nx);
  }
  /// Global index of entry k of the boundary slice b = (x_0, x_N, t_f).
  int boundary_variable(int k) const {
    if (k == 2 * nx) return tf_index();
    return k < nx ? state_index(0) + k : state_index(N) + (k - nx);
  }
};

}  // namespace hrom::collocation
