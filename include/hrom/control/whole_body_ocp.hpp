#pragma once
/// \file
/// The whole-body plan (`ocp.legs = free`, docs/whole_body.md): the full HROM
/// (whole_body_model.hpp) on the Hermite–Simpson transcription, states x (36), controls
/// u_L (12) and the EDF forces T (4), t_f fixed or free; the trot's contact schedule
/// (which legs stand when, in fractions of t_f) kept as knot-by-knot bounds on the
/// feet; the robot's limits as bounds on the joints, their rates and the feet. The
/// continuation that reaches it from the scripted plan is solve_whole_body_plan().
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "hrom/collocation/collocation.hpp"
#include "hrom/control/ocp_options.hpp"
#include "hrom/control/planned_walk.hpp"
#include "hrom/control/thrust_ocp.hpp"
#include "hrom/control/whole_body_model.hpp"
#include "hrom/gait/joint_trajectory.hpp"

namespace hrom {

/// Running cost of the whole-body plan, |r|^2 with r = (C_a^T e, C_w^T w, C_u^T (A T),
/// sqrt(w_a) u_L, sqrt(w_h) (q_L - q_s(t)), sqrt(w_hr) (q_L_dot - q_s'(t))) (46): the
/// paper's cost of the thrust plan (ThrustRunningCost; A T is the EDF wrench), a small
/// price on the joint accelerations, and the hold that keeps the legs near the script
/// q_s (the joint table at gait time t; the continuation's first free-legs step, with
/// t_f = T_nominal; zero weights otherwise).
struct WholeBodyRunningCost {
  /// Size of r.
  static constexpr int kResiduals = 46;
  /// Cholesky factors of Q_attitude, Q_rate and R_wrench (lower triangular).
  ///@{
  Mat3<double> C_attitude = Mat3<double>::Identity(), C_rate = Mat3<double>::Identity();
  Mat4<double> C_wrench = Mat4<double>::Identity();
  ///@}
  /// C_wrench^T A: the wrench residual of the EDF forces.
  Mat4<double> CA = Mat4<double>::Identity();
  double sqrt_acceleration_weight = 0.0;  ///< sqrt(w_a)
  /// The script the hold pulls to (not owned; null: no hold).
  const JointTrajectoryTable* hold_table = nullptr;
  /// sqrt(w_h) [1/rad, 1/m] and sqrt(w_hr) [s/rad, s/m].
  ///@{
  double sqrt_hold_weight = 0.0, sqrt_hold_rate_weight = 0.0;
  ///@}

