#pragma once
/// \file
/// The optimal thrust controllers (docs/controllers.md; the paper's
/// "further improvement"): `optimal` solves the thrust problem of thrust_ocp.hpp once
/// for the whole walk and tracks the plan; `mpc` re-solves a receding horizon every
/// period from the simulated state and tracks the latest solution in between.
///
/// Tracking, at the walk's control rate: the plan's wrench (linear between knots) as
/// feed-forward plus the PD law of pd.* on the deviation from the plan's attitude and
/// rates (cubic Hermite between knots), allocated to the four EDFs within their bounds.
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "hrom/control/pd_thrust.hpp"
#include "hrom/control/thrust_controller.hpp"
#include "hrom/control/thrust_ocp.hpp"
#include "hrom/control/whole_body_ocp.hpp"

namespace hrom {

/// One NLP solve of a controller (either solver).
struct SolveRecord {
  double t = 0.0;            ///< walk time of the solve's first knot [s]
  double read_t = 0.0;       ///< walk time of the state the solve started from [s] (MPC: t minus the latency)
  std::string status;        ///< the solve's status name (solvers::status_name)
  /// The solver's iterations.
  int iterations = 0;
  double wall_ms = 0.0;      ///< wall time of the solve [ms]
  double function_ms = 0.0;  ///< of it, in cost and constraint values [ms]
  double derivative_ms = 0.0;  ///< of it, in gradients, Jacobians and Hessians [ms]
  /// The objective at the solve's result.
  double cost = 0.0;
  bool success = false;      ///< Solve_Succeeded or Solved_To_Acceptable_Level
  /// Stopped at MpcOptions::deadline; the previous plan stayed in force.
  bool late = false;
  /// Walk time at which the solve's outcome took effect (its plan, or PD after a failure):
  /// the time its state was read plus the latency [s].
  double applied_t = 0.0;
  /// MPC with a latency: wall time of the prediction before the solve [ms]. Not part of
  /// wall_ms; a measured latency, the deadline and the solve_ms_* figures take both.
  double predict_ms = 0.0;
};

/// What a controller's solves and tracking came to (the summary's optimizer keys).
struct OptimizerReport {
  std::string solve_status;    ///< offline: the solve's; MPC: the most frequent
  long solve_iterations = 0;   ///< offline: the solve's; MPC: summed over all solves
  double t_f = 0.0;            ///< offline: the plan's walk duration; MPC: the horizon [s]
  /// Median, 95th and 99th percentile and largest wall time of the solves, each with its
  /// prediction (SolveRecord::predict_ms) [ms].
  ///@{
  double solve_ms_median = 0.0, solve_ms_p95 = 0.0, solve_ms_p99 = 0.0, solve_ms_max = 0.0;
  ///@}
  /// NLP solves run.
  long solve_count = 0;
  long fallback_count = 0;     ///< MPC: failed solves, whose periods fell back to PD
  long deadline_misses = 0;    ///< MPC: solves stopped at mpc.deadline (the previous plan went on)
  double plan_tracking_error_deg = 0.0;  ///< max rotation angle between plan and walk [deg]
  double plan_tracking_rms_deg = 0.0;    ///< its RMS over the control periods [deg]
  std::string objective;                 ///< offline: ocp.objective; MPC: tracking
  double plan_distance_m = 0.0;          ///< offline: the plan's p_x,N - p_x,0 [m]; MPC: 0
  /// Offline: the bounds the plan's optimum sits on, as `name:knots` entries joined by
  /// ',' (edf_force_min, edf_force_max, roll, pitch) and t_f_min / t_f_max; "none" when
  /// the optimum is interior (a free t_f is then set by the price on time). MPC: "".
  std::string active_constraints;
};

/// The bounds a whole-walk plan sits on (OptimizerReport::active_constraints).
std::string active_constraints(const ThrustOcp& ocp, const collocation::Solution& plan);

/// Feed-forward from a solution plus PD on the deviation from it.
class PlanTracker {
 public:
  /// EDF forces are allocated within [0, min(max_force, force_budget)].
  PlanTracker(const Model& model, const PdThrustOptions& feedback, double force_budget);
  /// Command for walk state x at time t following `plan` (times in walk time).
  ThrustCommand command(const collocation::Solution& plan, const State& x, double t);
  /// The wrench (f_z, m_x, m_y, m_z) [N, N m] command() allocates, for attitude euler_ypr
  /// (yaw, pitch, roll) [rad] and body rates omega_B [rad/s] at t: the plan's plus the
  /// feedback on the deviation from it. With fans that lag (thrusters.time_constant tau
  /// > 0) and `lead`, the plan's part is u + tau u_dot, which a first-order fan turns
  /// into u.
  Vec4<double> wanted_wrench(const collocation::Solution& plan, const Vec3<double>& euler_ypr,
                             const Vec3<double>& omega_B, double t, bool lead = true) const;
  /// Rotation angle between the plan's attitude at t and x's [rad].
  static double deviation(const collocation::Solution& plan, const State& x, double t);
  /// From time from_s [s] on, allocate over the fans but `fan` (0 FR ... 3 HL), which
  /// is never commanded (allocate_thrust()'s dead_fan).
  void set_fan_outage(int fan, double from_s) {
    dead_fan_ = fan;
    dead_from_ = from_s;
  }

