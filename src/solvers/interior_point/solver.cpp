/// hrom's interior-point solver (see the header for the algorithm). The NLP
///   min f(y)  s.t.  y_l <= y <= y_u,  c_l <= c(y) <= c_u
/// is solved as  min f(y)  s.t.  c_E(y) = c_l,  c_I(y) - s = 0,  s_l <= s <= s_u  with a
/// slack s for every inequality row. Each Newton step solves the reduced system
///   [ W + Sigma_y + delta_x I    J^T ] [ dy      ]   [ -g~_y ]
///   [ J                          -D  ] [ dlambda ] = [ -r~   ]
/// with Sigma the barrier's diagonal, D = 1 / Sigma_s + delta_c on inequality rows and
/// delta_c on equality rows (docs/collocation.md, "hrom's interior-point solver").
#include "hrom/solvers/interior_point/solver.hpp"
#include "../solve_support.hpp"
#include "supernodal_ldlt.hpp"

#include <Eigen/Sparse>
#include <Eigen/OrderingMethods>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hrom::solvers {

namespace {

using detail::Clock;
using detail::ScopedTimer;
constexpr double kInfiniteBound = 1e19;  // as Ipopt: |bound| >= 1e19 is no bound

/// The bounds of the barrier problem's variables y or slacks s, and which are finite.
struct BoundSet {
  Eigen::VectorXd lower, upper;  // only the finite ones are read
  std::vector<char> has_lower, has_upper;
};

/// Moves x inside its bounds by Ipopt's rule: at least min(push max(1, |b|), frac (u - l))
/// from each finite bound.
void push_inside(const BoundSet& b, double push, double frac, Eigen::VectorXd& x) {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const bool lo = b.has_lower[i], up = b.has_upper[i];
    const double l = b.lower(i), u = b.upper(i);
    if (lo && up) {
      const double pl = std::min(push * std::max(1.0, std::abs(l)), frac * (u - l));
      const double pu = std::min(push * std::max(1.0, std::abs(u)), frac * (u - l));
      x(i) = std::clamp(x(i), l + pl, u - pu);
    } else if (lo) {
      x(i) = std::max(x(i), l + push * std::max(1.0, std::abs(l)));
    } else if (up) {
      x(i) = std::min(x(i), u - push * std::max(1.0, std::abs(u)));
    }
  }
}

/// Which variables are fixed (y_l = y_u) and which rows have no finite bound (ignored)
/// under the bounds yl, yu (n) and cl, cu (m). Neither has an entry in the KKT matrix off
/// its diagonal, so the two masks are part of the KKT pattern.
void structural_masks(const Eigen::VectorXd& yl, const Eigen::VectorXd& yu, const Eigen::VectorXd& cl,
                      const Eigen::VectorXd& cu, std::vector<char>& fixed, std::vector<char>& inactive) {
  fixed.assign(yl.size(), 0);
  for (Eigen::Index i = 0; i < yl.size(); ++i) fixed[i] = yl(i) == yu(i);
  inactive.assign(cl.size(), 0);
  for (Eigen::Index i = 0; i < cl.size(); ++i)
    inactive[i] = cl(i) != cu(i) && !(cl(i) > -kInfiniteBound) && !(cu(i) < kInfiniteBound);
}

}  // namespace

/// The KKT matrix of the reduced system for one NLP structure and one set of fixed
/// variables and unbounded rows, where each Hessian and Jacobian entry lands in its value
/// array, and the LDL^T with its symbolic analysis. The matrix is stored already in its
/// fill-reducing order (AMD, computed once), as an upper triangle, which the supernodal
/// LDL^T (supernodal_ldlt.hpp) reads in place at every factorization. Entries in a fixed
/// variable's column or an unbounded row are left out of the pattern (their slot is -1):
/// they are zero in every KKT matrix, and in a receding horizon the fixed start state,
/// start wrench, time scale and final time would otherwise add a dense column and fill
/// to every factorization.
struct KktPattern {
  int n = -1, m = -1;
  IndexVec jac_rows, jac_cols, hess_rows, hess_cols;
  std::vector<char> fixed, inactive;  // the masks the pattern leaves out (structural_masks)
  Eigen::SparseMatrix<double> K;    // P (KKT) P^T, upper triangle
  Eigen::VectorXi perm;             // position in K of the KKT's row i
  std::vector<int> hess_slot, jac_slot, diag_slot;  // into K.valuePtr(), by the KKT's indices; -1: none
  std::vector<char> variable_at;    // by position in K: a variable's row (not a constraint's)
  SupernodalLdlt ldlt;
  double delta_x_last = 0.0;  // the last inertia correction that was needed (0: none yet)
  int zero_failures = 0;      // steps in a row whose factorization without delta_x failed

  /// Whether nlp has the structure and the masks this pattern was built for (compared
  /// entry by entry).
  bool matches(const NlpInterface& nlp, const std::vector<char>& fixed_now, const std::vector<char>& inactive_now) const {
    if (nlp.num_variables() != n || nlp.num_constraints() != m ||
        nlp.jacobian_nonzeros() != jac_rows.size() || nlp.hessian_nonzeros() != hess_rows.size() ||
        fixed_now != fixed || inactive_now != inactive)
      return false;
    IndexVec jr, jc, hr, hc;
    nlp.jacobian_structure(jr, jc);
    nlp.hessian_structure(hr, hc);
    return jr == jac_rows && jc == jac_cols && hr == hess_rows && hc == hess_cols;
  }

  void build(const NlpInterface& nlp, const std::vector<char>& fixed_now, const std::vector<char>& inactive_now) {
    n = nlp.num_variables();
    m = nlp.num_constraints();
    fixed = fixed_now;
    inactive = inactive_now;
    nlp.jacobian_structure(jac_rows, jac_cols);
    nlp.hessian_structure(hess_rows, hess_cols);
    const int dim = n + m;
    // The KKT's entries (row, column) in its own indices, lower triangle.
    std::vector<std::pair<int, int>> entries;
    entries.reserve(hess_rows.size() + jac_rows.size() + dim);
    std::vector<char> hess_kept(hess_rows.size()), jac_kept(jac_rows.size());
    for (Eigen::Index k = 0; k < hess_rows.size(); ++k) {
      const int r = hess_rows(k), c = hess_cols(k);
      if (r < 0 || c < 0 || r >= n || c >= n)
        throw std::invalid_argument("InteriorPoint: a Hessian entry lies outside the n x n matrix");
      hess_kept[k] = !fixed[r] && !fixed[c];
      if (hess_kept[k]) entries.emplace_back(std::max(r, c), std::min(r, c));
    }
    for (Eigen::Index k = 0; k < jac_rows.size(); ++k) {
      const int r = jac_rows(k), c = jac_cols(k);
      if (r < 0 || c < 0 || r >= m || c >= n)
        throw std::invalid_argument("InteriorPoint: a Jacobian entry lies outside the m x n matrix");
      jac_kept[k] = !fixed[c] && !inactive[r];
      if (jac_kept[k]) entries.emplace_back(n + r, c);
    }
    for (int i = 0; i < dim; ++i) entries.emplace_back(i, i);
    // AMD on the symmetric pattern.
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(2 * entries.size());
    for (const auto& [r, c] : entries) {
      t.emplace_back(r, c, 1.0);
      if (r != c) t.emplace_back(c, r, 1.0);
    }
    Eigen::SparseMatrix<double> pattern(dim, dim);
    pattern.setFromTriplets(t.begin(), t.end());
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse;
    Eigen::AMDOrdering<int>()(pattern, inverse);
    if (inverse.size() == dim) {
      const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> p = inverse.inverse();
      perm = p.indices();
    } else {
      perm = Eigen::VectorXi::LinSpaced(dim, 0, dim - 1);
    }
    // The permuted matrix, upper triangle.
    t.clear();
    for (const auto& [r, c] : entries) {
      const int pr = perm(r), pc = perm(c);
      t.emplace_back(std::min(pr, pc), std::max(pr, pc), 1.0);
    }
    K.resize(dim, dim);
    K.setFromTriplets(t.begin(), t.end());
    K.makeCompressed();
    auto slot = [&](int r, int c) {  // the KKT's (r, c), either triangle
      const int pr = perm(r), pc = perm(c), row = std::min(pr, pc), col = std::max(pr, pc);
      const int* inner = K.innerIndexPtr();
      const int* begin = inner + K.outerIndexPtr()[col];
      const int* end = inner + K.outerIndexPtr()[col + 1];
      return static_cast<int>(std::lower_bound(begin, end, row) - inner);
    };
    hess_slot.resize(hess_rows.size());
    for (Eigen::Index k = 0; k < hess_rows.size(); ++k)
      hess_slot[k] = hess_kept[k] ? slot(hess_rows(k), hess_cols(k)) : -1;
    jac_slot.resize(jac_rows.size());
    for (Eigen::Index k = 0; k < jac_rows.size(); ++k)
      jac_slot[k] = jac_kept[k] ? slot(n + jac_rows(k), jac_cols(k)) : -1;
    diag_slot.resize(dim);
    for (int i = 0; i < dim; ++i) diag_slot[i] = slot(i, i);
    variable_at.assign(dim, 0);
    for (int i = 0; i < n; ++i) variable_at[perm(i)] = 1;
    ldlt.analyze(K);
    delta_x_last = 0.0;
    zero_failures = 0;
  }
};

