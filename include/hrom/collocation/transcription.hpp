#pragma once
/// \file
/// Hermite–Simpson transcription (compressed form, docs/model.md §12) of a Problem into
/// an NLP: defects, path and boundary constraints, cost, the sparse constraint
/// Jacobian by forward AD and the exact Hessian of the Lagrangian by second-order
/// forward AD (Dual2), composed per interval by the chain rule.
///
/// Per interval j, with v = (x_j, u_j, x_{j+1}, u_{j+1}, t_f), Delta_j = tau_{j+1} - tau_j,
/// h = Delta_j t_f and the augmented point function F(z) = [f(x,u,t); L(x,u,t)]:
///   A = F(z_j), B = F(z_{j+1}), x_c = (x_j + x_{j+1})/2 + h (f_j - f_{j+1})/8,
///   C = F(x_c, u_c, t_c), Q = A + 4 C + B,
///   defect_j = x_{j+1} - x_j - h/6 Q_x,      Simpson cost_j = h/6 Q_L.
/// Knot values and Jacobians are computed once per knot and shared by both
/// neighbouring intervals; the sparsity patterns are built once from the Layout.
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "hrom/collocation/guess.hpp"
#include "hrom/collocation/layout.hpp"
#include "hrom/solvers/nlp.hpp"
#include "hrom/collocation/parallel.hpp"
#include "hrom/collocation/point_derivatives.hpp"
#include "hrom/collocation/problem.hpp"
#include "hrom/math/finite_differences.hpp"

namespace hrom::collocation {

// The NLP interface a transcription implements (solvers/nlp.hpp), under the names the
// collocation's users know it by.
using solvers::ConstVecRef;
using solvers::HessianMode;
using solvers::IndexVec;
using solvers::NlpInterface;
using solvers::VecRef;

/// How constraint Jacobian and cost gradient are computed.
enum class JacobianMode {
  automatic,          ///< forward AD, block-sparse (default)
  central_differences ///< dense central differences of c(Y) and f(Y), column by column
                      ///< (fmincon's default; a baseline, O(n) evaluations of c)
};

namespace detail {
/// Whether a running cost is a sum of squares L = |r(x, u, t)|^2 that exposes r: it has
/// `static constexpr int kResiduals` and `residual(x, u, t, r)` with r of that size.
template <class L, class = void>
struct has_residual : std::false_type {};
template <class L>
struct has_residual<L, std::void_t<decltype(L::kResiduals)>> : std::true_type {};
/// The problem's second-order AD: `P::kSecondOrderAD` when P declares it, else Dual2.
template <class P, class = void>
struct second_order_of {
  static constexpr SecondOrderAD value = SecondOrderAD::dual2;  ///< the default
};
template <class P>
struct second_order_of<P, std::void_t<decltype(P::kSecondOrderAD)>> {
  static constexpr SecondOrderAD value = P::kSecondOrderAD;  ///< the problem's choice
};
}  // namespace detail

template <class P>
/// The Hermite-Simpson transcription of problem P (a Problem) as an NLP over
/// Y = (x_0 .. x_N, u_0 .. u_N, t_f) (Layout): Ipopt solves it through solve() or
/// solve_nlp(). Keep one alive to re-solve with a warm start (MPC): the sparsity
/// patterns are built once.
class Transcription final : public solvers::NlpInterface {
 public:
  /// The problem's compile-time sizes (Eigen::Dynamic allowed) and whether both are fixed.
  ///@{
  static constexpr int NX = P::kNX;
  static constexpr int NU = P::kNU;
  static constexpr bool kFixedSize = NX != Eigen::Dynamic && NU != Eigen::Dynamic;
  ///@}
  static constexpr int NZ = kFixedSize ? NX + NU + 1 : Eigen::Dynamic;      ///< point (x,u,t)
  static constexpr int NF = NX != Eigen::Dynamic ? NX + 1 : Eigen::Dynamic;  ///< (f, L)
  static constexpr int NV = kFixedSize ? 2 * (NX + NU) + 1 : Eigen::Dynamic;  ///< interval slice
  static constexpr int NB = NX != Eigen::Dynamic ? 2 * NX + 1 : Eigen::Dynamic;  ///< (x0,xN,tf)
  /// How the exact Hessian differentiates to second order: Dual2 unless the problem type
  /// says otherwise with `static constexpr SecondOrderAD kSecondOrderAD`.
  static constexpr SecondOrderAD kSecondOrder = detail::second_order_of<P>::value;
  /// Vectors and matrices of the point, (f, L), interval-slice and boundary sizes
  /// (fixed-size when the problem's sizes are).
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
  ///@}

