#pragma once
/// \file
/// The HROM thrust problem on the generic Hermite–Simpson transcription
/// (docs/model.md §11, §12): states are the body's 12 plus the gait's
/// time scale sigma (thrust_ocp_model.hpp), controls the EDF wrench (f_z, m_x, m_y,
/// m_z) in body axes, the four EDF forces it maps to within [0, max_force] at every
/// knot (linear path constraints, docs/model.md §11), and
///   J = sum_knots [ e^T Q e + w^T Q_rate w + u^T R u ] + w_v ((p_x,N - p_x,0) / t_f - v_ref)^2.
/// Two horizons use it: the whole walk with t_f free (the gait stretches with it,
/// sigma t_f = T_nominal), and the receding horizon with t_f and sigma = 1 fixed.
#include <map>
#include <memory>
#include <string>

#include "hrom/collocation/collocation.hpp"
#include "hrom/solvers/interior_point/solver.hpp"
#include "hrom/solvers/ipopt/solver.hpp"
#include "hrom/control/ocp_options.hpp"
#include "hrom/control/planned_walk.hpp"
#include "hrom/control/thrust_ocp_model.hpp"

namespace hrom {

/// Running cost e^T Q e + w^T Q_rate w + u^T R u (the paper's, docs/model.md §11) with e the
/// attitude error from the rotation matrix against the level reference, written as the
/// sum of squares |r|^2 of r = (C_a^T e, C_w^T w, C_u^T u) with Q = C C^T (Cholesky), so
/// the Gauss-Newton Hessian needs r's first derivatives only.
struct ThrustRunningCost {
  /// Size of r: 3 attitude, 3 rate and 4 wrench residuals.
  static constexpr int kResiduals = 10;
  /// Cholesky factors of Q_attitude, Q_rate and R_wrench (lower triangular).
  ///@{
  Mat3<double> C_attitude = Mat3<double>::Identity(), C_rate = Mat3<double>::Identity();
  Mat4<double> C_wrench = Mat4<double>::Identity();
  ///@}

  /// From the weights, each symmetric positive definite (std::invalid_argument otherwise).
  static ThrustRunningCost from_weights(const Mat3<double>& Q_attitude, const Mat3<double>& Q_rate,
                                        const Mat4<double>& R_wrench);