/// The patterns an InteriorPoint has analysed, the last used last: a receding horizon
/// alternates between a few (a cold solve with its start wrench free, warm ones with it
/// fixed), and each keeps its analysis.
struct InteriorPoint::Workspace {
  static constexpr std::size_t kMaxPatterns = 4;
  std::vector<std::unique_ptr<KktPattern>> patterns;
  int analyses = 0;
  long factorizations = 0;

  /// The pattern of nlp under its current bounds, analysed if it is new.
  KktPattern& pattern_for(const NlpInterface& nlp) {
    Eigen::VectorXd yl(nlp.num_variables()), yu(nlp.num_variables()), cl(nlp.num_constraints()),
        cu(nlp.num_constraints());
    nlp.bounds(yl, yu, cl, cu);
    std::vector<char> fixed, inactive;
    structural_masks(yl, yu, cl, cu, fixed, inactive);
    for (auto it = patterns.begin(); it != patterns.end(); ++it)
      if ((*it)->matches(nlp, fixed, inactive)) {
        std::rotate(it, it + 1, patterns.end());
        return *patterns.back();
      }
    auto fresh = std::make_unique<KktPattern>();
    fresh->build(nlp, fixed, inactive);
    ++analyses;
    if (patterns.size() == kMaxPatterns) patterns.erase(patterns.begin());
    patterns.push_back(std::move(fresh));
    return *patterns.back();
  }
};

InteriorPoint::InteriorPoint(const InteriorPointOptions& options)
    : options_(options), ws_(std::make_unique<Workspace>()) {}
InteriorPoint::~InteriorPoint() = default;
InteriorPoint::InteriorPoint(InteriorPoint&&) noexcept = default;
InteriorPoint& InteriorPoint::operator=(InteriorPoint&&) noexcept = default;
int InteriorPoint::symbolic_analyses() const { return ws_->analyses; }
long InteriorPoint::factorizations() const { return ws_->factorizations; }

namespace {

/// The state of one solve: the iterate, its evaluations and the algorithm's parameters.
/// Everything stored here belongs to the scaled problem (obj_scale_ f, row_scale_ c);
/// the NLP is called at its own y, and finish() turns the multipliers back.
class Solve {
 public:
  Solve(NlpInterface& nlp, const InteriorPointOptions& opt, const SolveOptions& so, KktPattern& kkt,
        long& factorizations, NlpResult& result)
      : nlp_(nlp), opt_(opt), so_(so), kkt_(kkt), factorizations_(factorizations), res_(result),
        n_(nlp.num_variables()), m_(nlp.num_constraints()) {}

  void run();

 private:
  // ---- problem data ----
  NlpInterface& nlp_;
  const InteriorPointOptions& opt_;
  const SolveOptions& so_;
  KktPattern& kkt_;      // the KKT pattern of this NLP under its bounds
  long& factorizations_;  // the solver object's count
  NlpResult& res_;
  const int n_, m_;
  Clock::time_point start_ = Clock::now();

  std::vector<char> fixed_;       // variable held at y_l = y_u
  std::vector<char> equality_;    // row with c_l = c_u
  std::vector<char> inactive_;    // row with no finite bound: ignored
  BoundSet ybounds_, sbounds_;    // of y (n) and of the slacks (m; only inequality rows)
  double obj_scale_ = 1.0;
  Eigen::VectorXd row_scale_;     // m
  Eigen::VectorXd c_target_;      // m, scaled c_l on equality rows

  // ---- iterate (scaled) ----
  Eigen::VectorXd y_, s_, lam_, zyl_, zyu_, zsl_, zsu_;
  double f_ = 0.0;                // scaled f(y)
  Eigen::VectorXd c_, grad_, jac_;  // scaled c(y) (m), grad f (n), Jacobian values
  double mu_ = 0.1;
  std::vector<std::pair<double, double>> filter_;
  double theta_max_ = 0.0, theta_min_ = 0.0;

  // ---- evaluations (scaled) ----
  bool eval_values(const Eigen::VectorXd& y, double& f, Eigen::VectorXd& c) {
    ScopedTimer t(res_.function_seconds);
    f = obj_scale_ * nlp_.objective(y);
    nlp_.constraints(y, c);
    c.array() *= row_scale_.array();
    return std::isfinite(f) && c.allFinite();
  }
  bool eval_first_order() {
    ScopedTimer t(res_.derivative_seconds);
    nlp_.objective_gradient(y_, grad_);
    grad_ *= obj_scale_;
    nlp_.jacobian_values(y_, jac_);
    for (Eigen::Index k = 0; k < jac_.size(); ++k) jac_(k) *= row_scale_(kkt_.jac_rows(k));
    return grad_.allFinite() && jac_.allFinite();
  }
  bool eval_hessian(Eigen::VectorXd& h) {
    ScopedTimer t(res_.derivative_seconds);
    const Eigen::VectorXd lambda = row_scale_.cwiseProduct(lam_);
    nlp_.hessian_values(y_, obj_scale_, lambda, h);
    return h.allFinite();
  }