  /// Validates the problem (std::invalid_argument on bad input) and builds the
  /// sparsity patterns. The start point is the guess (default: all zeros, t_f at
  /// the middle of its bounds or at its lower bound when the upper is infinite).
  explicit Transcription(P problem) : problem_(std::move(problem)) {
    problem_.validate();
    layout_ = Layout(problem_.nx, problem_.nu, problem_.num_intervals, problem_.num_path,
                     problem_.num_boundary);
    tau_ = problem_.knot_fractions();
    nx_ = problem_.nx;
    nu_ = problem_.nu;
    nz_ = nx_ + nu_ + 1;
    nv_ = layout_.interval_size();
    nb_ = 2 * nx_ + 1;
    has_boundary_ = problem_.num_boundary > 0 ||
                    !std::is_same<typename P::TerminalCostType, NoTerminalCost>::value;
    has_rate_ = problem_.control_rate_weight.size() > 0;
    start_ = Eigen::VectorXd::Zero(layout_.num_variables());
    start_(layout_.tf_index()) = std::isfinite(problem_.tf_upper)
                                     ? 0.5 * (problem_.tf_lower + problem_.tf_upper)
                                     : problem_.tf_lower;
    const int N = layout_.N;
    zk_.assign(N + 1, VecZ::Zero(nz_));
    Fk_.assign(N + 1, VecF::Zero(nx_ + 1));
    Jk_.assign(N + 1, MatFZ::Zero(nx_ + 1, nz_));
    zm_.assign(N, VecZ::Zero(nz_));
    Fm_.assign(N, VecF::Zero(nx_ + 1));
    Q_.assign(N, VecF::Zero(nx_ + 1));
    Jm_.assign(N, MatFZ::Zero(nx_ + 1, nz_));
    Zc_.assign(N, MatZV::Zero(nz_, nv_));
    dQ_.assign(N, MatFV::Zero(nx_ + 1, nv_));
    gk_.setZero(problem_.num_path, N + 1);
    Gk_.assign(N + 1, Eigen::MatrixXd::Zero(problem_.num_path, nz_));
    build_jacobian_structure();
    build_hessian_structure();
  }

  /// The problem as transcribed (after modify(), the modified one).
  const P& problem() const { return problem_; }
  /// Where each knot's states and controls, t_f and each constraint sit in Y and c.
  const Layout& layout() const { return layout_; }
  /// The knot fractions tau_j (N+1), t_j = t0 + tau_j t_f.
  const Eigen::VectorXd& tau() const { return tau_; }
  /// AD (default) or central differences for the constraint Jacobian and the cost gradient.
  void set_jacobian_mode(JacobianMode mode) { jacobian_mode_ = mode; }
  /// Threads for the per-knot and per-midpoint derivatives (>= 1; default 1): the knots'
  /// and then the midpoints' Jacobians are split among the caller and n - 1 helper
  /// threads (ParallelFor); each point's block is written by one thread, so the values
  /// are the same bits for any count. Throws std::invalid_argument for n < 1.
  void set_threads(int n) {
    if (n < 1) throw std::invalid_argument("collocation: set_threads needs n >= 1, got " + std::to_string(n));
    if (n != threads()) pool_ = n == 1 ? nullptr : std::make_unique<ParallelFor>(n);
  }
  /// The thread count set_threads() gave (1 by default).
  int threads() const { return pool_ ? pool_->threads() : 1; }
  /// How the Jacobian and gradient are computed now.
  JacobianMode jacobian_mode() const { return jacobian_mode_; }
  /// The Hessian's pattern follows the model: Gauss-Newton with knot-sum costs couples
  /// only the variables of one knot, so the pattern shrinks to the knot blocks.
  /// collocation::solve() sets it from SolveOptions::hessian; limited_memory leaves the
  /// exact Hessian here (Ipopt then does not ask for it).
  void set_hessian_model(HessianMode h) {
    if (h == hessian_model_) return;
    hessian_model_ = h;
    build_hessian_structure();
  }
  /// Which Hessian hessian_values() returns now (exact by default).
  HessianMode hessian_model() const { return hessian_model_; }
  /// Change the problem in place for a re-solve (a receding horizon: new initial state,
  /// t0, cost parameters). `edit(P&)` must keep every size (nx, nu, N, path and boundary
  /// counts and the declared path and boundary inputs); the problem is validated again
  /// and the cached evaluations dropped. Throws std::invalid_argument when one changed.
  template <class Edit>
  void modify(Edit&& edit) {
    const Layout before = layout_;
    const std::vector<int> path_inputs = problem_.path_constraint_inputs,
                           boundary_inputs = problem_.boundary_inputs;
    edit(problem_);
    problem_.validate();
    if (problem_.nx != before.nx || problem_.nu != before.nu || problem_.num_intervals != before.N ||
        problem_.num_path != before.ng || problem_.num_boundary != before.nr)
      throw std::invalid_argument("collocation: modify() changed a problem size");
    if (problem_.path_constraint_inputs != path_inputs || problem_.boundary_inputs != boundary_inputs ||
        (problem_.control_rate_weight.size() > 0) != has_rate_)
      throw std::invalid_argument("collocation: modify() changed declared inputs (the sparsity pattern)");
    tau_ = problem_.knot_fractions();
    y_values_.resize(0);
    y_first_.resize(0);
  }
  /// Start point from a guess (states nx x (N+1), controls nu x (N+1), t_f).
  void set_guess(const Guess& g) { start_ = pack_guess(layout_, g); }
  /// Start point as a whole decision vector (size n).
  void set_start(const Eigen::VectorXd& y) {
    detail::require_size(y, layout_.num_variables(), "start point Y");
    start_ = y;
  }

  // ---- NlpInterface ----
  int num_variables() const override { return layout_.num_variables(); }
  int num_constraints() const override { return layout_.num_constraints(); }
  int jacobian_nonzeros() const override { return static_cast<int>(jac_rows_.size()); }
  int hessian_nonzeros() const override { return static_cast<int>(hess_rows_.size()); }

  void bounds(solvers::VecRef yl, solvers::VecRef yu, solvers::VecRef cl, solvers::VecRef cu) const override {
    const Layout& L = layout_;
    for (int j = 0; j <= L.N; ++j) {
      const Bounds xb = problem_.state_bounds_at(j), ub = problem_.control_bounds_at(j);
      yl.segment(L.state_index(j), nx_) = xb.lower;
      yu.segment(L.state_index(j), nx_) = xb.upper;
      yl.segment(L.control_index(j), nu_) = ub.lower;
      yu.segment(L.control_index(j), nu_) = ub.upper;
    }
    yl(L.tf_index()) = problem_.tf_lower;
    yu(L.tf_index()) = problem_.tf_upper;
    cl.head(L.N * nx_).setZero();
    cu.head(L.N * nx_).setZero();
    for (int j = 0; j <= L.N && L.ng > 0; ++j) {
      cl.segment(L.path_row(j), L.ng) = problem_.path_bounds.lower;
      cu.segment(L.path_row(j), L.ng) = problem_.path_bounds.upper;
    }
    cl.segment(L.boundary_row(), L.nr) = problem_.boundary.lower;
    cu.segment(L.boundary_row(), L.nr) = problem_.boundary.upper;
  }