  /// r (10) at body state x (13) and wrench u (4).
  template <class X, class U, class S, class R>
  void residual(const X& x, const U& u, const S& /*t*/, R& r) const {
    const Mat3<S> Rot = rotation_zyx<S>(Vec3<S>(x.template segment<3>(3)));
    const Vec3<S> e = attitude_error<S>(Mat3<S>::Identity(), Rot);
    for (int i = 0; i < 3; ++i) {
      S ra(0.0), rw(0.0);
      for (int k = i; k < 3; ++k) {  // C^T is upper triangular
        ra += S(C_attitude(k, i)) * e(k);
        rw += S(C_rate(k, i)) * x(9 + k);
      }
      r(i) = ra;
      r(3 + i) = rw;
    }
    for (int i = 0; i < 4; ++i) {
      S ru(0.0);
      for (int k = i; k < 4; ++k) ru += S(C_wrench(k, i)) * u(k);
      r(6 + i) = ru;
    }
  }
  /// r (10) and its Jacobian dr/dz (10 x 18) in z = (x, u, t), by hand: the same as
  /// residual() with AD to round-off (tests/control/test_thrust_ocp.cpp).
  void residual_jacobian(const ThrustOcpState& x, const ThrustOcpControl& u, double t,
                         Eigen::Matrix<double, kResiduals, 1>& r, Eigen::Matrix<double, kResiduals, 18>& J) const {
    residual(x, u, t, r);
    const EulerTrig<double> trig(Vec3<double>(x.segment<3>(3)));
    const std::array<Mat3<double>, 3> dR = trig.rotation_derivatives();
    Mat3<double> de;  // d attitude_error(I, R) / dPhi
    for (int k = 0; k < 3; ++k)
      de.col(k) = 0.5 * Vec3<double>(dR[k](2, 1) - dR[k](1, 2), dR[k](0, 2) - dR[k](2, 0), dR[k](1, 0) - dR[k](0, 1));
    J.setZero();
    J.block<3, 3>(0, 3) = C_attitude.transpose() * de;
    J.block<3, 3>(3, 9) = C_rate.transpose();
    J.block<4, 4>(6, 13) = C_wrench.transpose();
  }
  /// L = |r(x, u)|^2.
  template <class X, class U, class S>
  S operator()(const X& x, const U& u, const S& t) const {
    Eigen::Matrix<S, kResiduals, 1> r;
    residual(x, u, t, r);
    return S(r.squaredNorm());
  }
};

/// Terminal cost: weight on the average forward speed's error over the horizon, plus a
/// price on the horizon's length, w_v ((p_x,N - p_x,0) / t_f - v_ref)^2 + w_t t_f.
struct ThrustSpeedCost {
  double weight = 0.0;       ///< w_v [s^2/m^2]
  double v_ref = 0.1;        ///< [m/s]
  double x_start = 0.0;      ///< p_x at the first knot (fixed by the initial state) [m]
  double time_weight = 0.0;  ///< w_t [cost per s]
  /// phi(x_N, t_f).
  template <class X, class S>
  S operator()(const X& x_N, const S& t_f) const {
    const S dv = (x_N(0) - S(x_start)) / t_f - S(v_ref);
    return S(S(weight) * dv * dv + S(time_weight) * t_f);
  }
};

/// The EDF forces g = T = A^-1 u (4), bounded to [0, max_force] by the path bounds.
struct EdfForces {
  /// A^-1: the EDF forces T (4) [N] of a wrench u (4).
  Mat4<double> wrench_to_forces = Mat4<double>::Identity();
  /// g = A^-1 u.
  template <class X, class U, class G>
  void operator()(const X& /*x*/, const U& u, G& g) const {
    using S = typename G::Scalar;
    for (int i = 0; i < 4; ++i) {
      S T(0.0);
      for (int k = 0; k < 4; ++k) T += S(wrench_to_forces(i, k)) * u(k);
      g(i) = T;
    }
  }
};

/// r = sigma t_f - T_nominal = 0: the whole gait is walked in the horizon (free t_f
/// only; the fixed horizon has no boundary row).
struct GaitTimeBoundary {
  double gait_duration = 0.0;  ///< T_nominal [s]
  /// r(0) = sigma t_f - T_nominal, with sigma from x_0 (nothing when r is empty).
  template <class X, class S, class R>
  void operator()(const X& x_0, const X& /*x_N*/, const S& t_f, R& r) const {
    if (r.size() == 0) return;
    r(0) = x_0(12) * t_f - S(gait_duration);
  }
};

/// The thrust problem: the optimizer's model, the paper's cost, the speed cost, the EDF
/// bounds and the gait-time boundary.
using ThrustProblem =
    collocation::Problem<ThrustOcpModel::nx, ThrustOcpModel::nu, ThrustOcpModel, ThrustRunningCost,
                         ThrustSpeedCost, EdfForces, GaitTimeBoundary>;
/// Its Hermite-Simpson transcription.
using ThrustTranscription = collocation::Transcription<ThrustProblem>;

/// One thrust problem, transcribed once and re-solvable (its own joint table, model and
/// sparsity patterns). Not copyable: the transcription points into the table.
class ThrustOcp {
 public:
  /// The whole `walk` (gait time 0 .. walk.duration) from walk.x0, with the cost, bounds
  /// and t_f range of options.objective (t_f = walk.duration under tracking, else free in
  /// [tf_min_ratio, tf_max_ratio] walk.duration). Throws OptionError (key `gait`) when
  /// the legs cannot follow the gait (make_gait()).
  static std::unique_ptr<ThrustOcp> whole_walk(const PlannedWalk& walk, const ThrustOcpOptions& options);
  /// A receding horizon: `intervals` intervals over `horizon` s with sigma = 1 and t_f
  /// fixed; its start time and state are set by set_start_state before each solve.
  /// Until then it starts at t = 0 from walk.x0.
  static std::unique_ptr<ThrustOcp> receding(const PlannedWalk& walk, const ThrustOcpOptions& options,
                                             double horizon, int intervals);

