#pragma once
/// \file
/// The Hermite–Simpson transcription's assembly (docs/collocation.md, "Transcription"):
/// everything of it that does not depend on the problem's functors. Layout, bounds,
/// sparsity patterns, defects, cost, and the interval and knot blocks of the Jacobian and
/// of the Hessian of the Lagrangian, composed by the chain rule from the derivatives of
/// one point at a time.
///
/// TranscriptionCore<NX, NU> asks its derived class (Transcription<P>) for those point
/// derivatives through a few virtual functions, so the assembly is compiled once, in
/// src/collocation/transcription_core_*.cpp, not in every program that writes a problem:
/// there for run-time sizes and for the sizes of hrom's own problems (CompiledCore);
/// a problem of other sizes runs the run-time-size assembly, with its AD still at its
/// own fixed sizes.
///
/// Per interval j, with v = (x_j, u_j, x_{j+1}, u_{j+1}, t_f), Delta_j = tau_{j+1} - tau_j,
/// h = Delta_j t_f and the augmented point function F(z) = [f(x,u,t); L(x,u,t)]:
///   A = F(z_j), B = F(z_{j+1}), x_c = (x_j + x_{j+1})/2 + h (f_j - f_{j+1})/8,
///   C = F(x_c, u_c, t_c), Q = A + 4 C + B,
///   defect_j = x_{j+1} - x_j - h/6 Q_x,      Simpson cost_j = h/6 Q_L.
/// Knot values and Jacobians are computed once per knot and shared by both
/// neighbouring intervals; the sparsity patterns are built once from the Layout.
#include <Eigen/Core>
#include <memory>
#include <type_traits>
#include <vector>

#include "hrom/collocation/guess.hpp"
#include "hrom/collocation/layout.hpp"
#include "hrom/collocation/problem.hpp"
#include "hrom/collocation/solution.hpp"
#include "hrom/solvers/nlp.hpp"

namespace hrom::collocation {

class ParallelFor;  // parallel.hpp: only the library's assembly runs it

// The NLP interface a transcription implements (solvers/nlp.hpp), under the names the
// collocation's users know it by.
using solvers::ConstVecRef;
using solvers::HessianMode;
using solvers::IndexVec;
using solvers::NlpInterface;
using solvers::VecRef;

/// How constraint Jacobian and cost gradient are computed.
enum class JacobianMode {
  automatic,           ///< block-sparse: the functors' own first derivatives where they give
                       ///< them (Transcription::kDynamicsJacobian), forward AD elsewhere (default)
  forward_ad,          ///< block-sparse, forward AD of every functor (the reference for the
                       ///< functors' own derivatives, in tests and benchmarks)
  central_differences  ///< dense central differences of c(Y) and f(Y), column by column
                       ///< (fmincon's default; a baseline, O(n) evaluations of c)
};

/// The transcription of a problem with NX states and NU controls (Eigen::Dynamic: sizes
/// at run time) as an NLP over Y = (x_0 .. x_N, u_0 .. u_N, t_f) (Layout), given the
/// derivatives of its point functions by a derived class. Not copyable: it points at the
/// ProblemData its derived class holds.
template <int NX, int NU>
class TranscriptionCore : public solvers::NlpInterface {
 public:
  /// Whether both sizes are fixed at compile time.
  static constexpr bool kFixedSize = NX != Eigen::Dynamic && NU != Eigen::Dynamic;
  static constexpr int NZ = kFixedSize ? NX + NU + 1 : Eigen::Dynamic;        ///< point (x,u,t)
  static constexpr int NF = NX != Eigen::Dynamic ? NX + 1 : Eigen::Dynamic;    ///< (f, L)
  static constexpr int NV = kFixedSize ? 2 * (NX + NU) + 1 : Eigen::Dynamic;   ///< interval slice
  static constexpr int NB = NX != Eigen::Dynamic ? 2 * NX + 1 : Eigen::Dynamic;  ///< (x0,xN,tf)
  /// Vectors and matrices of the point, (f, L), interval-slice and boundary sizes
  /// (fixed-size when NX and NU are).
  ///@{
  using VecZ = Eigen::Matrix<double, NZ, 1>;
  using VecF = Eigen::Matrix<double, NF, 1>;
  using VecV = Eigen::Matrix<double, NV, 1>;
  using VecB = Eigen::Matrix<double, NB, 1>;
  using MatFZ = Eigen::Matrix<double, NF, NZ>;
  using MatZZ = Eigen::Matrix<double, NZ, NZ>;
  using MatZV = Eigen::Matrix<double, NZ, NV>;
  using MatFV = Eigen::Matrix<double, NF, NV>;
  using MatVV = Eigen::Matrix<double, NV, NV>;
  using MatBB = Eigen::Matrix<double, NB, NB>;
  /// Jacobian of the path constraints (ng x nz) and of [r; phi] ((nr + 1) x nb).
  using MatGZ = Eigen::Matrix<double, Eigen::Dynamic, NZ>;
  using MatRB = Eigen::Matrix<double, Eigen::Dynamic, NB>;
  ///@}