 private:
  Thrusters thrusters_;
  PdThrustOptions feedback_;
  double lead_s_ = 0.0;
  int dead_fan_ = -1;
  double dead_from_ = 0.0;
};

/// Statistics of the solves' wall times into r's solve_ms_* (median, 95th and 99th
/// percentile, max) [ms].
void solve_time_stats(const std::vector<SolveRecord>& solves, OptimizerReport& r);

/// The min_time solves after the tracking start: the bound on t_f steps down from
/// sim.duration to o.tf_min_ratio sim.duration in equal steps of at most
/// o.min_time_step (1 when tf_min_ratio >= 1).
int min_time_steps(const ThrustOcpOptions& o);

/// The whole-walk scripted plan of `ocp` (built for `walk` and `options`) from the PD
/// walk's rollout `first_guess`. Where that solve does not converge and the EDF limit
/// thrusters.max_force is below options.force_budget, by continuation on the limit: the
/// same problem with every EDF allowed the budget, from the same guess, then `ocp` from
/// that optimum (a PD walk saturated at a low limit is a poor start; a plan at a higher
/// limit is a close one). Every solve is appended to `solves`, in order; the last one
/// is the plan, converged or not.
void solve_scripted_from_pd(ThrustOcp& ocp, const PlannedWalk& walk, const ThrustOcpOptions& options,
                            const BodyTrajectory& first_guess, std::vector<collocation::Solution>& solves);

/// Thrown by OptimalThrust when a plan's Ipopt solve does not converge. what() names
/// the solve and its status; `report` carries the solves as far as they went
/// (solve_status of the failed solve, iterations summed, t_f of its last iterate,
/// solve times, objective; no plan figures), e.g. for a summary of the failed run.
struct PlanNotConverged : std::runtime_error {
  /// `what`: the message; `r`: the report of the solves so far.
  PlanNotConverged(const std::string& what, OptimizerReport r) : std::runtime_error(what), report(std::move(r)) {}
  OptimizerReport report;  ///< the solves so far (OptimalThrust::report()'s keys, no plan figures)
};

/// A fan known dead from a time on (disturbance.fault.known), for the offline plan.
struct FanOutage {
  int fan = -1;         ///< 0 FR, 1 HR, 2 FL, 3 HL; -1: every fan works
  double from_s = 0.0;  ///< walk time from which it gives no force [s]
  /// Whether a fan is dead.
  bool on() const { return fan >= 0; }
};

/// The offline optimal controller: one plan of the whole walk, solved in the
/// constructor, tracked with PD on the deviation (PlanTracker).
class OptimalThrust final : public ThrustController {
 public:
  /// Solves the whole `walk` for options.objective from `first_guess` (resampled onto
  /// the knots, over walk.duration: e.g. the PD walk's rollout, sim/walk.hpp
  /// pd_rollout()); under OcpObjective::min_time it first solves the tracking plan at
  /// t_f = walk.duration from it and starts min_time there, lowering the bound on t_f in
  /// min_time_steps(options) solves. The plan is
  /// tracked with `feedback`'s gains. Throws PlanNotConverged when a solve does not
  /// converge.
  /// With options.legs = free the plan is the whole-body plan (solve_whole_body_plan(),
  /// docs/whole_body.md), whose joints become the joint tracker's references
  /// (joint_references()).
  /// With `outage` on and scripted legs, every solve bounds the dead fan's force to zero
  /// at the knots from outage.from_s on (ThrustOcp::set_dead_fan_from), placed at the
  /// t_f the solve starts from; under a free t_f a converged plan whose t_f moves the
  /// first such knot is solved again from itself with the fault placed at its t_f, at
  /// most kOutagePlacements solves in all (docs/disturbances.md, "Fan faults"), and
  /// Ipopt makes no second-order corrections unless options.ipopt sets max_soc. The
  /// tracker allocates over the three working fans from then on. With free legs only the
  /// tracker knows of it.
  OptimalThrust(const PlannedWalk& walk, const PdThrustOptions& feedback, const ThrustOcpOptions& options,
                const BodyTrajectory& first_guess, const FanOutage& outage = {});
  /// The most solves one plan takes to place a fan outage at its own t_f (see above).
  static constexpr int kOutagePlacements = 4;
  std::string name() const override { return "optimal"; }
  ThrustCommand compute(const State& x, double t) override;
  /// The whole-body plan's joints at t (Hermite interpolants of q_L and q_L_dot, u_L
  /// linear between knots); false for scripted legs.
  bool joint_references(double t, JointVec<double>& q, JointVec<double>& q_dot, JointVec<double>& q_ddot) const override;
  /// The tracker allocates over the three working fans from from_s on; the plan, solved
  /// at construction (for the constructor's `outage`), is not solved again.
  void set_fan_outage(int fan, double from_s) override { tracker_.set_fan_outage(fan, from_s); }
  /// The plan's first knot at which the dead fan is bounded to zero (the constructor's
  /// `outage`), or -1 with no outage or free legs.
  int outage_knot() const { return outage_knot_; }