  // ---- residuals ----
  /// J^T v for the scaled Jacobian (n), fixed variables' entries left out.
  Eigen::VectorXd jac_transpose_times(const Eigen::VectorXd& v) const {
    Eigen::VectorXd out = Eigen::VectorXd::Zero(n_);
    for (Eigen::Index k = 0; k < jac_.size(); ++k) {
      const int r = kkt_.jac_rows(k), c = kkt_.jac_cols(k);
      if (!inactive_[r]) out(c) += jac_(k) * v(r);
    }
    for (int i = 0; i < n_; ++i)
      if (fixed_[i]) out(i) = 0.0;
    return out;
  }
  /// Primal residual: c - s on inequality rows, c - c_l on equality rows, 0 on inactive.
  Eigen::VectorXd primal_residual(const Eigen::VectorXd& c, const Eigen::VectorXd& s) const {
    Eigen::VectorXd r(m_);
    for (int i = 0; i < m_; ++i)
      r(i) = inactive_[i] ? 0.0 : equality_[i] ? c(i) - c_target_(i) : c(i) - s(i);
    return r;
  }
  /// The barrier problem's objective f - mu sum log(distance to each finite bound), at
  /// (y, s) with scaled f; NaN outside the bounds.
  double barrier_objective(double f, const Eigen::VectorXd& y, const Eigen::VectorXd& s) const {
    double phi = f;
    for (int i = 0; i < n_; ++i) {
      if (ybounds_.has_lower[i]) phi -= mu_ * std::log(y(i) - ybounds_.lower(i));
      if (ybounds_.has_upper[i]) phi -= mu_ * std::log(ybounds_.upper(i) - y(i));
    }
    for (int i = 0; i < m_; ++i) {
      if (sbounds_.has_lower[i]) phi -= mu_ * std::log(s(i) - sbounds_.lower(i));
      if (sbounds_.has_upper[i]) phi -= mu_ * std::log(sbounds_.upper(i) - s(i));
    }
    return phi;
  }

  struct Errors {
    double dual = 0.0, primal = 0.0, compl0 = 0.0, compl_mu = 0.0, sd = 1.0, sc = 1.0;
    double primal_unscaled = 0.0, dual_unscaled = 0.0, compl_unscaled = 0.0;
    double e0() const { return std::max({dual / sd, primal, compl0 / sc}); }
    double emu() const { return std::max({dual / sd, primal, compl_mu / sc}); }
  };
  /// The optimality errors at the iterate: scaled (for tol) and unscaled (for the
  /// constraint-violation and complementarity tolerances), Ipopt's s_d and s_c included.
  Errors errors() const;