  TranscriptionCore(const TranscriptionCore&) = delete;
  TranscriptionCore& operator=(const TranscriptionCore&) = delete;
  ~TranscriptionCore() override;

  /// Where each knot's states and controls, t_f and each constraint sit in Y and c.
  const Layout& layout() const { return layout_; }
  /// The knot fractions tau_j (N+1), t_j = t0 + tau_j t_f.
  const Eigen::VectorXd& tau() const { return tau_; }
  /// How the constraint Jacobian and the cost gradient are taken (JacobianMode; default
  /// automatic).
  void set_jacobian_mode(JacobianMode mode) {
    jacobian_mode_ = mode;
    y_first_.resize(0);  // the cached first derivatives were taken the other way
  }
  /// How the Jacobian and gradient are computed now.
  JacobianMode jacobian_mode() const { return jacobian_mode_; }
  /// Threads for the per-knot and per-midpoint derivatives (>= 1; default 1): the knots'
  /// and then the midpoints' Jacobians are split among the caller and n - 1 helper
  /// threads (ParallelFor); each point's block is written by one thread, so the values
  /// are the same bits for any count. Throws std::invalid_argument for n < 1.
  void set_threads(int n);
  /// The thread count set_threads() gave (1 by default).
  int threads() const;
  /// The Hessian's pattern follows the model: Gauss-Newton with knot-sum costs couples
  /// only the variables of one knot, so the pattern shrinks to the knot blocks.
  /// collocation::solve() sets it from SolveOptions::hessian; limited_memory leaves the
  /// exact Hessian here (Ipopt then does not ask for it).
  void set_hessian_model(HessianMode h);
  /// Which Hessian hessian_values() returns now (exact by default).
  HessianMode hessian_model() const { return hessian_model_; }
  /// Start point from a guess (states nx x (N+1), controls nu x (N+1), t_f).
  void set_guess(const Guess& g);
  /// Start point as a whole decision vector (size n).
  void set_start(const Eigen::VectorXd& y);

  // ---- NlpInterface ----
  int num_variables() const override { return layout_.num_variables(); }
  int num_constraints() const override { return layout_.num_constraints(); }
  int jacobian_nonzeros() const override { return static_cast<int>(jac_rows_.size()); }
  int hessian_nonzeros() const override { return static_cast<int>(hess_rows_.size()); }
  void bounds(solvers::VecRef yl, solvers::VecRef yu, solvers::VecRef cl, solvers::VecRef cu) const override;
  Eigen::VectorXd start_point() const override { return start_; }
  double objective(const solvers::ConstVecRef& y) override;
  void constraints(const solvers::ConstVecRef& y, solvers::VecRef c) override;
  void objective_gradient(const solvers::ConstVecRef& y, solvers::VecRef grad) override;
  void jacobian_structure(solvers::IndexVec& rows, solvers::IndexVec& cols) const override;
  void jacobian_values(const solvers::ConstVecRef& y, solvers::VecRef values) override;
  void hessian_structure(solvers::IndexVec& rows, solvers::IndexVec& cols) const override;
  void hessian_values(const solvers::ConstVecRef& y, double sigma, const solvers::ConstVecRef& lambda,
                      solvers::VecRef values) override;

  /// sigma times the Hessian of the cost alone (HessianMode::gauss_newton): at
  /// each knot (and, for Simpson's rule, each midpoint through dz_c/dv, whose own
  /// curvature is dropped) the running cost's Hessian, and the terminal cost's.
  void gauss_newton_hessian(const ConstVecRef& y, double sigma, VecRef values);