  /// The plan: knot times, body states (13), wrenches (4), t_f. With free legs, the body
  /// part of the whole-body plan (sigma = T_nominal / t_f; wrenches of its EDF forces).
  const collocation::Solution& plan() const { return plan_; }
  /// The whole-body plan (states 36, controls u_L and T), or null for scripted legs.
  const collocation::Solution* whole_body_plan() const { return whole_body_ ? &whole_plan_ : nullptr; }
  /// EDF forces of the plan's knots (4 x (N+1)).
  Eigen::MatrixXd plan_forces() const {
    return whole_body_ ? WholeBodyOcp::edf_forces(whole_plan_.controls) : ocp_->edf_forces(plan_.controls);
  }
  /// The plan's walk duration t_f [s]: simulate the plan with the walk stretched to it
  /// (sim/walk.hpp, stretch_walk()).
  double final_time() const { return plan_.final_time; }
  /// The plan's Ipopt solve(s), in order.
  const std::vector<SolveRecord>& solves() const { return solves_; }
  /// The plan's solves and its tracking so far (the summary's optimizer keys).
  OptimizerReport report() const;

 private:
  /// The solves' part of the report, `last` the last of solves_: its status and t_f, the
  /// iterations summed, the solve times; no plan or tracking figures (report() adds them).
  OptimizerReport solves_report(const collocation::Solution& last) const;

  /// The whole-body continuation (options.legs = free), in place of the scripted solves.
  void solve_whole_body(const PlannedWalk& walk, const BodyTrajectory& first_guess);

  ThrustOcpOptions options_;
  std::unique_ptr<ThrustOcp> ocp_;  // scripted legs
  std::unique_ptr<WholeBodyOcp> whole_body_;  // free legs
  collocation::Solution whole_plan_;
  collocation::Solution plan_;
  PlanTracker tracker_;
  std::vector<SolveRecord> solves_;
  double max_dev_ = 0.0, sum_dev2_ = 0.0;
  long n_dev_ = 0;
  int outage_knot_ = -1;
};

/// Empty when mpc.period is a whole number of knot intervals (mpc.horizon /
/// mpc.intervals); else a sentence for the user saying so and what it costs. Under a
/// measured latency the solves then come at most once a knot interval; otherwise each
/// warm start falls between the previous plan's knots, and on the default walk such
/// solves take about three times the iterations (docs/controllers.md, "Real time").
std::string off_grid_period_note(const MpcOptions& mpc);

/// The Ipopt options of the receding horizon's solves besides iterations and tolerance:
/// its time limit, the warm-start settings measured for it, then `mpc.ipopt`.
std::map<std::string, solvers::IpoptOption> mpc_ipopt_options(const MpcOptions& mpc);

/// The interior point's settings of the receding horizon's solves (mpc.solver =
/// interior_point): mpc_ipopt_options()'s time limit, acceptable-iterate rule and start
/// barrier, typed. `mpc.ipopt` is Ipopt's alone (its solves and its rescues).
solvers::InteriorPointOptions mpc_interior_point_options(const MpcOptions& mpc);

/// The receding-horizon controller: re-solves `mpc.horizon` every `mpc.period` from the
/// simulated state, warm started from the shifted previous solution, and tracks it in
/// between; a failed solve hands its period to PD. With `mpc.latency`, a solve's plan
/// takes over only that much later, and the solve starts from the state the optimizer's
/// model predicts for then (delay compensation); with `mpc.deadline`, a solve that runs
/// out of time leaves the previous plan in force. A solve that starts tilted past
/// mpc.full_range_tilt bounds the EDF forces to the whole budget, without
/// ocp.force_margin (docs/disturbances.md, "After a push"). For real-time use, call
/// solvers::retain_freed_memory() once at program start (hrom-walk does): without
/// it MUMPS's per-solve workspace costs about a quarter of each solve in page faults.
class MpcThrust final : public ThrustController {
 public:
  /// The problem of `ocp` with `mpc`'s weights over `mpc.horizon`, for `walk`; PD with
  /// `pd`'s gains serves the cold starts and failed solves, and its gains times
  /// mpc.feedback_scale track the plans. The first solve runs at the first compute().
  MpcThrust(const PlannedWalk& walk, const PdThrustOptions& pd, const ThrustOcpOptions& ocp, const MpcOptions& mpc);
  std::string name() const override { return "mpc"; }
  ThrustCommand compute(const State& x, double t) override;
  /// From from_s on: the solves starting then bound the fan's force to zero at every
  /// knot (ThrustOcp::set_dead_fan), the tracker and the PD fallback allocate over the
  /// three working fans.
  void set_fan_outage(int fan, double from_s) override {
    dead_fan_ = fan;
    dead_from_ = from_s;
    pd_.set_fan_outage(fan, from_s);
    tracker_.set_fan_outage(fan, from_s);
  }