  Eigen::VectorXd start_point() const override { return start_; }

  double objective(const solvers::ConstVecRef& y) override {
    update_values(y);
    double J = phi_;
    if (problem_.quadrature == CostQuadrature::simpson) {
      for (int j = 0; j < layout_.N; ++j) J += step(j, y) / 6.0 * Q_[j](nx_);
    } else {
      for (int j = 0; j <= layout_.N; ++j) J += Fk_[j](nx_);
    }
    if (has_rate_)
      for (int j = 0; j < layout_.N; ++j) J += control_rate_term(j, y).cost;
    return J;
  }

  void constraints(const solvers::ConstVecRef& y, solvers::VecRef c) override {
    update_values(y);
    const Layout& L = layout_;
    for (int j = 0; j < L.N; ++j)
      c.segment(L.defect_row(j), nx_) = y.segment(L.state_index(j + 1), nx_) -
                                        y.segment(L.state_index(j), nx_) -
                                        step(j, y) / 6.0 * Q_[j].head(nx_);
    for (int j = 0; j <= L.N; ++j) c.segment(L.path_row(j), L.ng) = gk_.col(j);
    c.segment(L.boundary_row(), L.nr) = r_;
  }

  void objective_gradient(const solvers::ConstVecRef& y, solvers::VecRef grad) override {
    if (jacobian_mode_ == JacobianMode::central_differences) {
      fd_gradient(y, grad);
      return;
    }
    update_first_order(y);
    const Layout& L = layout_;
    grad.setZero();
    if (problem_.quadrature == CostQuadrature::simpson) {
      for (int j = 0; j < L.N; ++j) {
        const double h = step(j, y), delta = tau_(j + 1) - tau_(j);
        for (int k = 0; k < nv_; ++k) grad(L.interval_variable(j, k)) += h / 6.0 * dQ_[j](nx_, k);
        grad(L.tf_index()) += delta / 6.0 * Q_[j](nx_);
      }
    } else {
      for (int j = 0; j <= L.N; ++j) {
        for (int k = 0; k + 1 < nz_; ++k) grad(L.knot_variable(j, k)) += Jk_[j](nx_, k);
        grad(L.tf_index()) += tau_(j) * Jk_[j](nx_, nz_ - 1);
      }
    }
    if (has_boundary_)
      for (int k = 0; k < nb_; ++k) grad(L.boundary_variable(k)) += dphi_(k);
    if (has_rate_)
      for (int j = 0; j < L.N; ++j) {
        const RateTerm r = control_rate_term(j, y);
        grad.segment(L.control_index(j), nu_) -= 2.0 * r.c * r.Wd;
        grad.segment(L.control_index(j + 1), nu_) += 2.0 * r.c * r.Wd;
        grad(L.tf_index()) -= r.cost / y(L.tf_index());
      }
  }

  void jacobian_structure(solvers::IndexVec& rows, solvers::IndexVec& cols) const override {
    rows = Eigen::Map<const IndexVec>(jac_rows_.data(), static_cast<Eigen::Index>(jac_rows_.size()));
    cols = Eigen::Map<const IndexVec>(jac_cols_.data(), static_cast<Eigen::Index>(jac_cols_.size()));
  }

  void jacobian_values(const solvers::ConstVecRef& y, solvers::VecRef values) override {
    if (jacobian_mode_ == JacobianMode::central_differences) {
      fd_jacobian(y, values);
      return;
    }
    update_first_order(y);
    const Layout& L = layout_;
    Eigen::Index e = 0;
    Eigen::Matrix<double, NX, NV> D(nx_, nv_);
    for (int j = 0; j < L.N; ++j) {
      const double h = step(j, y), delta = tau_(j + 1) - tau_(j);
      D = -h / 6.0 * dQ_[j].topRows(nx_);
      D.col(nv_ - 1) -= delta / 6.0 * Q_[j].head(nx_);
      for (int i = 0; i < nx_; ++i) {
        D(i, i) -= 1.0;
        D(i, nx_ + nu_ + i) += 1.0;
      }
      for (int i = 0; i < nx_; ++i)
        for (int k = 0; k < nv_; ++k) values(e++) = D(i, k);
    }
    for (int j = 0; j <= L.N; ++j)
      for (int i = 0; i < L.ng; ++i)
        for (int k : path_columns_) values(e++) = Gk_[j](i, k);
    for (int i = 0; i < L.nr; ++i)
      for (int k = 0; k < nb_; ++k) values(e++) = R_(i, k);
  }

  void hessian_structure(solvers::IndexVec& rows, solvers::IndexVec& cols) const override {
    rows = Eigen::Map<const IndexVec>(hess_rows_.data(), static_cast<Eigen::Index>(hess_rows_.size()));
    cols = Eigen::Map<const IndexVec>(hess_cols_.data(), static_cast<Eigen::Index>(hess_cols_.size()));
  }