  /// Out of line: the destructor needs the transcription's vtable, which instantiates every
  /// virtual member (the AD Jacobian and Hessian); defined once in thrust_ocp.cpp, so the
  /// files that only hold a ThrustOcp do not compile them again.
  ~ThrustOcp();
  ThrustOcp(const ThrustOcp&) = delete;
  ThrustOcp& operator=(const ThrustOcp&) = delete;

  /// Pin the first knot to time t0 [s] and body state x0 (13; its sigma is ignored: the
  /// time scale keeps its range). The legs are at gait time sigma t.
  void set_start_state(double t0, const ThrustOcpState& x0);
  /// Pin the first knot's wrench to u0 (4), e.g. the command in force when the solve
  /// starts, so that consecutive receding-horizon plans join without a jump; nullptr
  /// frees it again (within the knots' control bounds).
  void set_start_control(const Vec4<double>* u0);
  /// Bound EDF `fan`'s force (0 FR ... 3 HL) to zero at every knot of the next solves:
  /// a fan known dead (disturbance.fault.known). The other fans keep their bounds.
  void set_dead_fan(int fan);
  /// Bound EDF `fan`'s force (0 FR ... 3 HL) to zero at the knots whose walk time
  /// t0 + tau_j t_f is at or after from_s [s] for a horizon of t_f [s], as knot-by-knot
  /// path bounds (collocation::ProblemData::knot_path_bounds); the knots before keep the
  /// EDF bounds of every fan. Replaces the previous call's placement, so that a solve with
  /// a free t_f can place the fault again at the t_f it reached. Returns the first bounded
  /// knot, N + 1 when the horizon ends before from_s.
  int set_dead_fan_from(int fan, double from_s, double t_f);
  /// Bound every EDF force to [lo, hi] [N] at every knot of the next solves, but a fan
  /// bounded to zero (set_dead_fan(), or set_dead_fan_from() at a knot), which stays so.
  void set_edf_force_range(double lo, double hi);
  /// The EDF-force bounds the problem was built with: [margin, upper] [N] (the thrust
  /// budget less ocp.force_margin), the same for every fan.
  const collocation::Bounds& built_edf_bounds() const { return built_edf_bounds_; }
  /// Bounds of the next solves on t_f [s] (and so on the gait's time scale sigma =
  /// T_nominal / t_f); lo == hi fixes it.
  void set_final_time_range(double tf_lo, double tf_hi);
  /// The nominal gait duration T_nominal = sigma t_f the horizon covers [s].
  double gait_duration() const { return gait_duration_; }
  /// Hessian mode, iteration limit and tolerance of the next solves (either solver); extra
  /// Ipopt options (name -> value) are applied last, to Ipopt's solves only. Under the
  /// exact Hessian, mumps_pivtol is 1e-7 unless extra sets it (measured: see
  /// thrust_ocp.cpp). OcpHessian::automatic is resolved against the t_f range at this
  /// call: configure again after set_final_time_range.
  void configure(OcpHessian hessian, int max_iterations, double tolerance,
                 const std::map<std::string, solvers::IpoptOption>& extra = {});
  /// The NLP solver of the next solves. OcpSolver::interior_point keeps one
  /// solvers::InteriorPoint in this object, so that its KKT analysis serves every solve;
  /// a solve it ends Restoration_Failed or Infeasible_Problem_Detected (no restoration
  /// phase, which would search further), Error_In_Step_Computation
  /// (no factorization it can trust) or Not_A_Local_Minimum (exact Hessian, a converged
  /// point without the inertia of a minimum) is solved again by Ipopt from the same start
  /// (ipopt_rescues()). Kept by configure().
  void set_solver(OcpSolver solver);
  /// Under OcpSolver::ipopt, keep one Ipopt application across the solves of one
  /// structure and options (solvers::IpoptSolver with reoptimize: ReOptimizeTNLP)
  /// instead of a new one per solve. Off by default; hrom-bench-mpc measures both.
  void set_ipopt_reoptimize(bool on) {
    if (!on) ipopt_.reset();
    else if (!ipopt_) ipopt_ = std::make_unique<solvers::IpoptSolver>(true);
  }
  /// The re-optimizing Ipopt (set_ipopt_reoptimize); else null.
  const solvers::IpoptSolver* reoptimizing_ipopt() const { return ipopt_.get(); }
  /// Settings of the interior point (OcpSolver::interior_point) for the next solves: its
  /// own, typed (SolveOptions::ipopt and configure()'s `extra` are Ipopt's alone). Kept
  /// by configure() and set_solver().
  void set_interior_point_options(const solvers::InteriorPointOptions& options);
  /// The NLP solver of the next solves (set_solver).
  OcpSolver solver() const { return interior_point_ ? OcpSolver::interior_point : OcpSolver::ipopt; }
  /// The interior-point solver the solves run on (OcpSolver::interior_point); else null.
  const solvers::InteriorPoint* interior_point() const { return interior_point_.get(); }
  /// Solves the interior point handed to Ipopt so far (see set_solver).
  long ipopt_rescues() const { return ipopt_rescues_; }
  /// Wall-clock limit of each next solve [s] (solvers::SolveOptions::max_wall_seconds;
  /// 0: none). Kept by configure().
  void set_wall_time_limit(double seconds) { wall_time_limit_ = seconds; }
  /// solvers::SolveOptions::max_interval_error of each next solve (default 1e-3; 0
  /// measures nothing, which the MPC uses: its solves have a deadline). Kept by configure().
  void set_interval_error_limit(double limit) { interval_error_limit_ = limit; }
  /// Threads for the per-point derivatives of the next solves (SolveOptions::threads;
  /// set on the transcription at once). Kept by configure().
  void set_threads(int n) {
    transcription_->set_threads(n);
    solve_options_.threads = n;
  }
  /// Solve from a guess (states 13 x (N+1), wrenches 4 x (N+1), t_f).
  collocation::Solution solve(const collocation::Guess& guess);
  /// Solve from a primal-dual point (sizes of this transcription).
  collocation::Solution solve(const solvers::WarmStart& warm);
  /// Solve from a primal point only (a decision vector of this transcription), e.g. the
  /// solution of the same problem under other bounds.
  collocation::Solution solve_from(const Eigen::VectorXd& y);