  // ---- steps ----
  /// Reads the bounds: fixed variables, equality, inequality and inactive rows; relaxes
  /// the inequality bounds. Throws std::invalid_argument for lower > upper.
  void classify();
  /// Ipopt's gradient-based scaling of f and of each row of c at y0 (the start point).
  void scale_at_start(const Eigen::VectorXd& y0);
  /// Sets the start iterate; false when f or c is not finite there.
  bool start_point();
  /// The cold start's constraint multipliers (below); false when not usable.
  bool least_square_multipliers();
  /// Writes the KKT values for W (h, or zero when nullptr), Sigma + delta_x and D.
  void fill_kkt(const Eigen::VectorXd* h, const Eigen::VectorXd& sigma_y, double delta_x,
                const Eigen::VectorXd& d);
  /// Factorizes and checks the inertia (n positive, m negative pivots); a factorization
  /// refused by the relative pivot threshold counts as wrong inertia (and in
  /// NlpResult::rejected_factorizations).
  bool factorize_with_inertia(int want_negative);
  /// Solves K v = b with up to three steps of iterative refinement; `ratio` (when given)
  /// gets the refined residual |b - K v| / (|K| |v| + |b|) (max norms), Ipopt's residual ratio.
  Eigen::VectorXd kkt_solve(const Eigen::VectorXd& b, double* ratio = nullptr);
  /// The LDL^T's relative pivot threshold of this solve (InteriorPointOptions::pivot_tolerance).
  double pivot_tolerance() const { return so_.hessian == HessianMode::exact ? opt_.pivot_tolerance : 0.0; }
  /// How step() ended: a step taken, no factorization with the right inertia (or a
  /// usable solve), or a line search that found no acceptable point.
  enum class StepEnd { taken, no_factorization, no_step };
  /// Under the exact Hessian, whether the KKT matrix at the iterate without delta_x
  /// (h: the Hessian values there) factorizes within the pivot threshold with the inertia
  /// (n, m): the reduced Hessian of the barrier problem is then positive definite.
  bool second_order_certified(const Eigen::VectorXd& h);
  /// 0.5 |r|^2's projected gradient at the iterate, scaled by max(1, |r|): small at a
  /// stationary point of the constraint violation (Ipopt's restoration phase's end).
  double infeasibility_stationarity() const;
  /// What one step did, for the iteration log: the step lengths, the inertia correction,
  /// the largest step entry, the line search's trials, whether a second-order correction
  /// was taken and whether the step was h-type (it entered the filter).
  struct StepInfo {
    double alpha_pr = 0.0, alpha_du = 0.0, delta_x = 0.0, dnorm = 0.0;
    int trials = 0;
    bool soc = false, h_type = false;
    bool tiny = false;  // a step tiny beside the iterate (Ipopt's tiny-step rule), taken whole
  };
  /// The reduced KKT system's parts at the iterate: the barrier diagonals Sigma_y (n) and
  /// Sigma_s (m), the right-hand sides gy (n) and gs (m), and D (m), the (2,2) block's
  /// diagonal (1/Sigma_s + delta_c on inequality rows, delta_c on equality rows, 1 on
  /// inactive ones).
  struct Reduced {
    Eigen::VectorXd sigma_y, gy, sigma_s, gs, d;
  };
  Reduced reduced_system() const;
  /// Factorizes the KKT matrix with the Hessian values h, with the inertia correction
  /// delta_x (set on return), at least `floor` (0: first try none); false when no
  /// delta_x up to 1e40 gives the right inertia.
  bool factorize_corrected(const Eigen::VectorXd& h, const Reduced& red, double& delta_x, double floor = 0.0);
  /// A Newton direction for the primal residual `r` (m): Ipopt's step when r is the
  /// iterate's, its second-order correction when r is the corrected one. The dual and
  /// complementarity parts of the right-hand side stay the iterate's.
  struct Direction {
    Eigen::VectorXd dy, dlam, ds, dzyl, dzyu, dzsl, dzsu;
    double alpha_max = 1.0, alpha_z = 1.0;  // fraction-to-the-boundary limits
  };
  /// Solves for `dir` with the factorized matrix; false when the solve is not finite or
  /// its refined residual ratio is above InteriorPointOptions::residual_ratio_singular.
  bool direction(const Reduced& red, const Eigen::VectorXd& r, Direction& dir);
  /// The barrier objective's directional derivative along dir (scaled).
  double barrier_slope(const Direction& dir) const;
  /// The accepted trial point of a line search: y (n), s (m), f and c (m) there, and the
  /// primal step length alpha that reached it.
  struct Trial {
    Eigen::VectorXd y, s, c;
    double f = 0.0, alpha = 0.0;
  };
  /// The filter line search along dir from the iterate, with second-order corrections
  /// (which replace dir when taken); false when alpha fell below its minimum.
  bool line_search(const Reduced& red, const Eigen::VectorXd& r0, Direction& dir, Trial& trial, StepInfo& info);
  /// Moves the iterate to the trial point and the multipliers along dir.
  void take_step(const Direction& dir, const Trial& trial);
  /// One iteration with the Lagrangian's Hessian values h: factorize, direction (a
  /// refined residual that fails is treated as wrong inertia, as Ipopt does), line
  /// search, update.
  StepEnd step(const Eigen::VectorXd& h, StepInfo& info);
  /// One line of the iteration log (InteriorPointOptions::print_level >= 5), in Ipopt's
  /// columns; the header before the first.
  void print_iteration(int iter, const Errors& e, const StepInfo* info) const;
};

/// Ipopt's bound_relax_factor: every finite inequality bound moved out by 1e-8 max(1, |b|),
/// so that an iterate can reach a bound without the barrier's log going infinite.
void relax(BoundSet& b, int i) {
  constexpr double kRelax = 1e-8;
  if (b.has_lower[i]) b.lower(i) -= kRelax * std::max(1.0, std::abs(b.lower(i)));
  if (b.has_upper[i]) b.upper(i) += kRelax * std::max(1.0, std::abs(b.upper(i)));
}

void Solve::classify() {
  Eigen::VectorXd yl(n_), yu(n_), cl(m_), cu(m_);
  nlp_.bounds(yl, yu, cl, cu);
  structural_masks(yl, yu, cl, cu, fixed_, inactive_);  // the masks that chose the KKT pattern
  ybounds_.lower = yl;
  ybounds_.upper = yu;
  ybounds_.has_lower.assign(n_, 0);
  ybounds_.has_upper.assign(n_, 0);
  for (int i = 0; i < n_; ++i) {
    if (yl(i) > yu(i)) {
      std::ostringstream s;
      s << "InteriorPoint: variable " << i << " has lower bound " << yl(i) << " above its upper bound " << yu(i);
      throw std::invalid_argument(s.str());
    }
    if (fixed_[i]) continue;
    ybounds_.has_lower[i] = yl(i) > -kInfiniteBound;
    ybounds_.has_upper[i] = yu(i) < kInfiniteBound;
    relax(ybounds_, i);
  }
  equality_.assign(m_, 0);
  sbounds_.lower = cl;
  sbounds_.upper = cu;
  sbounds_.has_lower.assign(m_, 0);
  sbounds_.has_upper.assign(m_, 0);
  for (int i = 0; i < m_; ++i) {
    if (cl(i) > cu(i)) {
      std::ostringstream s;
      s << "InteriorPoint: constraint " << i << " has lower bound " << cl(i) << " above its upper bound " << cu(i);
      throw std::invalid_argument(s.str());
    }
    if (cl(i) == cu(i)) {
      equality_[i] = 1;
      continue;
    }
    sbounds_.has_lower[i] = cl(i) > -kInfiniteBound;
    sbounds_.has_upper[i] = cu(i) < kInfiniteBound;
    relax(sbounds_, i);
  }
}

void Solve::scale_at_start(const Eigen::VectorXd& y0) {
  // Ipopt's gradient-based scaling: f and each row of c scaled down so that its largest
  // gradient entry at the start point is at most max_gradient.
  Eigen::VectorXd g(n_), jv(kkt_.jac_rows.size());
  {
    ScopedTimer t(res_.derivative_seconds);
    nlp_.objective_gradient(y0, g);
    nlp_.jacobian_values(y0, jv);
  }
  double gmax = 0.0;
  for (int i = 0; i < n_; ++i)
    if (!fixed_[i]) gmax = std::max(gmax, std::abs(g(i)));
  const double big = opt_.max_gradient;
  obj_scale_ = std::isfinite(gmax) && gmax > big ? big / gmax : 1.0;
  Eigen::VectorXd rmax = Eigen::VectorXd::Zero(m_);
  for (Eigen::Index k = 0; k < jv.size(); ++k)
    if (!fixed_[kkt_.jac_cols(k)]) rmax(kkt_.jac_rows(k)) = std::max(rmax(kkt_.jac_rows(k)), std::abs(jv(k)));
  row_scale_ = Eigen::VectorXd::Ones(m_);
  for (int i = 0; i < m_; ++i)
    if (std::isfinite(rmax(i)) && rmax(i) > big) row_scale_(i) = big / rmax(i);
  for (int i = 0; i < m_; ++i) {
    sbounds_.lower(i) *= row_scale_(i);
    sbounds_.upper(i) *= row_scale_(i);
  }
  c_target_ = sbounds_.lower;
}

bool Solve::start_point() {
  const WarmStart& warm = so_.warm_start;
  const bool warm_starting = warm.x.size() != 0;
  y_ = warm_starting ? warm.x : nlp_.start_point();
  lam_ = Eigen::VectorXd::Zero(m_);
  zyl_ = Eigen::VectorXd::Zero(n_);
  zyu_ = Eigen::VectorXd::Zero(n_);
  zsl_ = Eigen::VectorXd::Zero(m_);
  zsu_ = Eigen::VectorXd::Zero(m_);
  c_ = Eigen::VectorXd::Zero(m_);
  grad_ = Eigen::VectorXd::Zero(n_);
  jac_ = Eigen::VectorXd::Zero(kkt_.jac_rows.size());
  for (int i = 0; i < n_; ++i)
    if (fixed_[i]) y_(i) = ybounds_.lower(i);
  const double push = warm_starting ? opt_.warm_bound_push : opt_.bound_push;
  push_inside(ybounds_, push, push, y_);
  scale_at_start(y_);
  if (!eval_values(y_, f_, c_)) return false;
  s_ = c_;
  const double spush = warm_starting ? opt_.warm_slack_bound_push : opt_.bound_push;
  push_inside(sbounds_, spush, spush, s_);
  for (int i = 0; i < m_; ++i)
    if (equality_[i] || inactive_[i]) s_(i) = 0.0;
  mu_ = warm_starting ? opt_.mu_init_warm : opt_.mu_init;
  if (warm_starting) {
    // Ipopt's (unscaled) multipliers into the scaled problem's; each bound multiplier at
    // least mu / distance, so that the start is no less central than the barrier asks.
    for (int i = 0; i < m_; ++i)
      if (!inactive_[i]) lam_(i) = obj_scale_ * warm.lambda(i) / row_scale_(i);
    for (int i = 0; i < n_; ++i) {
      if (ybounds_.has_lower[i])
        zyl_(i) = std::max(obj_scale_ * warm.z_lower(i), mu_ / (y_(i) - ybounds_.lower(i)));
      if (ybounds_.has_upper[i])
        zyu_(i) = std::max(obj_scale_ * warm.z_upper(i), mu_ / (ybounds_.upper(i) - y_(i)));
    }
    for (int i = 0; i < m_; ++i) {
      if (sbounds_.has_lower[i]) zsl_(i) = std::max(-lam_(i), mu_ / (s_(i) - sbounds_.lower(i)));
      if (sbounds_.has_upper[i]) zsu_(i) = std::max(lam_(i), mu_ / (sbounds_.upper(i) - s_(i)));
    }
  } else {
    for (int i = 0; i < n_; ++i) {
      if (ybounds_.has_lower[i]) zyl_(i) = 1.0;
      if (ybounds_.has_upper[i]) zyu_(i) = 1.0;
    }
    for (int i = 0; i < m_; ++i) {
      if (sbounds_.has_lower[i]) zsl_(i) = 1.0;
      if (sbounds_.has_upper[i]) zsu_(i) = 1.0;
    }
  }
  return true;
}

void Solve::fill_kkt(const Eigen::VectorXd* h, const Eigen::VectorXd& sigma_y, double delta_x,
                     const Eigen::VectorXd& d) {
  double* v = kkt_.K.valuePtr();
  std::fill(v, v + kkt_.K.nonZeros(), 0.0);
  // The pattern has no slot for entries of fixed variables and unbounded rows.
  if (h != nullptr)
    for (std::size_t k = 0; k < kkt_.hess_slot.size(); ++k)
      if (kkt_.hess_slot[k] >= 0) v[kkt_.hess_slot[k]] += (*h)(k);
  for (std::size_t k = 0; k < kkt_.jac_slot.size(); ++k)
    if (kkt_.jac_slot[k] >= 0) v[kkt_.jac_slot[k]] += jac_(k);
  for (int i = 0; i < n_; ++i) v[kkt_.diag_slot[i]] += fixed_[i] ? 1.0 : sigma_y(i) + delta_x;
  for (int i = 0; i < m_; ++i) v[kkt_.diag_slot[n_ + i]] = -d(i);
}

bool Solve::factorize_with_inertia(int want_negative) {
  ++factorizations_;
  if (!kkt_.ldlt.factorize(kkt_.K, pivot_tolerance(), &kkt_.variable_at)) {
    if (kkt_.ldlt.pivot_rejected()) ++res_.rejected_factorizations;
    return false;
  }
  const Eigen::VectorXd& D = kkt_.ldlt.pivots();
  if (!D.allFinite()) return false;
  return (D.array() < 0.0).count() == want_negative;
}

Eigen::VectorXd Solve::kkt_solve(const Eigen::VectorXd& b, double* ratio) {
  const Eigen::Index dim = b.size();
  Eigen::VectorXd bp(dim);
  for (Eigen::Index i = 0; i < dim; ++i) bp(kkt_.perm(i)) = b(i);
  Eigen::VectorXd xp = bp;
  kkt_.ldlt.solve_in_place(xp);
  const double scale = 1.0 + b.lpNorm<Eigen::Infinity>();
  for (int k = 0; k < 3; ++k) {
    Eigen::VectorXd r = bp - kkt_.K.selfadjointView<Eigen::Upper>() * xp;
    if (!(r.lpNorm<Eigen::Infinity>() > 1e-12 * scale)) break;
    kkt_.ldlt.solve_in_place(r);
    xp += r;
  }
  if (ratio != nullptr) {
    const Eigen::VectorXd r = bp - kkt_.K.selfadjointView<Eigen::Upper>() * xp;
    double knorm = 0.0;
    for (Eigen::Index k = 0; k < kkt_.K.nonZeros(); ++k) knorm = std::max(knorm, std::abs(kkt_.K.valuePtr()[k]));
    const double denominator = knorm * xp.lpNorm<Eigen::Infinity>() + bp.lpNorm<Eigen::Infinity>();
    *ratio = denominator > 0.0 ? r.lpNorm<Eigen::Infinity>() / denominator : 0.0;
    if (!std::isfinite(*ratio)) *ratio = std::numeric_limits<double>::infinity();
  }
  Eigen::VectorXd x(dim);
  for (Eigen::Index i = 0; i < dim; ++i) x(i) = xp(kkt_.perm(i));
  return x;
}

bool Solve::least_square_multipliers() {
  // Ipopt's least-squares estimate of the constraint multipliers at a cold start:
  //   [ I  J^T ] [ w      ]   [ -(grad f - z_l + z_u) ]
  //   [ J  -D  ] [ lambda ] = [ r_s                   ]
  // with D = 1 on inequality rows (their slacks' identity block, eliminated) and a tiny
  // regularization on equality rows. Kept only when it is not huge (Ipopt: 1e3).
  Eigen::VectorXd d(m_), b = Eigen::VectorXd::Zero(n_ + m_);
  for (int i = 0; i < m_; ++i) d(i) = equality_[i] ? 1e-8 : 1.0;
  fill_kkt(nullptr, Eigen::VectorXd::Ones(n_), 0.0, d);
  if (!factorize_with_inertia(m_)) return false;
  for (int i = 0; i < n_; ++i)
    if (!fixed_[i]) b(i) = -(grad_(i) - zyl_(i) + zyu_(i));
  for (int i = 0; i < m_; ++i)
    if (!equality_[i] && !inactive_[i]) b(n_ + i) = -(zsu_(i) - zsl_(i));
  const Eigen::VectorXd x = kkt_solve(b);
  const Eigen::VectorXd lambda = x.tail(m_);
  if (!lambda.allFinite() || lambda.lpNorm<Eigen::Infinity>() > 1e3) return false;
  lam_ = lambda;
  for (int i = 0; i < m_; ++i)
    if (inactive_[i]) lam_(i) = 0.0;
  return true;
}

Solve::Errors Solve::errors() const {
  Errors e;
  const Eigen::VectorXd jtl = jac_transpose_times(lam_);
  for (int i = 0; i < n_; ++i)
    if (!fixed_[i]) e.dual = std::max(e.dual, std::abs(grad_(i) + jtl(i) - zyl_(i) + zyu_(i)));
  for (int i = 0; i < m_; ++i)
    if (!equality_[i] && !inactive_[i]) e.dual = std::max(e.dual, std::abs(-lam_(i) - zsl_(i) + zsu_(i)));
  const Eigen::VectorXd r = primal_residual(c_, s_);
  e.primal = r.lpNorm<Eigen::Infinity>();
  double z_sum = 0.0;
  int z_count = 0;
  auto compl_term = [&](double dist, double z) {
    e.compl0 = std::max(e.compl0, dist * z);
    e.compl_mu = std::max(e.compl_mu, std::abs(dist * z - mu_));
    z_sum += z;
    ++z_count;
  };
  for (int i = 0; i < n_; ++i) {
    if (ybounds_.has_lower[i]) compl_term(y_(i) - ybounds_.lower(i), zyl_(i));
    if (ybounds_.has_upper[i]) compl_term(ybounds_.upper(i) - y_(i), zyu_(i));
  }
  for (int i = 0; i < m_; ++i) {
    if (sbounds_.has_lower[i]) compl_term(s_(i) - sbounds_.lower(i), zsl_(i));
    if (sbounds_.has_upper[i]) compl_term(sbounds_.upper(i) - s_(i), zsu_(i));
  }
  constexpr double s_max = 100.0;  // Ipopt's s_max
  const double lam_sum = lam_.lpNorm<1>();
  e.sd = std::max(s_max, (lam_sum + z_sum) / std::max(1, m_ + z_count)) / s_max;
  e.sc = std::max(s_max, z_sum / std::max(1, z_count)) / s_max;
  // Unscaled: the NLP's own units (Ipopt's constr_viol_tol, compl_inf_tol).
  for (int i = 0; i < m_; ++i) e.primal_unscaled = std::max(e.primal_unscaled, std::abs(r(i)) / row_scale_(i));
  e.dual_unscaled = e.dual / obj_scale_;
  e.compl_unscaled = e.compl0 / obj_scale_;
  return e;
}

Solve::Reduced Solve::reduced_system() const {
  Reduced red;
  red.sigma_y = Eigen::VectorXd::Zero(n_);
  red.gy = grad_ + jac_transpose_times(lam_);
  for (int i = 0; i < n_; ++i) {
    if (fixed_[i]) {
      red.gy(i) = 0.0;
      continue;
    }
    if (ybounds_.has_lower[i]) {
      const double dist = y_(i) - ybounds_.lower(i);
      red.sigma_y(i) += zyl_(i) / dist;
      red.gy(i) -= mu_ / dist;
    }
    if (ybounds_.has_upper[i]) {
      const double dist = ybounds_.upper(i) - y_(i);
      red.sigma_y(i) += zyu_(i) / dist;
      red.gy(i) += mu_ / dist;
    }
  }
  red.sigma_s = Eigen::VectorXd::Zero(m_);
  red.gs = Eigen::VectorXd::Zero(m_);
  const double delta_c = 1e-8 * std::pow(mu_, 0.25);
  red.d.resize(m_);
  for (int i = 0; i < m_; ++i) {
    if (inactive_[i]) {
      red.d(i) = 1.0;
      continue;
    }
    if (equality_[i]) {
      red.d(i) = delta_c;
      continue;
    }
    red.gs(i) = -lam_(i);
    if (sbounds_.has_lower[i]) {
      const double dist = s_(i) - sbounds_.lower(i);
      red.sigma_s(i) += zsl_(i) / dist;
      red.gs(i) -= mu_ / dist;
    }
    if (sbounds_.has_upper[i]) {
      const double dist = sbounds_.upper(i) - s_(i);
      red.sigma_s(i) += zsu_(i) / dist;
      red.gs(i) += mu_ / dist;
    }
    red.d(i) = 1.0 / red.sigma_s(i) + delta_c;
  }
  return red;
}

bool Solve::factorize_corrected(const Eigen::VectorXd& h, const Reduced& red, double& delta_x, double floor) {
  // Inertia correction as Ipopt's: first without delta_x, then from a third of the last
  // delta_x that worked (or 1e-4 the first time), growing 8x (100x the first time). One
  // difference, because the LDL^T does not pivot: a Gauss-Newton Hessian leaves
  // variables without curvature, so that every step fails without delta_x. Once that has
  // happened kZeroTries times in a row, the first try is skipped (it would cost a failed
  // factorization at every step) and delta_x stays at least kMinDeltaX: smaller ones
  // gave steps too inaccurate for the line search. Under Gauss-Newton both are kept
  // across solves of the same structure (Solve::run resets them otherwise, so that a
  // solve does not depend on the ones before).
  constexpr double kMinDeltaX = 1e-6;
  constexpr int kZeroTries = 3;
  double& last = kkt_.delta_x_last;
  const bool try_zero = floor == 0.0 && (so_.hessian != HessianMode::gauss_newton || kkt_.zero_failures < kZeroTries);
  delta_x = try_zero ? 0.0 : std::max(floor, so_.hessian == HessianMode::gauss_newton ? std::max(kMinDeltaX, last / 3.0) : 0.0);
  if (!try_zero && delta_x == 0.0) delta_x = last == 0.0 ? 1e-4 : std::max(1e-20, last / 3.0);
  fill_kkt(&h, red.sigma_y, delta_x, red.d);
  bool ok = factorize_with_inertia(m_);
  if (try_zero) kkt_.zero_failures = ok ? 0 : kkt_.zero_failures + 1;
  if (!ok) {
    ++res_.inertia_corrections;
    const double grow = last == 0.0 ? 100.0 : 8.0;
    delta_x = delta_x > 0.0 ? delta_x * grow : last == 0.0 ? 1e-4 : std::max(1e-20, last / 3.0);
    for (;;) {
      fill_kkt(&h, red.sigma_y, delta_x, red.d);
      if (factorize_with_inertia(m_)) break;
      delta_x *= grow;
      if (delta_x > 1e40) return false;
    }
  }
  if (delta_x > 0.0) last = delta_x;
  return true;
}

bool Solve::direction(const Reduced& red, const Eigen::VectorXd& r, Direction& dir) {
  const double tau = std::max(0.99, 1.0 - mu_);
  Eigen::VectorXd b(n_ + m_);
  b.head(n_) = -red.gy;
  for (int i = 0; i < m_; ++i)
    b(n_ + i) = inactive_[i] ? 0.0 : equality_[i] ? -r(i) : -(r(i) + red.gs(i) / red.sigma_s(i));
  double ratio = 0.0;
  const Eigen::VectorXd sol = kkt_solve(b, &ratio);
  if (!sol.allFinite() || ratio > opt_.residual_ratio_singular) return false;
  dir.dy = sol.head(n_);
  dir.dlam = sol.tail(m_);
  dir.ds = Eigen::VectorXd::Zero(m_);
  for (int i = 0; i < m_; ++i)
    if (!equality_[i] && !inactive_[i]) dir.ds(i) = (dir.dlam(i) - red.gs(i)) / red.sigma_s(i);
  // dz_l = mu / dist - z_l - Sigma_l dx, dz_u = mu / dist - z_u + Sigma_u dx: for either
  // bound, mu / dist - z + (z / dist) times the step toward it.
  dir.dzyl = dir.dzyu = Eigen::VectorXd::Zero(n_);
  dir.dzsl = dir.dzsu = Eigen::VectorXd::Zero(m_);
  dir.alpha_max = dir.alpha_z = 1.0;
  auto bound = [&](double dist, double z, double dx_toward, double& dz) {
    dz = mu_ / dist - z + z / dist * dx_toward;
    if (dx_toward > 0.0) dir.alpha_max = std::min(dir.alpha_max, tau * dist / dx_toward);
    if (dz < 0.0) dir.alpha_z = std::min(dir.alpha_z, -tau * z / dz);
  };
  for (int i = 0; i < n_; ++i) {
    if (ybounds_.has_lower[i]) bound(y_(i) - ybounds_.lower(i), zyl_(i), -dir.dy(i), dir.dzyl(i));
    if (ybounds_.has_upper[i]) bound(ybounds_.upper(i) - y_(i), zyu_(i), dir.dy(i), dir.dzyu(i));
  }
  for (int i = 0; i < m_; ++i) {
    if (sbounds_.has_lower[i]) bound(s_(i) - sbounds_.lower(i), zsl_(i), -dir.ds(i), dir.dzsl(i));
    if (sbounds_.has_upper[i]) bound(sbounds_.upper(i) - s_(i), zsu_(i), dir.ds(i), dir.dzsu(i));
  }
  return true;
}

double Solve::barrier_slope(const Direction& dir) const {
  double dphi = grad_.dot(dir.dy);
  for (int i = 0; i < n_; ++i) {
    if (fixed_[i]) continue;
    if (ybounds_.has_lower[i]) dphi -= mu_ * dir.dy(i) / (y_(i) - ybounds_.lower(i));
    if (ybounds_.has_upper[i]) dphi += mu_ * dir.dy(i) / (ybounds_.upper(i) - y_(i));
  }
  for (int i = 0; i < m_; ++i) {
    if (sbounds_.has_lower[i]) dphi -= mu_ * dir.ds(i) / (s_(i) - sbounds_.lower(i));
    if (sbounds_.has_upper[i]) dphi += mu_ * dir.ds(i) / (sbounds_.upper(i) - s_(i));
  }
  return dphi;
}

bool Solve::line_search(const Reduced& red, const Eigen::VectorXd& r0, Direction& dir, Trial& trial,
                        StepInfo& info) {
  // Filter line search (Waechter and Biegler 2006, with Ipopt's constants).
  const double theta = r0.lpNorm<1>();
  const double phi = barrier_objective(f_, y_, s_);
  const double dphi = barrier_slope(dir);
  constexpr double gamma_theta = 1e-5, gamma_phi = 1e-8, delta = 1.0, s_theta = 1.1, s_phi = 2.3,
                   eta_phi = 1e-8, gamma_alpha = 0.05, kappa_soc = 0.99;
  constexpr int max_soc = 4;
  double alpha_min = gamma_theta;
  if (dphi < 0.0) {
    alpha_min = std::min(gamma_theta, -gamma_phi * theta / dphi);
    if (theta <= theta_min_) alpha_min = std::min(alpha_min, delta * std::pow(theta, s_theta) / std::pow(-dphi, s_phi));
  }
  alpha_min *= gamma_alpha;

  // A step that is tiny beside the iterate is taken whole (Ipopt's tiny-step rule).
  double rel = 0.0;
  for (int i = 0; i < n_; ++i) rel = std::max(rel, std::abs(dir.dy(i)) / (1.0 + std::abs(y_(i))));
  for (int i = 0; i < m_; ++i) rel = std::max(rel, std::abs(dir.ds(i)) / (1.0 + std::abs(s_(i))));
  const bool tiny_step = rel < 10.0 * std::numeric_limits<double>::epsilon();

  // Whether a trial point (its theta and phi) is acceptable after a step of `alpha` along
  // the direction; `augment` says whether it must then enter the filter (not an f-type step).
  auto acceptable = [&](double theta_t, double phi_t, double alpha, bool& augment) {
    if (theta_t > theta_max_ || !std::isfinite(phi_t)) return false;
    for (const auto& [ft, fp] : filter_)
      if (theta_t >= ft && phi_t >= fp) return false;
    const bool switching = dphi < 0.0 && alpha * std::pow(-dphi, s_phi) > delta * std::pow(theta, s_theta);
    const bool f_type = theta <= theta_min_ && switching;
    const bool ok = f_type ? phi_t <= phi + eta_phi * alpha * dphi  // Armijo on the barrier objective
                           : theta_t <= (1.0 - gamma_theta) * theta || phi_t <= phi - gamma_phi * theta;
    augment = ok && !f_type;
    return ok;
  };

  trial.y.resize(n_);
  trial.s.resize(m_);
  trial.c.resize(m_);
  trial.f = 0.0;
  double alpha = dir.alpha_max;
  bool augment = false;
  for (bool first = true;; first = false) {
    ++info.trials;
    trial.y = y_ + alpha * dir.dy;
    trial.s = s_ + alpha * dir.ds;
    if (eval_values(trial.y, trial.f, trial.c)) {
      if (tiny_step) break;
      const Eigen::VectorXd r_t = primal_residual(trial.c, trial.s);
      const double theta_t = r_t.lpNorm<1>();
      if (acceptable(theta_t, barrier_objective(trial.f, trial.y, trial.s), alpha, augment)) break;
      if (first && theta_t >= theta) {
        // Second-order corrections: the same matrix, the primal residual replaced by
        // r_soc = alpha_soc r_soc + r(trial), as long as each lowers theta by kappa_soc.
        Eigen::VectorXd r_soc = alpha * r0 + r_t;
        double alpha_soc = alpha, theta_soc_old = theta_t;
        bool accepted = false;
        Direction soc;
        for (int k = 0; k < max_soc; ++k) {
          if (!direction(red, r_soc, soc)) break;
          alpha_soc = soc.alpha_max;
          trial.y = y_ + alpha_soc * soc.dy;
          trial.s = s_ + alpha_soc * soc.ds;
          if (!eval_values(trial.y, trial.f, trial.c)) break;
          const Eigen::VectorXd r_s = primal_residual(trial.c, trial.s);
          const double theta_soc = r_s.lpNorm<1>();
          if (acceptable(theta_soc, barrier_objective(trial.f, trial.y, trial.s), alpha, augment)) {
            accepted = true;
            break;
          }
          if (theta_soc > kappa_soc * theta_soc_old) break;
          theta_soc_old = theta_soc;
          r_soc = alpha_soc * r_soc + r_s;
        }
        if (accepted) {
          dir = std::move(soc);
          alpha = alpha_soc;
          info.soc = true;
          break;
        }
      }
    }
    alpha *= 0.5;
    if (alpha < alpha_min) return false;
  }
  if (augment) filter_.emplace_back((1.0 - gamma_theta) * theta, phi - gamma_phi * theta);
  trial.alpha = alpha;
  info.h_type = augment;
  info.tiny = tiny_step;
  return true;
}

void Solve::take_step(const Direction& dir, const Trial& trial) {
  // Primal and lambda by alpha, the bound multipliers by alpha_z, then Ipopt's safeguard
  // that keeps each z within a factor kappa_sigma of mu / distance.
  y_ = trial.y;
  s_ = trial.s;
  f_ = trial.f;
  c_ = trial.c;
  lam_ += trial.alpha * dir.dlam;
  constexpr double kappa_sigma = 1e10;
  const double alpha_z = dir.alpha_z;
  auto update_z = [&](double& z, double dz, double dist) {
    z += alpha_z * dz;
    z = std::clamp(z, mu_ / (kappa_sigma * dist), kappa_sigma * mu_ / dist);
  };
  for (int i = 0; i < n_; ++i) {
    if (ybounds_.has_lower[i]) update_z(zyl_(i), dir.dzyl(i), y_(i) - ybounds_.lower(i));
    if (ybounds_.has_upper[i]) update_z(zyu_(i), dir.dzyu(i), ybounds_.upper(i) - y_(i));
  }
  for (int i = 0; i < m_; ++i) {
    if (sbounds_.has_lower[i]) update_z(zsl_(i), dir.dzsl(i), s_(i) - sbounds_.lower(i));
    if (sbounds_.has_upper[i]) update_z(zsu_(i), dir.dzsu(i), sbounds_.upper(i) - s_(i));
  }
}

Solve::StepEnd Solve::step(const Eigen::VectorXd& h, StepInfo& info) {
  const Reduced red = reduced_system();
  const Eigen::VectorXd r0 = primal_residual(c_, s_);
  Direction dir;
  double delta_x = 0.0, floor = 0.0;
  for (;;) {
    if (!factorize_corrected(h, red, delta_x, floor)) return StepEnd::no_factorization;
    if (direction(red, r0, dir)) break;
    // The refined residual failed: the factorization is not to be trusted, treated as
    // wrong inertia (Ipopt's residual_ratio_singular): a larger delta_x.
    ++res_.rejected_factorizations;
    floor = delta_x > 0.0 ? 8.0 * delta_x : 1e-20;
    if (floor > 1e40) return StepEnd::no_factorization;
  }
  info = StepInfo{};
  info.delta_x = delta_x;
  info.dnorm = dir.dy.lpNorm<Eigen::Infinity>();
  Trial trial;
  if (!line_search(red, r0, dir, trial, info)) return StepEnd::no_step;
  info.alpha_pr = trial.alpha;
  info.alpha_du = dir.alpha_z;
  take_step(dir, trial);
  return StepEnd::taken;
}

bool Solve::second_order_certified(const Eigen::VectorXd& h) {
  const Reduced red = reduced_system();
  fill_kkt(&h, red.sigma_y, 0.0, red.d);
  ++factorizations_;
  if (!kkt_.ldlt.factorize(kkt_.K, pivot_tolerance(), &kkt_.variable_at)) return false;
  const Eigen::VectorXd& D = kkt_.ldlt.pivots();
  return D.allFinite() && (D.array() < 0.0).count() == m_;
}

double Solve::infeasibility_stationarity() const {
  // d/dy 0.5 |r|^2 = J^T r; d/ds = -r on inequality rows. A component whose descent
  // direction leads into a bound counts times the distance to it (at most 1: Coleman and
  // Li's scaling), so that a minimum of the violation on a bound is stationary.
  const Eigen::VectorXd r = primal_residual(c_, s_);
  const Eigen::VectorXd gy = jac_transpose_times(r);
  double g = 0.0;
  auto term = [&](double gi, const BoundSet& b, int i, double x) {
    if (gi > 0.0 && b.has_lower[i]) gi *= std::min(1.0, x - b.lower(i));
    if (gi < 0.0 && b.has_upper[i]) gi *= std::min(1.0, b.upper(i) - x);
    g = std::max(g, std::abs(gi));
  };
  for (int i = 0; i < n_; ++i)
    if (!fixed_[i]) term(gy(i), ybounds_, i, y_(i));
  for (int i = 0; i < m_; ++i)
    if (!equality_[i] && !inactive_[i]) term(-r(i), sbounds_, i, s_(i));
  return g / std::max(1.0, r.lpNorm<Eigen::Infinity>());
}

void Solve::run() {
  res_.status = SolveStatus::internal_error;
  if (so_.hessian != HessianMode::gauss_newton) {
    kkt_.delta_x_last = 0.0;
    kkt_.zero_failures = 0;
  }
  classify();
  const bool warm_starting = so_.warm_start.x.size() != 0;
  const Clock::time_point deadline =
      so_.max_wall_seconds > 0.0
          ? start_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(so_.max_wall_seconds))
          : Clock::time_point::max();
  auto finish = [&](SolveStatus status) {
    res_.status = status;
    res_.x = y_;
    res_.objective = f_ / obj_scale_;
    res_.lambda = Eigen::VectorXd::Zero(m_);
    for (int i = 0; i < m_; ++i)
      if (!inactive_[i]) res_.lambda(i) = row_scale_(i) * lam_(i) / obj_scale_;
    res_.z_lower = zyl_ / obj_scale_;
    res_.z_upper = zyu_ / obj_scale_;
    // A fixed variable's multiplier is what its dual residual leaves (Ipopt reports it as
    // a bound multiplier too): z_l - z_u = grad f + J^T lambda.
    Eigen::VectorXd r = grad_;
    for (Eigen::Index k = 0; k < jac_.size(); ++k)
      if (!inactive_[kkt_.jac_rows(k)]) r(kkt_.jac_cols(k)) += jac_(k) * lam_(kkt_.jac_rows(k));
    for (int i = 0; i < n_; ++i) {
      if (!fixed_[i]) continue;
      res_.z_lower(i) = std::max(r(i), 0.0) / obj_scale_;
      res_.z_upper(i) = std::max(-r(i), 0.0) / obj_scale_;
    }
  };
  if (!start_point()) return finish(SolveStatus::invalid_number);
  if (!eval_first_order()) return finish(SolveStatus::invalid_number);
  if (!warm_starting) least_square_multipliers();
  const double theta0 = primal_residual(c_, s_).lpNorm<1>();
  theta_max_ = 1e4 * std::max(1.0, theta0);
  theta_min_ = 1e-4 * std::max(1.0, theta0);
  Eigen::VectorXd h(kkt_.hess_rows.size());
  int acceptable_count = 0;
  StepInfo info;
  for (int iter = 0;; ++iter) {
    const Errors e = errors();
    if (opt_.print_level >= 5) print_iteration(iter, e, iter == 0 ? nullptr : &info);
    // A converged point under the exact Hessian is a minimum only where the reduced
    // Hessian is positive definite: one more factorization at it, without delta_x, says
    // so or not (the inertia correction of the last steps may have hidden a saddle).
    auto converged = [&](SolveStatus status) {
      if (so_.hessian == HessianMode::exact && opt_.certify_second_order) {
        if (!eval_hessian(h)) return finish(SolveStatus::invalid_number);
        if (!second_order_certified(h)) return finish(SolveStatus::not_a_minimum);
      }
      return finish(status);
    };
    if (e.e0() <= so_.tolerance && e.primal_unscaled <= opt_.constr_viol_tol && e.dual_unscaled <= 1.0 &&
        e.compl_unscaled <= opt_.compl_inf_tol)
      return converged(SolveStatus::succeeded);
    const bool acceptable = e.e0() <= so_.acceptable_tolerance &&
                            e.primal_unscaled <= opt_.acceptable_constr_viol_tol &&
                            e.compl_unscaled <= opt_.acceptable_compl_inf_tol;
    acceptable_count = acceptable ? acceptable_count + 1 : 0;
    if (acceptable && acceptable_count >= opt_.acceptable_iterations) return converged(SolveStatus::acceptable);
    if (iter >= so_.max_iterations) return finish(SolveStatus::max_iterations);
    const Clock::time_point now = Clock::now();
    if (std::chrono::duration<double>(now - start_).count() >= opt_.max_seconds)
      return finish(SolveStatus::wall_time_exceeded);
    if (now >= deadline) {
      res_.deadline_reached = true;
      return finish(SolveStatus::wall_time_exceeded);
    }
    // Monotone barrier decrease (Ipopt's kappa_eps 10, kappa_mu 0.2, theta_mu 1.5), as
    // many times as the barrier problem is already solved well enough.
    // After a tiny step the barrier goes down at least once whatever the error (Ipopt's
    // forced decrease); a tiny step at the smallest barrier is the end.
    // The smallest barrier is Ipopt's (MonotoneMuUpdate, mu_target 0): min(tol,
    // compl_inf_tol in the scaled problem) / (kappa_eps + 1), low enough for the
    // convergence test's complementarity, which is measured unscaled (errors()).
    const double mu_min = std::min(so_.tolerance, obj_scale_ * opt_.compl_inf_tol) / 11.0;
    Errors em = e;
    bool force = iter > 0 && info.tiny;
    if (force) {
      if (mu_ <= mu_min) return finish(SolveStatus::search_direction_too_small);
      ++res_.forced_barrier_decreases;
    }
    while ((force || em.emu() <= 10.0 * mu_) && mu_ > mu_min) {
      mu_ = std::max(mu_min, std::min(0.2 * mu_, std::pow(mu_, 1.5)));
      filter_.clear();
      em = errors();
      force = false;
    }
    if (!eval_hessian(h)) return finish(SolveStatus::invalid_number);
    const StepEnd end = step(h, info);
    if (end == StepEnd::no_factorization) return finish(SolveStatus::step_computation_error);
    if (end == StepEnd::no_step) {
      // No restoration phase: at a stationary point of the constraint violation that is
      // not feasible the problem is (locally) infeasible, as Ipopt's restoration would find.
      const bool infeasible = e.primal_unscaled > opt_.constr_viol_tol &&
                              infeasibility_stationarity() <= opt_.infeasibility_stationarity_tol;
      return finish(infeasible ? SolveStatus::infeasible : SolveStatus::restoration_failed);
    }
    res_.iterations = iter + 1;
    if (y_.lpNorm<Eigen::Infinity>() > opt_.diverging_iterates_tol) return finish(SolveStatus::diverging);
    if (!eval_first_order()) return finish(SolveStatus::invalid_number);
  }
}