  void hessian_values(const solvers::ConstVecRef& y, double sigma, const solvers::ConstVecRef& lambda,
                      solvers::VecRef values) override {
    if (hessian_model_ == HessianMode::gauss_newton) {
      gauss_newton_hessian(y, sigma, values);
      return;
    }
    update_first_order(y);
    const Layout& L = layout_;
    values.setZero();
    const bool simpson = problem_.quadrature == CostQuadrature::simpson;
    // Weights of F at each knot, accumulated from both neighbouring intervals so
    // each knot's second derivatives are computed once.
    std::vector<VecF> W(L.N + 1, VecF::Zero(nx_ + 1));
    if (!simpson)
      for (auto& w : W) w(nx_) = sigma;
    const auto F = augmented_function();
    MatZZ Hc(nz_, nz_);
    MatZV HcZ(nz_, nv_);
    MatVV Hloc(nv_, nv_);
    VecF mu(nx_ + 1), nu_w(nx_ + 1);
    VecV g_ab(nv_), g_c(nv_), g_d(nv_), r(nv_);
    for (int j = 0; j < L.N; ++j) {
      const double h = step(j, y), delta = tau_(j + 1) - tau_(j);
      mu.head(nx_) = lambda.segment(L.defect_row(j), nx_);
      mu(nx_) = simpson ? -sigma : 0.0;
      // gamma = d(mu^T F)/dx_c: the weight x_c's own second derivatives carry.
      const VecZ JcTmu = Jm_[j].transpose() * mu;
      nu_w.head(nx_) = JcTmu.head(nx_);
      nu_w(nx_) = 0.0;
      W[j] += -h / 6.0 * mu - h * h / 12.0 * nu_w;
      W[j + 1] += -h / 6.0 * mu + h * h / 12.0 * nu_w;
      point_weighted_hessian<NF, NZ, kSecondOrder>(F, zm_[j], mu, Hc);
      // Coefficient-based products: at these sizes Eigen's blocked GEMM costs more.
      HcZ.noalias() = Hc.lazyProduct(Zc_[j]);
      Hloc.noalias() = (-2.0 * h / 3.0) * Zc_[j].transpose().lazyProduct(HcZ);
      // t_f enters through h as well: rank-two terms in the t_f row/column.
      g_ab = knot_pullback(j, 0, Jk_[j].transpose() * mu) +
             knot_pullback(j, 1, Jk_[j + 1].transpose() * mu);
      g_c.noalias() = Zc_[j].transpose() * JcTmu;
      g_d = knot_pullback(j, 0, Jk_[j].transpose() * nu_w) -
            knot_pullback(j, 1, Jk_[j + 1].transpose() * nu_w);
      r = (-delta / 6.0) * g_ab - (2.0 * delta / 3.0) * g_c - (h * delta / 12.0) * g_d;
      Hloc.col(nv_ - 1) += r;
      Hloc.row(nv_ - 1) += r.transpose();
      add_lower(Hloc, &interval_hmap_[static_cast<std::size_t>(j) * tri(nv_)], values);
    }
    MatZZ Hk(nz_, nz_), Hg(nz_, nz_);
    Eigen::Matrix<double, Eigen::Dynamic, 1> lg(L.ng);
    for (int j = 0; j <= L.N; ++j) {
      point_weighted_hessian<NF, NZ, kSecondOrder>(F, zk_[j], W[j], Hk);
      if (L.ng > 0) {
        lg = lambda.segment(L.path_row(j), L.ng);
        point_weighted_hessian<Eigen::Dynamic, NZ, kSecondOrder>(path_function(), zk_[j], lg, Hg);
        Hk += Hg;
      }
      add_knot_hessian(j, Hk, values);
    }
    if (has_boundary_) {
      Eigen::VectorXd wb(L.nr + 1);
      wb.head(L.nr) = lambda.segment(L.boundary_row(), L.nr);
      wb(L.nr) = sigma;
      add_boundary_hessian(y, wb, values);
    }
    add_control_rate_hessian(y, sigma, values);
  }

  /// sigma times the Hessian of the cost alone (HessianMode::gauss_newton): at
  /// each knot (and, for Simpson's rule, each midpoint through dz_c/dv, whose own
  /// curvature is dropped) the running cost's Hessian, and the terminal cost's.
  void gauss_newton_hessian(const ConstVecRef& y, double sigma, VecRef values) {
    update_first_order(y);
    const Layout& L = layout_;
    values.setZero();
    const bool simpson = problem_.quadrature == CostQuadrature::simpson;
    const auto Lfun = running_function();
    const Eigen::Matrix<double, 1, 1> w = Eigen::Matrix<double, 1, 1>::Constant(sigma);
    MatZZ Hk(nz_, nz_);
    std::vector<double> knot_weight(L.N + 1, simpson ? 0.0 : 1.0);
    if (simpson) {
      MatVV Hloc(nv_, nv_);
      VecV r(nv_);
      for (int j = 0; j < L.N; ++j) {
        const double h = step(j, y), delta = tau_(j + 1) - tau_(j);
        knot_weight[j] += h / 6.0;
        knot_weight[j + 1] += h / 6.0;
        running_cost_hessian(Lfun, zm_[j], w, Hk);
        Hloc.noalias() = (4.0 * h / 6.0) * (Zc_[j].transpose() * Hk * Zc_[j]);
        // The step h = Delta t_f multiplies the interval's cost: its first-order cross terms.
        r = (delta / 6.0 * sigma) * dQ_[j].row(nx_).transpose();
        Hloc.col(nv_ - 1) += r;
        Hloc.row(nv_ - 1) += r.transpose();
        add_lower(Hloc, &interval_hmap_[static_cast<std::size_t>(j) * tri(nv_)], values);
      }
    }
    for (int j = 0; j <= L.N; ++j) {
      running_cost_hessian(Lfun, zk_[j], w, Hk);
      Hk *= knot_weight[j];
      add_knot_hessian(j, Hk, values);
    }
    if (has_boundary_) {
      Eigen::VectorXd wb = Eigen::VectorXd::Zero(L.nr + 1);
      wb(L.nr) = sigma;
      add_boundary_hessian(y, wb, values);
    }
    add_control_rate_hessian(y, sigma, values);
  }