  /// r (22) at x (36), u (16).
  template <class X, class U, class S, class R>
  void residual(const X& x, const U& u, const S& t, R& r) const {
    const Mat3<S> Rot = rotation_zyx<S>(Vec3<S>(x(3), x(4), x(5)));
    const Vec3<S> e = attitude_error<S>(Mat3<S>::Identity(), Rot);
    for (int i = 0; i < 3; ++i) {
      S ra(0.0), rw(0.0);
      for (int k = i; k < 3; ++k) {
        ra += S(C_attitude(k, i)) * e(k);
        rw += S(C_rate(k, i)) * x(StateLayout::w_B + k);
      }
      r(i) = ra;
      r(3 + i) = rw;
    }
    for (int i = 0; i < 4; ++i) {
      S ru(0.0);
      for (int k = 0; k < 4; ++k) ru += S(CA(i, k)) * u(whole_body::kThrust + k);
      r(6 + i) = ru;
    }
    for (int k = 0; k < 12; ++k) r(10 + k) = S(sqrt_acceleration_weight) * u(k);
    if (hold_table == nullptr) {
      for (int k = 22; k < kResiduals; ++k) r(k) = S(0.0);
      return;
    }
    // The script at t as its Taylor polynomial in dt = t - value(t) (zero in value,
    // carrying t's derivatives): value, gradient and Hessian in t exact at the point.
    const double t0 = value(t);
    std::array<JointVec<double>, 4> c;
    hold_table->taylor(t0, c);
    const S dt = t - S(t0);
    const S dt2 = dt * dt;
    for (int k = 0; k < 12; ++k) {
      const S q_s = S(c[0](k)) + S(c[1](k)) * dt + S(c[2](k)) * dt2;
      const S qd_s = S(c[1](k)) + S(2.0 * c[2](k)) * dt + S(3.0 * c[3](k)) * dt2;
      r(22 + k) = S(sqrt_hold_weight) * (x(StateLayout::q_L + k) - q_s);
      r(34 + k) = S(sqrt_hold_rate_weight) * (x(StateLayout::qd_L + k) - qd_s);
    }
  }
  /// L = |r|^2.
  template <class X, class U, class S>
  S operator()(const X& x, const U& u, const S& t) const {
    Eigen::Matrix<S, kResiduals, 1> r;
    residual(x, u, t, r);
    return S(r.squaredNorm());
  }
  /// The exact Hessian H (53 x 53) of sigma L in z = (x, u, t) at x (36), u (16): its
  /// residual groups read disjoint entries, the attitude's (in Phi, by Dual2<3>) the
  /// only nonlinear one; the others are linear, their Hessian 2 C C^T.
  void hessian(const Eigen::Matrix<double, whole_body::kNx, 1>& x, const Eigen::Matrix<double, whole_body::kNu, 1>& /*u*/,
               double t, double sigma, Eigen::Matrix<double, whole_body::kNz, whole_body::kNz>& H) const {
    using D = Dual2<3>;
    H.setZero();
    const Vec3<D> Phi(D::variable(x(3), 0), D::variable(x(4), 1), D::variable(x(5), 2));
    const Vec3<D> e = attitude_error<D>(Mat3<D>::Identity(), rotation_zyx<D>(Phi));
    // r_i = sum_{k >= i} C(k, i) e_k; written out, as GCC takes a constant Dual2 that
    // becomes a variable in a loop for one read uninitialized.
    const D r0 = D(C_attitude(0, 0)) * e(0) + D(C_attitude(1, 0)) * e(1) + D(C_attitude(2, 0)) * e(2);
    const D r1 = D(C_attitude(1, 1)) * e(1) + D(C_attitude(2, 1)) * e(2);
    const D r2 = D(C_attitude(2, 2)) * e(2);
    const D s = r0 * r0 + r1 * r1 + r2 * r2;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) H(3 + a, 3 + b) = sigma * s.hessian(a, b);
    H.block<3, 3>(StateLayout::w_B, StateLayout::w_B) = 2.0 * sigma * C_rate * C_rate.transpose();
    constexpr int kT = whole_body::kNx + whole_body::kThrust;
    H.block<4, 4>(kT, kT) = 2.0 * sigma * CA.transpose() * CA;
    H.block<12, 12>(whole_body::kNx, whole_body::kNx).diagonal().setConstant(
        2.0 * sigma * sqrt_acceleration_weight * sqrt_acceleration_weight);
    if (hold_table == nullptr) return;
    // |a (y - s(t))|^2: 2 a^2 [I, -s'; -s'^T, |s'|^2 - (y - s) . s''] in (y, t), for y = q
    // (s = q_s) and y = q_dot (s = q_s').
    std::array<JointVec<double>, 4> c;
    hold_table->taylor(t, c);
    constexpr int kt = whole_body::kNz - 1;
    for (int k = 0; k < 12; ++k) {
      const int iq = StateLayout::q_L + k, id = StateLayout::qd_L + k;
      const double a2 = 2.0 * sigma * sqrt_hold_weight * sqrt_hold_weight;
      const double b2 = 2.0 * sigma * sqrt_hold_rate_weight * sqrt_hold_rate_weight;
      const double s1 = c[1](k), s2 = 2.0 * c[2](k);              // q_s', q_s''
      const double d1 = 2.0 * c[2](k), d2 = 6.0 * c[3](k);        // q_s'', q_s'''
      H(iq, iq) += a2;
      H(iq, kt) -= a2 * s1;
      H(kt, iq) -= a2 * s1;
      H(kt, kt) += a2 * (s1 * s1 - (x(iq) - c[0](k)) * s2);
      H(id, id) += b2;
      H(id, kt) -= b2 * d1;
      H(kt, id) -= b2 * d1;
      H(kt, kt) += b2 * (d1 * d1 - (x(id) - c[1](k)) * d2);
    }
  }
};

/// The whole-body problem's functors on the generic transcription.
using WholeBodyProblemBase = collocation::Problem<whole_body::kNx, whole_body::kNu, WholeBodyOcpModel,
                                                  WholeBodyRunningCost, ThrustSpeedCost, WholeBodyFeet>;
/// The whole-body problem: assembled by the run-time-size core the library compiles
/// once, so this problem compiles only its functors' AD (whole_body_ocp.cpp).
struct WholeBodyProblem : WholeBodyProblemBase {
  /// The run-time-size assembly (collocation::detail::core_of).
  static constexpr bool kRunTimeSizeAssembly = true;
  WholeBodyProblem() = default;
  /// From the problem built by the with_* functions.
  explicit WholeBodyProblem(WholeBodyProblemBase p) : WholeBodyProblemBase(std::move(p)) {}
};
/// Its Hermite-Simpson transcription.
using WholeBodyTranscription = collocation::Transcription<WholeBodyProblem>;

/// The whole-body plan of one walk, transcribed once and re-solvable under other t_f
/// ranges (a continuation).
class WholeBodyOcp {
 public:
  /// The whole `walk` from walk.x0 (36, fixed), over options.intervals knots intervals,
  /// with options' objective and limits; t_f fixed at walk.duration (set_final_time_range
  /// frees it). Throws OptionError (key `gait`) when the legs cannot follow the gait, and
  /// (key ocp.edge_margin) when the margin leaves no room on the beam.
  WholeBodyOcp(const PlannedWalk& walk, const ThrustOcpOptions& options);
  /// Out of line: the transcription's AD is compiled in whole_body_ocp.cpp only.
  ~WholeBodyOcp();
  WholeBodyOcp(const WholeBodyOcp&) = delete;
  WholeBodyOcp& operator=(const WholeBodyOcp&) = delete;