void Solve::print_iteration(int iter, const Errors& e, const StepInfo* info) const {
  if (iter == 0)
    std::printf("iter    objective    inf_pr   inf_du lg(mu)  ||d||  lg(rg) alpha_du alpha_pr  ls\n");
  std::printf("%4d %14.7e %8.2e %8.2e %6.1f", iter, f_ / obj_scale_, e.primal_unscaled, e.dual, std::log10(mu_));
  if (info == nullptr) {
    std::printf("     -      -        -        -   0\n");
    return;
  }
  if (info->delta_x > 0.0)
    std::printf(" %8.2e %5.1f", info->dnorm, std::log10(info->delta_x));
  else
    std::printf(" %8.2e     -", info->dnorm);
  // As Ipopt: f or h for an f- or h-type step, upper case after a second-order correction.
  const char type = info->h_type ? (info->soc ? 'H' : 'h') : (info->soc ? 'F' : 'f');
  std::printf(" %8.2e %8.2e%c %2d\n", info->alpha_du, info->alpha_pr, type, info->trials);
}

}  // namespace

NlpResult InteriorPoint::solve(NlpInterface& nlp, const SolveOptions& options) {
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  const WarmStart& warm = options.warm_start;
  detail::check_warm_start_sizes(warm, n, m, "InteriorPoint");
  if (options.hessian == HessianMode::limited_memory)
    throw std::invalid_argument("InteriorPoint: HessianMode::limited_memory is not supported (exact or gauss_newton)");
  const auto start = Clock::now();
  KktPattern& kkt = ws_->pattern_for(nlp);
  NlpResult result;
  Solve(nlp, options_, options, kkt, ws_->factorizations, result).run();
  result.status_name = status_name(result.status);
  result.total_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace hrom::solvers