  // ---- access to the cached values (valid after any evaluation at y) ----
  /// f at knot j (nx) at the last evaluated point.
  Eigen::VectorXd knot_derivative(int j) const { return Fk_[j].head(nx_); }

 private:
  static int tri(int a) { return a * (a + 1) / 2; }

  /// Interval j's control-rate cost c (u_j+1 - u_j)^T W (u_j+1 - u_j), c = 1 / h_j, with
  /// W (u_j+1 - u_j), for its derivatives.
  struct RateTerm {
    double cost = 0.0, c = 0.0;
    Eigen::VectorXd Wd;
  };
  RateTerm control_rate_term(int j, const ConstVecRef& y) const {
    const Layout& L = layout_;
    RateTerm r;
    r.c = 1.0 / step(j, y);
    const Eigen::VectorXd d = y.segment(L.control_index(j + 1), nu_) - y.segment(L.control_index(j), nu_);
    r.Wd = problem_.control_rate_weight * d;
    r.cost = r.c * d.dot(r.Wd);
    return r;
  }
  /// Adds sigma times the control-rate cost's Hessian, per interval over (u_j, u_j+1, t_f):
  /// with c = 1/h_j = 1/(Delta tau_j t_f), 2cW on each control block, -2cW between them,
  /// -+2cWd/t_f against t_f and 2 J_j/t_f^2 on t_f itself.
  void add_control_rate_hessian(const ConstVecRef& y, double sigma, VecRef values) const {
    if (!has_rate_) return;
    const int m = 2 * nu_ + 1;
    const double tf = y(layout_.tf_index());
    const Eigen::MatrixXd& W = problem_.control_rate_weight;
    Eigen::MatrixXd M(m, m);
    for (int j = 0; j < layout_.N; ++j) {
      const RateTerm r = control_rate_term(j, y);
      M.setZero();
      M.topLeftCorner(nu_, nu_) = 2.0 * r.c * W;
      M.block(nu_, nu_, nu_, nu_) = 2.0 * r.c * W;
      M.block(nu_, 0, nu_, nu_) = -2.0 * r.c * W;
      M.block(2 * nu_, 0, 1, nu_) = (2.0 * r.c / tf) * r.Wd.transpose();
      M.block(2 * nu_, nu_, 1, nu_) = (-2.0 * r.c / tf) * r.Wd.transpose();
      M(2 * nu_, 2 * nu_) = 2.0 * r.cost / (tf * tf);
      M *= sigma;
      add_lower(M, &rate_hmap_[static_cast<std::size_t>(j) * tri(m)], values);
    }
  }
  /// The decision variable of entry a of interval j's (u_j, u_j+1, t_f).
  int rate_variable(int j, int a) const {
    if (a < nu_) return layout_.control_index(j) + a;
    if (a < 2 * nu_) return layout_.control_index(j + 1) + a - nu_;
    return layout_.tf_index();
  }
  /// values(map[tri(a) + b]) += H(a, b) over the lower triangle b <= a of the square H.
  template <class M>
  static void add_lower(const M& H, const int* map, VecRef values) {
    for (int a = 0; a < H.rows(); ++a)
      for (int b = 0; b <= a; ++b) values(map[tri(a) + b]) += H(a, b);
  }
  /// Adds the Hessian of wb^T [r; phi] at the boundary point of y, in the directions of
  /// boundary_inputs_ only.
  void add_boundary_hessian(const ConstVecRef& y, const Eigen::VectorXd& wb, VecRef values) const {
    MatBB Hb(nb_, nb_);
    if (problem_.boundary_inputs.empty())
      point_weighted_hessian<Eigen::Dynamic, NB, kSecondOrder>(boundary_function(), boundary_point(y), wb, Hb);
    else
      point_weighted_hessian_subset<Eigen::Dynamic, NB, kSecondOrder>(boundary_function(), boundary_point(y), wb,
                                                        problem_.boundary_inputs, Hb);
    const std::size_t ni = boundary_inputs_.size();
    for (std::size_t a = 0; a < ni; ++a)
      for (std::size_t b = 0; b <= a; ++b)
        values(boundary_hmap_[tri(static_cast<int>(a)) + static_cast<int>(b)]) +=
            Hb(boundary_inputs_[a], boundary_inputs_[b]);
  }
  /// Adds the Hessian Hk (nz x nz) of a point function at knot j in (x_j, u_j, t): with
  /// t = t0 + tau_j t_f, its t row and column scale by tau_j onto t_f. Hk is scaled in place.
  void add_knot_hessian(int j, MatZZ& Hk, VecRef values) const {
    Hk.row(nz_ - 1) *= tau_(j);
    Hk.col(nz_ - 1) *= tau_(j);
    add_lower(Hk, &knot_hmap_[static_cast<std::size_t>(j) * tri(nz_)], values);
  }

  double step(int j, const ConstVecRef& y) const {
    return (tau_(j + 1) - tau_(j)) * y(layout_.tf_index());
  }