  /// Bounds of the next solves on t_f [s]; lo == hi fixes it.
  void set_final_time_range(double tf_lo, double tf_hi);
  /// The plan's last knot at least `distance` [m] ahead of the first in world x (p_x,N
  /// >= p_x,0 + distance); a negative value drops the bound.
  void set_min_distance(double distance);
  /// Objective of the next solves: options.objective's cost (tracking: the paper's
  /// cost and the speed cost; time_weighted: plus time_weight t_f; min_time: t_f plus
  /// min_time_tracking_weight times the running cost, roll and pitch bounded).
  void set_objective(OcpObjective objective);
  /// The hold of the next solves: weights w_h [1/rad^2, 1/m^2 per knot] on q_L - q_s(t)
  /// and w_hr [s^2/rad^2, s^2/m^2] on q_L_dot - q_s'(t), q_s the joint table at gait time
  /// t (so only while t_f = T_nominal); 0, 0: none.
  void set_hold(double weight, double rate_weight);
  /// Hessian mode (automatic: exact), iteration limit and tolerance of the next solves.
  void configure(OcpHessian hessian, int max_iterations, double tolerance,
                 const std::map<std::string, solvers::IpoptOption>& extra = {});
  /// Solve from a guess (states 36 x (N+1), controls 16 x (N+1), t_f).
  collocation::Solution solve(const collocation::Guess& guess);
  /// Solve from a primal point of this transcription.
  collocation::Solution solve_from(const Eigen::VectorXd& y);

  /// The transcription the solves run on.
  WholeBodyTranscription& transcription() { return *transcription_; }
  /// The problem as last set.
  const WholeBodyProblem& problem() const { return transcription_->problem(); }
  /// Whether leg i stands at knot j (the trot's schedule at gait time tau_j T_nominal).
  bool stance(int leg, int knot) const { return stance_[static_cast<std::size_t>(knot)][static_cast<std::size_t>(leg)]; }
  /// The gait's joint table (the scripted legs).
  const JointTrajectoryTable& joint_table() const { return *table_; }
  /// The walk the plan is for.
  const PlannedWalk& walk() const { return walk_; }
  /// The guess the scripted plan `scripted` (a ThrustOcp solution on the same knots)
  /// gives: its body states and wrenches (as EDF forces), the legs from the joint table
  /// at each knot's gait time with their rates and accelerations scaled by the plan's
  /// sigma = T_nominal / t_f.
  collocation::Guess scripted_guess(const collocation::Solution& scripted) const;
  /// The EDF forces (4 x (N+1)) of a solution's controls.
  static Eigen::MatrixXd edf_forces(const Eigen::MatrixXd& controls) { return controls.bottomRows(4); }

 private:
  void set_bounds();

  PlannedWalk walk_;
  ThrustOcpOptions options_;
  std::unique_ptr<JointTrajectoryTable> table_;
  std::vector<std::array<bool, 4>> stance_;
  std::unique_ptr<WholeBodyTranscription> transcription_;
  solvers::SolveOptions solve_options_;
  double hold_weight_ = 0.0, hold_rate_weight_ = 0.0;
};

/// The bounds a whole-body plan's optimum sits on, as `name:knots` entries joined by ','
/// (edf_force_min, edf_force_max, roll, pitch, phi_rate, gamma_rate, length_rate, phi,
/// gamma, length, slip, edge, clearance, sink) and t_f_min / t_f_max; "none" when interior.
std::string whole_body_active_constraints(const WholeBodyOcp& ocp, const collocation::Solution& plan);

/// One solve of the continuation: what it was and how it ended.
struct WholeBodyStep {
  std::string name;                  ///< e.g. "scripted legs", "legs released", "min_time, t_f free"
  collocation::Solution solution;    ///< its result
};

/// The whole-body plan of `walk` for options.objective, by continuation from
/// `first_guess` (the PD walk's rollout): (1) the scripted plan (ThrustOcp, legs held
/// to the script, t_f = walk.duration); (2) the legs held to the script's spline, then
/// released, t_f fixed; then for time_weighted and min_time one solve with t_f free in
/// [free_tf_min_ratio, tf_max_ratio] walk.duration, covering at least the distance of
/// (2). Each step starts from the last. Throws PlanNotConverged
/// naming the step that did not converge. `steps` receives every solve, in order.
std::unique_ptr<WholeBodyOcp> solve_whole_body_plan(const PlannedWalk& walk, const ThrustOcpOptions& options,
                                                    const BodyTrajectory& first_guess,
                                                    std::vector<WholeBodyStep>& steps);

}  // namespace hrom