  /// The Solution of an NLP result of this transcription: knots, cost, f at the knots
  /// (for the interpolant) and the defects' multipliers (evaluates f at the knots once).
  Solution solution_from(solvers::NlpResult result);

  /// f at knot j (nx) at the last evaluated point.
  Eigen::VectorXd knot_derivative(int j) const { return Fk_[j].head(nx_); }

 protected:
  /// Validates `data` (std::invalid_argument on bad input) and builds the sparsity
  /// patterns. `data` must outlive the core (the derived class holds it);
  /// `has_terminal_cost` says whether phi is not the zero placeholder. The start point is
  /// all zeros, t_f at the middle of its bounds or at its lower bound when the upper is
  /// infinite.
  TranscriptionCore(const ProblemData& data, bool has_terminal_cost);

  /// What modify() must not change: the sizes and the declared inputs.
  struct Structure {
    /// The layout and the declared inputs before the edit.
    ///@{
    Layout layout;
    std::vector<int> path_inputs, boundary_inputs;
    bool has_rate = false;
    ///@}
  };
  /// The structure now, to compare after an edit of the problem.
  Structure structure() const;
  /// After the derived class edited its problem: validates it again, throws
  /// std::invalid_argument when a size or declared input differs from `before`, and drops
  /// the cached evaluations.
  void after_edit(const Structure& before);

  /// The point functions, implemented by the derived class with AD at the problem's own
  /// sizes. Each may be called from several threads at once (set_threads): it must not
  /// write shared state. Outputs arrive sized.
  ///@{
  /// F(z) = [f(x, u, t); L(x, u, t)] (nx + 1) at z = (x, u, t) (nz).
  virtual void point_value(const VecZ& z, VecF& F) const = 0;
  /// F(z) and its Jacobian dF/dz ((nx + 1) x nz).
  virtual void point_jacobian(const VecZ& z, VecF& F, MatFZ& J) const = 0;
  /// The Hessian (nz x nz) of w^T F at z.
  virtual void point_hessian(const VecZ& z, const VecF& w, MatZZ& H) const = 0;
  /// sigma times a model of L's Hessian (nz x nz) at z for the Gauss-Newton Hessian:
  /// 2 J_r^T J_r for a declared sum of squares, else L's own.
  virtual void running_cost_model_hessian(const VecZ& z, double sigma, MatZZ& H) const = 0;
  /// g(x, u) (ng) at z.
  virtual void path_value(const VecZ& z, Eigen::VectorXd& g) const = 0;
  /// g and its Jacobian (ng x nz; the t column zero).
  virtual void path_jacobian(const VecZ& z, Eigen::VectorXd& g, MatGZ& G) const = 0;
  /// The Hessian (nz x nz) of w^T g at z, w of size ng.
  virtual void path_hessian(const VecZ& z, const Eigen::VectorXd& w, MatZZ& H) const = 0;
  /// [r(x_0, x_N, t_f); phi(x_N, t_f)] (nr + 1) at b = (x_0, x_N, t_f) (nb).
  virtual void boundary_value(const VecB& b, Eigen::VectorXd& out) const = 0;
  /// [r; phi] and its Jacobian ((nr + 1) x nb).
  virtual void boundary_jacobian(const VecB& b, Eigen::VectorXd& out, MatRB& J) const = 0;
  /// The Hessian (nb x nb) of w^T [r; phi], w of size nr + 1, in the directions of
  /// ProblemData::boundary_inputs (all when empty); zero elsewhere.
  virtual void boundary_hessian(const VecB& b, const Eigen::VectorXd& w, MatBB& H) const = 0;
  ///@}

 private:
  static int tri(int a) { return a * (a + 1) / 2; }
  const ProblemData& data() const { return *data_; }