  /// F(z) = [f(x,u,t); L(x,u,t)] as a generic callable for point_derivatives.
  auto augmented_function() const {
    return [this](const auto& z, auto& out) {
      using S = typename std::decay_t<decltype(z)>::Scalar;
      const Eigen::Matrix<S, NX, 1> x = z.head(nx_);
      const Eigen::Matrix<S, NU, 1> u = z.segment(nx_, nu_);
      const S t = z(nx_ + nu_);
      Eigen::Matrix<S, NX, 1> xdot(nx_);
      problem_.dynamics(x, u, t, xdot);
      out.head(nx_) = xdot;
      out(nx_) = problem_.running_cost(x, u, t);
    };
  }
  /// sigma times the Hessian of L at z for the Gauss-Newton model: 2 J_r^T J_r when L is
  /// a declared sum of squares |r|^2 (first derivatives only), else L's exact Hessian.
  template <class Fun>
  void running_cost_hessian(const Fun& Lfun, const VecZ& z, const Eigen::Matrix<double, 1, 1>& w, MatZZ& H) const {
    using Cost = typename P::RunningCostType;
    if constexpr (detail::has_residual<Cost>::value) {
      constexpr int NR = Cost::kResiduals;
      const auto rfun = [this](const auto& zz, auto& out) {
        using S = typename std::decay_t<decltype(zz)>::Scalar;
        const Eigen::Matrix<S, NX, 1> x = zz.head(nx_);
        const Eigen::Matrix<S, NU, 1> u = zz.segment(nx_, nu_);
        problem_.running_cost.residual(x, u, S(zz(nx_ + nu_)), out);
      };
      Eigen::Matrix<double, NR, 1> r;
      Eigen::Matrix<double, NR, NZ> Jr;
      point_jacobian<NR, NZ>(rfun, z, NR, r, Jr);
      H.noalias() = (2.0 * w(0)) * (Jr.transpose() * Jr);
      return;
    }
    if (problem_.running_cost_inputs.empty())
      point_weighted_hessian<1, NZ, kSecondOrder>(Lfun, z, w, H);
    else
      point_weighted_hessian_subset<1, NZ, kSecondOrder>(Lfun, z, w, problem_.running_cost_inputs, H);
  }
  /// L(x, u, t) alone at a point z = (x, u, t), for the Gauss-Newton Hessian.
  auto running_function() const {
    return [this](const auto& z, auto& out) {
      using S = typename std::decay_t<decltype(z)>::Scalar;
      const Eigen::Matrix<S, NX, 1> x = z.head(nx_);
      const Eigen::Matrix<S, NU, 1> u = z.segment(nx_, nu_);
      out(0) = problem_.running_cost(x, u, S(z(nx_ + nu_)));
    };
  }
  /// g(x, u) at a point z = (x, u, t) (t unused).
  auto path_function() const {
    return [this](const auto& z, auto& out) {
      using S = typename std::decay_t<decltype(z)>::Scalar;
      const Eigen::Matrix<S, NX, 1> x = z.head(nx_);
      const Eigen::Matrix<S, NU, 1> u = z.segment(nx_, nu_);
      VecX<S> g(out.size());
      for (Eigen::Index i = 0; i < g.size(); ++i) g(i) = out(i);
      problem_.path_constraint(x, u, g);
      out = g;
    };
  }
  /// [r(x_0, x_N, t_f); phi(x_N, t_f)] at b = (x_0, x_N, t_f).
  auto boundary_function() const {
    return [this](const auto& b, auto& out) {
      using S = typename std::decay_t<decltype(b)>::Scalar;
      const Eigen::Matrix<S, NX, 1> x0 = b.head(nx_);
      const Eigen::Matrix<S, NX, 1> xN = b.segment(nx_, nx_);
      const S tf = b(2 * nx_);
      const int nr = problem_.num_boundary;
      VecX<S> r(nr);
      for (int i = 0; i < nr; ++i) r(i) = out(i);
      problem_.boundary_constraint(x0, xN, tf, r);
      out.head(nr) = r;
      out(nr) = problem_.terminal_cost(xN, tf);
    };
  }

  VecB boundary_point(const ConstVecRef& y) const {
    VecB b(nb_);
    for (int k = 0; k < nb_; ++k) b(k) = y(layout_.boundary_variable(k));
    return b;
  }

  /// S^T g for the knot side (0: z_j, 1: z_{j+1}) of interval j: a gradient over
  /// the point (x, u, t) pulled back onto v (t -> t_f with factor tau).
  VecV knot_pullback(int j, int side, const VecZ& g) const {
    VecV out = VecV::Zero(nv_);
    out.segment(side * (nx_ + nu_), nx_ + nu_) = g.head(nx_ + nu_);
    out(nv_ - 1) = tau_(j + side) * g(nz_ - 1);
    return out;
  }

  static bool same_point(const Eigen::VectorXd& cached, const ConstVecRef& y) {
    return cached.size() == y.size() && (cached.array() == y.array()).all();
  }