  /// Every solve so far, in time order.
  const std::vector<SolveRecord>& solves() const { return solves_; }
  /// The receding problem the solves run on (its transcription and solver).
  const ThrustOcp& ocp() const { return *ocp_; }
  /// The receding problem, to change how it is solved (ThrustOcp::set_ipopt_reoptimize).
  ThrustOcp& ocp() { return *ocp_; }
  /// The solves so far and the tracking (the summary's optimizer keys).
  OptimizerReport report() const;
  /// Keep every successful solve's plan (for --plan); off by default.
  bool keep_plans = false;
  /// The kept plans (with keep_plans), in time order.
  const std::vector<collocation::Solution>& plans() const { return plans_; }
  /// EDF forces (4 x (N+1)) of a plan's knots.
  Eigen::MatrixXd plan_forces(const collocation::Solution& plan) const { return ocp_->edf_forces(plan.controls); }
  /// Called after each solve (for progress output); may be empty.
  std::function<void(const SolveRecord&)> on_solve;

 private:
  /// Solves from walk state x read at t; returns the time its outcome takes effect.
  double solve_at(const State& x, double t);
  /// The optimizer's state (13) x0 at t carried `duration` s ahead by RK4 on its model
  /// under the wrench in force meanwhile (x: the walk state x0 came from, for PD's).
  ThrustOcpState predict(const ThrustOcpState& x0, const State& x, double t,
                                       double duration) const;
  /// `plan` moved onto a horizon that starts at t_start with state x0.
  solvers::WarmStart shifted_warm_start(const collocation::Solution& plan, double t_start,
                                            const ThrustOcpState& x0) const;
  /// Applies the last solve's outcome once t reaches its time.
  void take_pending(double t);

  /// A solve's outcome waiting for its latency to pass.
  struct Pending {
    /// What happens at `from`.
    enum class Outcome {
      new_plan,  ///< `plan` takes over
      keep,      ///< late: the plan in force goes on
      pd         ///< failed: PD until the next solve
    } outcome = Outcome::pd;
    double from = 0.0;  ///< walk time it takes effect [s]
    collocation::Solution plan;  ///< with Outcome::new_plan
  };

  MpcOptions options_;
  std::unique_ptr<ThrustOcp> ocp_;
  PdThrust pd_;
  PlanTracker tracker_;
  collocation::Solution plan_;
  bool have_plan_ = false;
  bool fallback_ = false;  ///< the last solve failed: PD until the next one
  Pending pending_;
  bool have_pending_ = false;
  double last_wall_s_ = 0.0;  ///< the previous solve's wall time (MpcLatency::measured) [s]
  collocation::Solution late_;  ///< the last iterate of the previous solve, when it was late
  bool have_late_ = false;
  double next_solve_ = 0.0;
  std::vector<SolveRecord> solves_;
  std::vector<collocation::Solution> plans_;
  double max_dev_ = 0.0, sum_dev2_ = 0.0;
  long n_dev_ = 0;
  int dead_fan_ = -1;          ///< set_fan_outage(): the fan and from when [s]
  double dead_from_ = 0.0;
  bool dead_bounded_ = false;  ///< the problem bounds it already
  double full_range_max_N_ = 0.0;  ///< the EDF bound past mpc.full_range_tilt [N]
  bool full_range_ = false;        ///< the problem's EDF bounds are [0, full_range_max_N_] now
};

}  // namespace hrom