  struct RateTerm {
    double cost = 0.0, c = 0.0;
    Eigen::VectorXd Wd;
  };
  RateTerm control_rate_term(int j, const ConstVecRef& y) const;
  void add_control_rate_hessian(const ConstVecRef& y, double sigma, VecRef values) const;
  int rate_variable(int j, int a) const;
  template <class M>
  static void add_lower(const M& H, const int* map, VecRef values);
  /// The lower triangle of c Zc_j^T H Zc_j (nv x nv) into `out` for a point Hessian H
  /// (nz x nz) at interval j's midpoint; HZ is workspace (nz x nv).
  void midpoint_congruence_lower(int j, const MatZZ& H, double c, MatZV& HZ, MatVV& out) const;
  void add_boundary_hessian(const ConstVecRef& y, const Eigen::VectorXd& wb, VecRef values) const;
  void add_knot_hessian(int j, MatZZ& Hk, VecRef values) const;
  double step(int j, const ConstVecRef& y) const { return (tau_(j + 1) - tau_(j)) * y(layout_.tf_index()); }
  VecB boundary_point(const ConstVecRef& y) const;
  VecV knot_pullback(int j, int side, const VecZ& g) const;
  void update_values(const ConstVecRef& y);
  void update_first_order(const ConstVecRef& y);
  template <class Body>
  void for_each_point(int n, const Body& body);
  void build_jacobian_structure();
  void build_hessian_structure();
  void fd_jacobian(const ConstVecRef& y, VecRef values);
  void fd_gradient(const ConstVecRef& y, VecRef grad);

  const ProblemData* data_;
  Layout layout_;
  Eigen::VectorXd tau_;
  int nx_ = 0, nu_ = 0, nz_ = 0, nv_ = 0, nb_ = 0;
  bool has_boundary_ = false;
  bool has_rate_ = false;  // a control-rate cost (ProblemData::control_rate_weight)
  JacobianMode jacobian_mode_ = JacobianMode::automatic;
  std::unique_ptr<ParallelFor> pool_;  ///< set_threads(n > 1) only
  HessianMode hessian_model_ = HessianMode::exact;
  Eigen::VectorXd start_;

  std::vector<int> jac_rows_, jac_cols_;
  std::vector<int> path_columns_;  ///< point entries (x, u) the path constraints' rows have
  std::vector<std::vector<int>> fd_column_entries_;
  std::vector<int> hess_rows_, hess_cols_;
  std::vector<int> interval_hmap_, knot_hmap_, boundary_hmap_, rate_hmap_;
  /// The boundary point's entries in the Hessian: the declared boundary_inputs, or all.
  std::vector<int> boundary_inputs_;

  // Value level (refreshed when Y changes).
  Eigen::VectorXd y_values_;
  std::vector<VecZ> zk_, zm_;  ///< knot and midpoint points (x, u, t)
  std::vector<VecF> Fk_, Fm_, Q_;
  Eigen::MatrixXd gk_;
  Eigen::VectorXd r_;
  double phi_ = 0.0;
  // First-order level.
  Eigen::VectorXd y_first_;
  std::vector<MatFZ> Jk_, Jm_;
  std::vector<MatZV> Zc_;
  std::vector<MatFV> dQ_;
  std::vector<MatGZ> Gk_;
  Eigen::MatrixXd R_;
  Eigen::VectorXd dphi_;
};

/// Whether src/ compiles a TranscriptionCore<NX, NU> with these fixed sizes: the sizes of
/// hrom's own problems (the cart-pole of the benchmark and tests, the walk's thrust
/// problem and the benchmark's 12-state problem). Every other problem uses the
/// run-time-size core.
template <int NX, int NU>
struct CompiledCore : std::false_type {};
/// The sizes src/collocation/transcription_core_*.cpp compile, one a file.
///@{
template <>
struct CompiledCore<4, 1> : std::true_type {};
template <>
struct CompiledCore<12, 4> : std::true_type {};
template <>
struct CompiledCore<13, 4> : std::true_type {};
///@}

/// The core a problem of sizes NX, NU runs on: its own sizes when CompiledCore has
/// them, else run-time sizes.
template <int NX, int NU>
using CoreFor = std::conditional_t<CompiledCore<NX, NU>::value, TranscriptionCore<NX, NU>,
                                   TranscriptionCore<Eigen::Dynamic, Eigen::Dynamic>>;

extern template class TranscriptionCore<Eigen::Dynamic, Eigen::Dynamic>;
extern template class TranscriptionCore<4, 1>;
extern template class TranscriptionCore<12, 4>;
extern template class TranscriptionCore<13, 4>;

}  // namespace hrom::collocation