  void update_values(const ConstVecRef& y) {
    if (same_point(y_values_, y)) return;
    const Layout& L = layout_;
    const double tf = y(L.tf_index());
    const auto F = augmented_function();
    for (int j = 0; j <= L.N; ++j) {
      zk_[j].head(nx_) = y.segment(L.state_index(j), nx_);
      zk_[j].segment(nx_, nu_) = y.segment(L.control_index(j), nu_);
      zk_[j](nz_ - 1) = problem_.t0 + tau_(j) * tf;
      point_value<NF, NZ>(F, zk_[j], nx_ + 1, Fk_[j]);
    }
    for (int j = 0; j < L.N; ++j) {
      const double h = step(j, y);
      zm_[j].head(nx_) = 0.5 * (zk_[j].head(nx_) + zk_[j + 1].head(nx_)) +
                         h / 8.0 * (Fk_[j].head(nx_) - Fk_[j + 1].head(nx_));
      zm_[j].segment(nx_, nu_) = 0.5 * (zk_[j].segment(nx_, nu_) + zk_[j + 1].segment(nx_, nu_));
      zm_[j](nz_ - 1) = problem_.t0 + 0.5 * (tau_(j) + tau_(j + 1)) * tf;
      point_value<NF, NZ>(F, zm_[j], nx_ + 1, Fm_[j]);
      Q_[j] = Fk_[j] + 4.0 * Fm_[j] + Fk_[j + 1];
    }
    if (L.ng > 0) {
      Eigen::VectorXd g(L.ng);
      for (int j = 0; j <= L.N; ++j) {
        point_value<Eigen::Dynamic, NZ>(path_function(), zk_[j], L.ng, g);
        gk_.col(j) = g;
      }
    }
    r_.setZero(L.nr);
    phi_ = 0.0;
    if (has_boundary_) {
      Eigen::VectorXd out(L.nr + 1);
      point_value<Eigen::Dynamic, NB>(boundary_function(), boundary_point(y), L.nr + 1, out);
      r_ = out.head(L.nr);
      phi_ = out(L.nr);
    }
    y_values_ = y;
  }

  /// body(j) for j in [0, n): on the pool's threads when set_threads gave some.
  template <class Body>
  void for_each_point(int n, const Body& body) {
    if (!pool_) {
      for (int j = 0; j < n; ++j) body(j);
      return;
    }
    pool_->run(n, body);
  }

  void update_first_order(const ConstVecRef& y) {
    update_values(y);
    if (same_point(y_first_, y)) return;
    const Layout& L = layout_;
    const auto F = augmented_function();
    for_each_point(L.N + 1, [&](int j) {
      VecF value(nx_ + 1);
      point_jacobian<NF, NZ>(F, zk_[j], nx_ + 1, value, Jk_[j]);
    });
    // Each midpoint needs the Jacobians of both its knots: a second loop.
    for_each_point(L.N, [&](int j) {
      VecF value(nx_ + 1);
      const double h = step(j, y), delta = tau_(j + 1) - tau_(j);
      MatZV& Z = Zc_[j];
      // dz_c/dv: x_c = (x_j + x_{j+1})/2 + h (f_j - f_{j+1})/8, u_c = mean, t_c = t0 + tau_m t_f.
      Z.setZero();
      const int nxu = nx_ + nu_;
      for (int i = 0; i < nxu; ++i) {
        Z(i, i) = 0.5;
        Z(i, nxu + i) = 0.5;
      }
      Z.topLeftCorner(nx_, nxu) += h / 8.0 * Jk_[j].topLeftCorner(nx_, nxu);
      Z.block(0, nxu, nx_, nxu) -= h / 8.0 * Jk_[j + 1].topLeftCorner(nx_, nxu);
      Z.col(nv_ - 1).head(nx_) =
          h / 8.0 * (tau_(j) * Jk_[j].col(nz_ - 1).head(nx_) -
                     tau_(j + 1) * Jk_[j + 1].col(nz_ - 1).head(nx_)) +
          delta / 8.0 * (Fk_[j].head(nx_) - Fk_[j + 1].head(nx_));
      Z(nz_ - 1, nv_ - 1) = 0.5 * (tau_(j) + tau_(j + 1));
      point_jacobian<NF, NZ>(F, zm_[j], nx_ + 1, value, Jm_[j]);
      // dQ/dv = J_a S_a + J_b S_b + 4 J_c Z.
      MatFV& dQ = dQ_[j];
      dQ.noalias() = 4.0 * Jm_[j] * Z;
      dQ.leftCols(nxu) += Jk_[j].leftCols(nxu);
      dQ.block(0, nxu, nx_ + 1, nxu) += Jk_[j + 1].leftCols(nxu);
      dQ.col(nv_ - 1) += tau_(j) * Jk_[j].col(nz_ - 1) + tau_(j + 1) * Jk_[j + 1].col(nz_ - 1);
    });
    if (L.ng > 0) {
      Eigen::VectorXd g(L.ng);
      for (int j = 0; j <= L.N; ++j) {
        Eigen::Matrix<double, Eigen::Dynamic, NZ> G;
        point_jacobian<Eigen::Dynamic, NZ>(path_function(), zk_[j], L.ng, g, G);
        Gk_[j] = G;
      }
    }
    if (has_boundary_) {
      Eigen::VectorXd out(L.nr + 1);
      Eigen::Matrix<double, Eigen::Dynamic, NB> JB;
      point_jacobian<Eigen::Dynamic, NB>(boundary_function(), boundary_point(y), L.nr + 1, out, JB);
      R_ = JB.topRows(L.nr);
      dphi_ = JB.row(L.nr).transpose();
    }
    y_first_ = y;
  }

  void build_jacobian_structure() {
    const Layout& L = layout_;
    jac_rows_.clear();
    jac_cols_.clear();
    auto add = [&](int r, int c) {
      jac_rows_.push_back(r);
      jac_cols_.push_back(c);
    };
    for (int j = 0; j < L.N; ++j)
      for (int i = 0; i < nx_; ++i)
        for (int k = 0; k < nv_; ++k) add(L.defect_row(j) + i, L.interval_variable(j, k));
    path_columns_.clear();
    if (problem_.path_constraint_inputs.empty())
      for (int k = 0; k < nx_ + nu_; ++k) path_columns_.push_back(k);
    else
      path_columns_ = problem_.path_constraint_inputs;
    for (int j = 0; j <= L.N; ++j)
      for (int i = 0; i < L.ng; ++i)
        for (int k : path_columns_) add(L.path_row(j) + i, L.knot_variable(j, k));
    for (int i = 0; i < L.nr; ++i)
      for (int k = 0; k < nb_; ++k) add(L.boundary_row() + i, L.boundary_variable(k));
    // Per column, the entries it owns: the finite-difference mode fills them.
    fd_column_entries_.assign(L.num_variables(), {});
    for (std::size_t e = 0; e < jac_cols_.size(); ++e)
      fd_column_entries_[jac_cols_[e]].push_back(static_cast<int>(e));
  }