  /// The transcription the solves run on.
  ThrustTranscription& transcription() { return *transcription_; }
  /// The problem as last set (start state, t_f range).
  const ThrustProblem& problem() const { return transcription_->problem(); }
  /// The walk the problem was built for.
  const PlannedWalk& walk() const { return walk_; }
  /// EDF forces (4 x K) of wrenches (4 x K).
  Eigen::MatrixXd edf_forces(const Eigen::MatrixXd& wrenches) const { return A_inv_ * wrenches; }

 private:
  ThrustOcp(const PlannedWalk& walk, const ThrustOcpOptions& options, int intervals, double tf_lo, double tf_hi,
            bool free_time_scale);
  /// One solve with `o` plus the limits and solver set on this object.
  collocation::Solution run(solvers::SolveOptions o);

  PlannedWalk walk_;
  double gait_duration_ = 0.0;
  Mat4<double> A_inv_;
  std::unique_ptr<JointTrajectoryTable> table_;
  std::unique_ptr<ThrustTranscription> transcription_;
  solvers::SolveOptions solve_options_;
  std::unique_ptr<solvers::InteriorPoint> interior_point_;  // null: Ipopt
  solvers::InteriorPointOptions interior_point_options_;
  std::unique_ptr<solvers::IpoptSolver> ipopt_;  // re-optimizing Ipopt; null: a new one per solve
  long ipopt_rescues_ = 0;
  collocation::Bounds built_edf_bounds_;
  double wall_time_limit_ = 0.0;
  double interval_error_limit_ = solvers::SolveOptions{}.max_interval_error;
};

}  // namespace hrom