  void build_hessian_structure() {
    const Layout& L = layout_;
    std::vector<std::uint64_t> keys;
    auto key = [](int a, int b) {
      const int r = std::max(a, b), c = std::min(a, b);
      return (static_cast<std::uint64_t>(r) << 32) | static_cast<std::uint32_t>(c);
    };
    const bool knot_blocks_only = hessian_model_ == HessianMode::gauss_newton &&
                                  problem_.quadrature == CostQuadrature::knot_sum;
    if (knot_blocks_only) {
      for (int j = 0; j <= L.N; ++j)
        for (int a = 0; a < nz_; ++a)
          for (int b = 0; b <= a; ++b) keys.push_back(key(L.knot_variable(j, a), L.knot_variable(j, b)));
    } else {
      for (int j = 0; j < L.N; ++j)
        for (int a = 0; a < nv_; ++a)
          for (int b = 0; b <= a; ++b)
            keys.push_back(key(L.interval_variable(j, a), L.interval_variable(j, b)));
    }
    boundary_inputs_ = problem_.boundary_inputs;
    if (boundary_inputs_.empty())
      for (int k = 0; k < nb_; ++k) boundary_inputs_.push_back(k);
    const int ni = has_boundary_ ? static_cast<int>(boundary_inputs_.size()) : 0;
    auto boundary_var = [&](int a) { return L.boundary_variable(boundary_inputs_[static_cast<std::size_t>(a)]); };
    for (int a = 0; a < ni; ++a)
      for (int b = 0; b <= a; ++b) keys.push_back(key(boundary_var(a), boundary_var(b)));
    const int m_rate = 2 * nu_ + 1;
    for (int j = 0; j < L.N && has_rate_; ++j)
      for (int a = 0; a < m_rate; ++a)
        for (int b = 0; b <= a; ++b) keys.push_back(key(rate_variable(j, a), rate_variable(j, b)));
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    hess_rows_.resize(keys.size());
    hess_cols_.resize(keys.size());
    for (std::size_t e = 0; e < keys.size(); ++e) {
      hess_rows_[e] = static_cast<int>(keys[e] >> 32);
      hess_cols_[e] = static_cast<int>(keys[e] & 0xffffffffu);
    }
    auto index = [&](int a, int b) {
      return static_cast<int>(std::lower_bound(keys.begin(), keys.end(), key(a, b)) - keys.begin());
    };
    interval_hmap_.assign(knot_blocks_only ? 0 : static_cast<std::size_t>(L.N) * tri(nv_), 0);
    for (int j = 0; j < L.N && !knot_blocks_only; ++j)
      for (int a = 0; a < nv_; ++a)
        for (int b = 0; b <= a; ++b)
          interval_hmap_[static_cast<std::size_t>(j) * tri(nv_) + tri(a) + b] =
              index(L.interval_variable(j, a), L.interval_variable(j, b));
    knot_hmap_.resize(static_cast<std::size_t>(L.N + 1) * tri(nz_));
    for (int j = 0; j <= L.N; ++j)
      for (int a = 0; a < nz_; ++a)
        for (int b = 0; b <= a; ++b)
          knot_hmap_[static_cast<std::size_t>(j) * tri(nz_) + tri(a) + b] =
              index(L.knot_variable(j, a), L.knot_variable(j, b));
    rate_hmap_.assign(has_rate_ ? static_cast<std::size_t>(L.N) * tri(m_rate) : 0, 0);
    for (int j = 0; j < L.N && has_rate_; ++j)
      for (int a = 0; a < m_rate; ++a)
        for (int b = 0; b <= a; ++b)
          rate_hmap_[static_cast<std::size_t>(j) * tri(m_rate) + tri(a) + b] =
              index(rate_variable(j, a), rate_variable(j, b));
    boundary_hmap_.assign(tri(ni), 0);
    for (int a = 0; a < ni; ++a)
      for (int b = 0; b <= a; ++b) boundary_hmap_[tri(a) + b] = index(boundary_var(a), boundary_var(b));
  }

  void fd_jacobian(const ConstVecRef& y, VecRef values) {
    const int m = num_constraints();
    Eigen::VectorXd yp = y, cp(m), cm(m);
    for (int k = 0; k < num_variables(); ++k) {
      const double step_k = central_step(y(k));
      yp(k) = y(k) + step_k;
      constraints(yp, cp);
      yp(k) = y(k) - step_k;
      constraints(yp, cm);
      yp(k) = y(k);
      for (int e : fd_column_entries_[k])
        values(e) = (cp(jac_rows_[e]) - cm(jac_rows_[e])) / (2.0 * step_k);
    }
  }

  void fd_gradient(const ConstVecRef& y, VecRef grad) {
    Eigen::VectorXd yp = y;
    for (int k = 0; k < num_variables(); ++k) {
      const double step_k = central_step(y(k));
      yp(k) = y(k) + step_k;
      const double fp = objective(yp);
      yp(k) = y(k) - step_k;
      const double fm = objective(yp);
      yp(k) = y(k);
      grad(k) = (fp - fm) / (2.0 * step_k);
    }
  }

  P problem_;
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
  std::vector<Eigen::MatrixXd> Gk_;
  Eigen::MatrixXd R_;
  Eigen::VectorXd dphi_;
};

}  // namespace hrom::collocation
