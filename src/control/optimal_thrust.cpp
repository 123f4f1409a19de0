#include "hrom/control/optimal_thrust.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include "hrom/control/prediction.hpp"
#include "hrom/core/rotations.hpp"

namespace hrom {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

double rotation_angle(const Mat3<double>& A, const Mat3<double>& B) {
  const double c = std::clamp(0.5 * ((A.transpose() * B).trace() - 1.0), -1.0, 1.0);
  return std::acos(c);
}

SolveRecord record_of(const collocation::Solution& s, double t) {
  SolveRecord r;
  r.t = r.read_t = t;
  r.status = s.status();
  r.iterations = s.iterations();
  r.wall_ms = 1e3 * s.nlp.total_seconds;
  r.function_ms = 1e3 * s.nlp.function_seconds;
  r.derivative_ms = 1e3 * s.nlp.derivative_seconds;
  r.cost = s.cost;
  r.success = s.success();
  return r;
}

void add_deviation(double dev, double& max_dev, double& sum2, long& n) {
  max_dev = std::max(max_dev, dev);
  sum2 += dev * dev;
  ++n;
}

}  // namespace

PlanTracker::PlanTracker(const Model& model, const PdThrustOptions& feedback, double force_budget)
    : thrusters_(model.thrusters), feedback_(feedback), lead_s_(model.thrusters.time_constant) {
  thrusters_.max_force = std::min(thrusters_.max_force, force_budget);
}

double PlanTracker::deviation(const collocation::Solution& plan, const State& x, double t) {
  const Eigen::VectorXd xp = plan.state(t);
  return rotation_angle(rotation_zyx<double>(Vec3<double>(xp.segment<3>(3))), rotation_zyx<double>(euler(x)));
}

Vec4<double> PlanTracker::wanted_wrench(const collocation::Solution& plan, const Vec3<double>& euler_ypr,
                                        const Vec3<double>& omega_B, double t, bool lead) const {
  const Eigen::VectorXd xp = plan.state(t);
  Eigen::VectorXd up = plan.control(t);
  if (lead && lead_s_ > 0.0) {
    // Fans that lag by tau follow a command u + tau u_dot to u exactly (first order,
    // within the rate limit): the plan's wrench is what the fans should give, so the
    // feedforward leads it (docs/controllers.md, "Fans that lag"). u is linear between
    // knots: its rate is that of the interval ahead.
    constexpr double kAhead = 1e-6;  // [s]
    up += lead_s_ / kAhead * (plan.control(t + kAhead) - up);
  }
  const Mat3<double> R_plan = rotation_zyx<double>(Vec3<double>(xp.segment<3>(3)));
  const Vec3<double> e = attitude_error(R_plan, rotation_zyx<double>(euler_ypr));
  const Vec3<double> de = omega_B - Vec3<double>(xp.segment<3>(9));
  const Vec3<double> m = -feedback_.kp.cwiseProduct(e) - feedback_.kd.cwiseProduct(de);
  return Vec4<double>(up(0), up(1) + m(0), up(2) + m(1), up(3) + m(2));
}

ThrustCommand PlanTracker::command(const collocation::Solution& plan, const State& x, double t) {
  ThrustCommand c;
  c.wanted = wanted_wrench(plan, euler(x), omega(x), t);
  const Allocation a = allocate_thrust(thrusters_, c.wanted, dead_fan_ >= 0 && t >= dead_from_ ? dead_fan_ : -1);
  c.forces_N = a.forces_N;
  c.saturated = a.saturated;
  return c;
}

void solve_time_stats(const std::vector<SolveRecord>& solves, OptimizerReport& r) {
  r.solve_ms_median = r.solve_ms_p95 = r.solve_ms_p99 = r.solve_ms_max = 0.0;
  if (solves.empty()) return;
  std::vector<double> ms;
  for (const SolveRecord& s : solves) ms.push_back(s.wall_ms + s.predict_ms);
  std::sort(ms.begin(), ms.end());
  const std::size_t n = ms.size();
  // The nearest-rank percentile: the smallest time at least p of the solves take at most.
  auto rank = [&](double p) { return ms[std::min(n - 1, static_cast<std::size_t>(std::ceil(p * static_cast<double>(n))) - 1)]; };
  r.solve_ms_median = n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
  r.solve_ms_p95 = rank(0.95);
  r.solve_ms_p99 = rank(0.99);
  r.solve_ms_max = ms.back();
}

// ---- offline ----

namespace {
/// The EDF bound the tracker allocates within: min_time plans use each EDF's whole range.
double tracking_budget(const Model& model, const ThrustOcpOptions& o) {
  return o.objective == OcpObjective::min_time ? model.thrusters.max_force : o.force_budget;
}
}  // namespace

void solve_scripted_from_pd(ThrustOcp& ocp, const PlannedWalk& walk, const ThrustOcpOptions& options,
                            const BodyTrajectory& first_guess, std::vector<collocation::Solution>& solves) {
  const auto guess_for = [&](const ThrustOcp& o) {
    return collocation::resample_guess(o.problem(), first_guess.times, first_guess.states, first_guess.wrenches,
                                       walk.duration);
  };
  solves.push_back(ocp.solve(guess_for(ocp)));
  if (solves.back().success() || !(walk.model.thrusters.max_force < options.force_budget)) return;
  PlannedWalk relaxed_walk = walk;
  relaxed_walk.model.thrusters.max_force = options.force_budget;
  const std::unique_ptr<ThrustOcp> relaxed = ThrustOcp::whole_walk(relaxed_walk, options);
  solves.push_back(relaxed->solve(guess_for(*relaxed)));
  if (!solves.back().success()) return;
  solves.push_back(ocp.solve_from(solves.back().nlp.x));
}

namespace {
/// The plan's options for a known dead fan: Ipopt without second-order corrections
/// unless ocp.ipopt sets max_soc. With the dead fan's rows fixed at zero over a stretch
/// of the walk, the corrected and the plain steps alternate between two iterates at a
/// barrier of 0.1 and the plan stalls (FR or HL dead from 1.0 s: 300 iterations without
/// converging; 136 without corrections; docs/disturbances.md, "Fan faults").
ThrustOcpOptions outage_options(ThrustOcpOptions o, const FanOutage& outage) {
  if (outage.on() && !o.ipopt.count("max_soc")) o.ipopt["max_soc"] = 0;
  return o;
}
}  // namespace

OptimalThrust::OptimalThrust(const PlannedWalk& walk, const PdThrustOptions& feedback,
                             const ThrustOcpOptions& options_in, const BodyTrajectory& first_guess,
                             const FanOutage& outage)
    : options_(outage_options(options_in, outage)),
      ocp_(options_in.legs == OcpLegs::scripted ? ThrustOcp::whole_walk(walk, options_) : nullptr),
      tracker_(walk.model, feedback, tracking_budget(walk.model, options_in)) {
  const ThrustOcpOptions& options = options_;
  if (outage.on()) tracker_.set_fan_outage(outage.fan, outage.from_s);
  if (options.legs == OcpLegs::free) {
    solve_whole_body(walk, first_guess);
    return;
  }
  // A solve ends the constructor with PlanNotConverged unless it converged; `what` names it.
  const auto record = [this](const collocation::Solution& s, const std::string& what) {
    solves_.push_back(record_of(s, 0.0));
    if (!s.success())
      throw PlanNotConverged(what + " did not converge: Ipopt returned " + s.status() + " after " +
                                 std::to_string(s.iterations()) + " iterations",
                             solves_report(s));
  };
  // The first solve of a plan from the PD walk, by continuation on the EDF limit where
  // needed (solve_scripted_from_pd); the solves before the last are recorded here.
  const auto from_pd = [&](ThrustOcp& ocp, const ThrustOcpOptions& o) {
    return [&, target = &ocp, o]() {
      std::vector<collocation::Solution> solves;
      solve_scripted_from_pd(*target, walk, o, first_guess, solves);
      for (std::size_t k = 0; k + 1 < solves.size(); ++k) solves_.push_back(record_of(solves[k], 0.0));
      return solves.back();
    };
  };
  // A solve of `ocp` by `first` from a start at t_f = tf_start [s], the outage placed at
  // tf_start; under a free t_f, solved again from its result while that result's t_f
  // moves the outage's first knot (a fixed wall time on knots that scale with t_f).
  // Each solve is recorded under `what`.
  const auto placed = [&](ThrustOcp& ocp, double tf_start, const std::function<collocation::Solution()>& first,
                          const std::string& what) {
    if (!outage.on()) {
      collocation::Solution s = first();
      record(s, what);
      return s;
    }
    int knot = ocp.set_dead_fan_from(outage.fan, outage.from_s, tf_start);
    collocation::Solution s = first();
    for (int k = 1;; ++k) {
      record(s, what);
      const int at_tf = ocp.set_dead_fan_from(outage.fan, outage.from_s, s.final_time);
      if (at_tf == knot) break;
      if (k == kOutagePlacements)
        throw PlanNotConverged(what + ": the dead fan's first knot still moved with t_f after " +
                                   std::to_string(k) + " solves (knot " + std::to_string(knot) + " then " +
                                   std::to_string(at_tf) + ")",
                               solves_report(s));
      knot = at_tf;
      s = ocp.solve_from(s.nlp.x);
    }
    outage_knot_ = knot;
    return s;
  };
  if (options.objective == OcpObjective::min_time) {
    // From the PD guess min_time ends Restoration_Failed: its optimum's wrenches are far
    // from PD's. The tracking plan at t_f = walk.duration is feasible for it (the force
    // budget lies within the EDF range, the attitude well within its bounds) and close to
    // it, so min_time starts there (docs/controllers.md, "Objectives").
    ThrustOcpOptions tracking = options;
    tracking.objective = OcpObjective::tracking;
    const std::unique_ptr<ThrustOcp> start_ocp = ThrustOcp::whole_walk(walk, tracking);
    const collocation::Solution start =
        placed(*start_ocp, walk.duration, from_pd(*start_ocp, tracking),
               "the optimal controller's starting plan (ocp.objective tracking, for min_time)");
    // One solve converges from there only to a bound on t_f near walk.duration; a lower
    // one is reached in steps of at most ocp.min_time_step, each started from the last
    // (docs/controllers.md, "What stops min_time").
    const int steps = min_time_steps(options);
    Eigen::VectorXd x = start.nlp.x;
    double tf_from = start.final_time;
    for (int k = 1; k <= steps; ++k) {
      const double lo = 1.0 - (1.0 - options.tf_min_ratio) * k / steps;
      ocp_->set_final_time_range(lo * walk.duration, options.tf_max_ratio * walk.duration);
      plan_ = placed(*ocp_, tf_from, [&] { return ocp_->solve_from(x); },
                     steps == 1 ? std::string("the optimal controller's plan")
                                : "the optimal controller's plan, min_time's step " + std::to_string(k) + " of " +
                                      std::to_string(steps) + " (t_f >= " + std::to_string(lo * walk.duration) +
                                      " s),");
      x = plan_.nlp.x;
      tf_from = plan_.final_time;
    }
  } else {
    plan_ = placed(*ocp_, walk.duration, from_pd(*ocp_, options),
                   "the optimal controller's plan");
  }
}

void OptimalThrust::solve_whole_body(const PlannedWalk& walk, const BodyTrajectory& first_guess) {
  std::vector<WholeBodyStep> steps;
  try {
    whole_body_ = solve_whole_body_plan(walk, options_, first_guess, steps);
  } catch (const PlanNotConverged& e) {
    for (const WholeBodyStep& k : steps) solves_.push_back(record_of(k.solution, 0.0));
    OptimizerReport r = e.report;
    solve_time_stats(solves_, r);
    throw PlanNotConverged(e.what(), r);
  }
  for (const WholeBodyStep& k : steps) solves_.push_back(record_of(k.solution, 0.0));
  whole_plan_ = steps.back().solution;
  // The tracker's plan: the whole-body plan's body (ocp_state's layout, sigma = T / t_f)
  // and the wrench of its EDF forces.
  plan_ = whole_plan_;
  const Eigen::Index K = whole_plan_.states.cols();
  const double sigma = walk.duration / whole_plan_.final_time;
  const Mat4<double> A = walk.model.thrusters.allocation_matrix();
  plan_.states.resize(13, K);
  plan_.state_derivatives.resize(13, K);
  plan_.controls = A * WholeBodyOcp::edf_forces(whole_plan_.controls);
  for (Eigen::Index j = 0; j < K; ++j) {
    const auto x = whole_plan_.states.col(j);
    const auto xd = whole_plan_.state_derivatives.col(j);
    plan_.states.col(j) << x.segment<6>(0), x.segment<6>(StateLayout::v_W), sigma;
    plan_.state_derivatives.col(j) << xd.segment<6>(0), xd.segment<6>(StateLayout::v_W), 0.0;
  }
  plan_.defect_multipliers.resize(0, 0);
}

bool OptimalThrust::joint_references(double t, JointVec<double>& q, JointVec<double>& q_dot,
                                     JointVec<double>& q_ddot) const {
  if (!whole_body_) return false;
  const Eigen::VectorXd x = whole_plan_.state(t), u = whole_plan_.control(t);
  q = x.segment<12>(StateLayout::q_L);
  q_dot = x.segment<12>(StateLayout::qd_L);
  q_ddot = u.head<12>();
  return true;
}

int min_time_steps(const ThrustOcpOptions& o) {
  if (o.tf_min_ratio >= 1.0) return 1;
  // The tolerance keeps a whole number of steps (0.5 / 0.1) from rounding up to one more.
  return std::max(1, static_cast<int>(std::ceil((1.0 - o.tf_min_ratio) / o.min_time_step - 1e-9)));
}

OptimizerReport OptimalThrust::solves_report(const collocation::Solution& last) const {
  OptimizerReport r;
  r.solve_status = last.status();
  for (const SolveRecord& s : solves_) r.solve_iterations += s.iterations;
  r.t_f = last.final_time;
  r.objective = to_string(options_.objective);
  solve_time_stats(solves_, r);
  r.solve_count = static_cast<long>(solves_.size());
  return r;
}

std::string active_constraints(const ThrustOcp& ocp, const collocation::Solution& plan) {
  const ThrustProblem& p = ocp.problem();
  const Eigen::MatrixXd forces = ocp.edf_forces(plan.controls);
  // Within these of a bound counts as on it (Ipopt relaxes bounds by about 1e-8).
  constexpr double kForceTol = 1e-3, kAngleTol = 1e-5, kTimeTol = 1e-4;  // [N], [rad], [s]
  long f_lo = 0, f_hi = 0, roll = 0, pitch = 0;
  for (Eigen::Index j = 0; j < forces.cols(); ++j) {
    bool lo = false, hi = false;
    const collocation::Bounds& b = p.path_bounds_at(static_cast<int>(j));
    for (int i = 0; i < 4; ++i) {
      if (b.lower(i) == b.upper(i)) continue;  // a dead fan's: no choice of the plan's
      lo = lo || forces(i, j) <= b.lower(i) + kForceTol;
      hi = hi || forces(i, j) >= b.upper(i) - kForceTol;
    }
    f_lo += lo;
    f_hi += hi;
    const double pitch_j = plan.states(4, j), roll_j = plan.states(5, j);
    if (std::isfinite(p.state.upper(4)) && std::abs(pitch_j) >= p.state.upper(4) - kAngleTol) ++pitch;
    if (std::isfinite(p.state.upper(5)) && std::abs(roll_j) >= p.state.upper(5) - kAngleTol) ++roll;
  }
  std::string out;
  auto add = [&](const char* name, long knots) {
    if (knots == 0) return;
    if (!out.empty()) out += ',';
    out += std::string(name) + ':' + std::to_string(knots);
  };
  add("edf_force_min", f_lo);
  add("edf_force_max", f_hi);
  add("roll", roll);
  add("pitch", pitch);
  if (p.tf_lower < p.tf_upper) {
    if (plan.final_time <= p.tf_lower + kTimeTol) out += out.empty() ? "t_f_min" : ",t_f_min";
    if (plan.final_time >= p.tf_upper - kTimeTol) out += out.empty() ? "t_f_max" : ",t_f_max";
  }
  return out.empty() ? "none" : out;
}

ThrustCommand OptimalThrust::compute(const State& x, double t) {
  add_deviation(PlanTracker::deviation(plan_, x, t), max_dev_, sum_dev2_, n_dev_);
  return tracker_.command(plan_, x, t);
}

OptimizerReport OptimalThrust::report() const {
  OptimizerReport r = solves_report(plan_);
  r.plan_distance_m = plan_.states(0, plan_.states.cols() - 1) - plan_.states(0, 0);
  r.active_constraints =
      whole_body_ ? whole_body_active_constraints(*whole_body_, whole_plan_) : active_constraints(*ocp_, plan_);
  r.plan_tracking_error_deg = max_dev_ * kRadToDeg;
  r.plan_tracking_rms_deg = n_dev_ ? std::sqrt(sum_dev2_ / n_dev_) * kRadToDeg : 0.0;
  return r;
}

// ---- receding horizon ----

std::string off_grid_period_note(const MpcOptions& mpc) {
  const double h = mpc.horizon / mpc.intervals;  // [s]
  const double knots = mpc.period / h;
  if (std::abs(knots - std::round(knots)) < 1e-9 * std::max(1.0, knots) && std::round(knots) >= 1.0) return {};
  std::ostringstream os;
  os << "mpc.period " << mpc.period << " s is not a whole number of knot intervals (mpc.horizon / mpc.intervals = "
     << h << " s): ";
  if (mpc.latency == MpcLatency::measured)
    os << "under mpc.latency=measured each plan takes over a whole number of knot intervals after its state was "
          "read, so the solves come at most every "
       << h << " s";
  else
    os << "each solve's warm start falls between the previous plan's knots, which takes about three times the "
          "iterations";
  os << "; mpc.intervals or mpc.horizon making the knot interval divide the period keeps a solve every period "
        "with exact warm starts (docs/controllers.md, \"Real time\")";
  return os.str();
}

std::map<std::string, solvers::IpoptOption> mpc_ipopt_options(const MpcOptions& mpc) {
  // For warm solves of one structure (docs/controllers.md, "mpc: the receding horizon"):
  // - keep the constraints' regularization on from the start: the time scale is fixed in
  //   the receding horizon, so its defect rows are empty and each solve's first KKT
  //   factorization would fail as singular before Ipopt turned it on; the iterates are
  //   the same;
  // - no iterative refinement unless the residual asks for it: the iterates stay the
  //   same, one back-solve less per step;
  // - stop at the first acceptable iterate (Ipopt waits for 15 in a row by default, more
  //   than a warm solve takes);
  // - start the EDF-force slacks and the barrier a little inside (a shifted solution
  //   sits on its active bounds, and from Ipopt's 1e-9 inside the first steps are cut to
  //   a few percent);
  // - give MUMPS the workspace it otherwise grows to by refactorizing.
  solvers::IpoptOptions options = {{"max_cpu_time", mpc.max_solve_time},
                                       {"perturb_always_cd", std::string("yes")},
                                       {"min_refinement_steps", 0},
                                       {"acceptable_iter", 1},
                                       {"warm_start_slack_bound_push", 1e-3},
                                       {"warm_start_slack_bound_frac", 1e-3},
                                       {"mu_init", 1e-4},
                                       {"mumps_mem_percent", 100}};
  for (const auto& [name, value] : mpc.ipopt) options[name] = value;  // the config's `mpc.ipopt`
  return options;
}

solvers::InteriorPointOptions mpc_interior_point_options(const MpcOptions& mpc) {
  // What mpc_ipopt_options() asks of Ipopt, where the interior point has the same
  // setting: the time limit, the first acceptable iterate, and the barrier and the
  // slacks started a little inside (its warm_slack_bound_push is 1e-3 already).
  solvers::InteriorPointOptions o;
  o.max_seconds = mpc.max_solve_time;
  o.acceptable_iterations = 1;
  o.mu_init = o.mu_init_warm = 1e-4;
  return o;
}

namespace {
/// PD's attitude gains times `scale`, for the tracking feedback of the receding horizon.
PdThrustOptions scaled_feedback(PdThrustOptions pd, double scale) {
  pd.kp *= scale;
  pd.kd *= scale;
  return pd;
}
}  // namespace

MpcThrust::MpcThrust(const PlannedWalk& walk, const PdThrustOptions& pd, const ThrustOcpOptions& ocp,
                     const MpcOptions& mpc)
    : options_(mpc),
      ocp_(ThrustOcp::receding(walk, receding_problem_options(ocp, mpc), mpc.horizon, mpc.intervals)),
      pd_(walk.model, pd),
      tracker_(walk.model, scaled_feedback(pd, mpc.feedback_scale), ocp.force_budget),
      full_range_max_N_(std::min(walk.model.thrusters.max_force, ocp.force_budget)) {
  ocp_->configure(mpc.hessian, mpc.max_iterations, mpc.tolerance, mpc_ipopt_options(mpc));
  ocp_->set_interior_point_options(mpc_interior_point_options(mpc));
  ocp_->set_solver(mpc.solver);
  ocp_->set_interval_error_limit(0.0);  // solves against a deadline, and nothing reads the measure
  ocp_->set_threads(mpc.threads);
}

ThrustOcpState MpcThrust::predict(const ThrustOcpState& x0, const State& x, double t,
                                                double duration) const {
  // The optimizer's own model (smooth ground, the gait's joint table) under the wrench in
  // force meanwhile: the current plan's with the tracker's feedback (without it the
  // prediction misses the feedback's torque), or PD's wish held when there is none.
  // Lagging fans are taken to deliver the plan's wrench: that is what the tracker's lead
  // is for.
  const ThrustOcpModel& f = ocp_->problem().dynamics;
  const bool planned = have_plan_ && !fallback_;
  const Vec4<double> u_pd = planned ? Vec4<double>::Zero() : pd_.wanted_wrench(x);
  using X = ThrustOcpState;
  auto wrench = [&](double tau, const X& xs) -> Vec4<double> {
    if (!planned) return u_pd;
    return tracker_.wanted_wrench(plan_, Vec3<double>(xs.segment<3>(3)), Vec3<double>(xs.segment<3>(9)), tau,
                                  /*lead=*/false);
  };
  // The step resolves the model's fastest mode at the start, and a foot's touchdown on
  // the way (prediction.hpp).
  const double step = stable_rk4_step(f, x0, wrench(t, x0), t, kMaxPredictionStep);
  const long n = std::max(1L, static_cast<long>(std::ceil(duration / step - 1e-9)));
  return collocation::simulate(f, x0, wrench, t, duration, n);
}

solvers::WarmStart MpcThrust::shifted_warm_start(const collocation::Solution& from, double t_start,
                                                    const ThrustOcpState& x0) const {
  const collocation::Layout& L = ocp_->transcription().layout();
  const int N = L.N;
  const double h = options_.horizon / N;
  const double q0 = (t_start - from.times(0)) / h;  // the new first knot in old knots
  const long shift = std::lround(q0);
  // On the old grid (a period of whole intervals, a constant latency): every value is an
  // old knot's, repeating the last one at the end. Off it: the primal values are the old
  // plan's interpolated, the multipliers the nearest old knot's.
  const bool aligned = std::abs(static_cast<double>(shift) * h - (t_start - from.times(0))) < 1e-9;
  const solvers::WarmStart old = from.warm_start();
  solvers::WarmStart w = old;
  auto knot = [&](long j) { return static_cast<int>(std::clamp<long>(j + shift, 0, N)); };
  for (int j = 0; j <= N; ++j) {
    for (auto* v : {&w.z_lower, &w.z_upper}) {
      const Eigen::VectorXd& src = v == &w.z_lower ? old.z_lower : old.z_upper;
      v->segment(L.state_index(j), L.nx) = src.segment(L.state_index(knot(j)), L.nx);
      v->segment(L.control_index(j), L.nu) = src.segment(L.control_index(knot(j)), L.nu);
    }
    if (aligned) {
      w.x.segment(L.state_index(j), L.nx) = old.x.segment(L.state_index(knot(j)), L.nx);
      w.x.segment(L.control_index(j), L.nu) = old.x.segment(L.control_index(knot(j)), L.nu);
    } else {
      const double tau = t_start + j * h;
      w.x.segment(L.state_index(j), L.nx) = from.state(tau);
      w.x.segment(L.control_index(j), L.nu) = from.control(tau);
    }
  }
  for (int j = 0; j < N; ++j)
    w.lambda.segment(L.defect_row(j), L.nx) =
        old.lambda.segment(L.defect_row(static_cast<int>(std::clamp<long>(j + shift, 0, N - 1))), L.nx);
  for (int j = 0; j <= N; ++j) w.lambda.segment(L.path_row(j), L.ng) = old.lambda.segment(L.path_row(knot(j)), L.ng);
  w.x.segment(L.state_index(0), L.nx) = x0;
  // Knots past the old horizon's end have no state of their own: the one before carried
  // over the interval under its wrench held. The old last state repeated put the warm
  // start's largest defect in its last interval, and the EDF-force bounds there cut the
  // first steps short: carried, the shipped walks took 6-8 % fewer iterations
  // (docs/controllers.md, "mpc: the receding horizon"); RK4 at a stable step did no
  // better than four implicit steps, for 20 times their cost.
  constexpr int kCarrySteps = 4;
  const ThrustOcpModel& f = ocp_->problem().dynamics;
  for (int j = 1; j <= N; ++j) {
    const double tau = t_start + j * h;
    if (tau <= from.times(N) + 1e-9 * h) continue;
    const ThrustOcpState x_before = w.x.segment(L.state_index(j - 1), L.nx);
    const Vec4<double> u_before = w.x.segment(L.control_index(j - 1), L.nu);
    w.x.segment(L.state_index(j), L.nx) = linearly_implicit_euler(f, x_before, u_before, tau - h, h, kCarrySteps);
  }
  return w;
}

double MpcThrust::solve_at(const State& x, double t) {
  // The first solve is the robot's before it starts to walk: no latency, no deadline.
  const bool first = solves_.empty();
  // The plan starts where its command will take effect: `ahead` after the state was read.
  // A measured latency is not known before the solve: the previous solve's, rounded up to
  // whole knot intervals, so that the plan's knots stay on the previous plan's grid and
  // its warm start is an exact shift (off the grid the solves took two to three times as
  // long, docs/controllers.md "Real time").
  const collocation::Layout& L = ocp_->transcription().layout();
  const int N = L.N;
  const double h = options_.horizon / N;  // the knot interval [s]
  // The latency of mpc.latency, with `measured` standing for the wall time given [s].
  auto latency_of = [&](double measured_s) {
    return first                                      ? 0.0
           : options_.latency == MpcLatency::fixed    ? options_.latency_s
           : options_.latency == MpcLatency::measured ? measured_s
                                                      : 0.0;
  };
  const double ahead = latency_of(std::ceil(last_wall_s_ / h - 1e-9) * h);
  const double t_start = t + ahead;
  const ThrustOcpState x_now = ocp_state(x);
  ThrustOcpState x0 = x_now;
  double predict_s = 0.0;  // [s]
  if (ahead > 0.0) {
    const auto predict_start = std::chrono::steady_clock::now();
    x0 = predict(x_now, x, t, ahead);
    predict_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - predict_start).count();
  }
  // The deadline bounds the prediction and the solve together (0: none).
  ocp_->set_wall_time_limit(first || options_.deadline <= 0.0 ? 0.0 : std::max(options_.deadline - predict_s, 1e-9));
  ocp_->set_start_state(t_start, x0);
  // A fan known dead from its time on: bounded to zero in this solve and every later one.
  bool bounds_changed = false;
  if (dead_fan_ >= 0 && !dead_bounded_ && t_start >= dead_from_) {
    ocp_->set_dead_fan(dead_fan_);
    dead_bounded_ = bounds_changed = true;
  }
  // Tilted past mpc.full_range_tilt (a push): the force margin, the tracking feedback's
  // headroom, costs the plan the torque it needs to bring the body back within the
  // horizon; within [margin, budget - margin] its solves follow a fall they cannot stop
  // (docs/disturbances.md, "After a push").
  const bool full_range = options_.full_range_tilt > 0.0 &&
                          std::max(std::abs(x0(4)), std::abs(x0(5))) > options_.full_range_tilt;
  if (full_range != full_range_) {
    const collocation::Bounds& built = ocp_->built_edf_bounds();
    if (full_range) ocp_->set_edf_force_range(0.0, full_range_max_N_);
    else ocp_->set_edf_force_range(built.lower(0), built.upper(0));
    full_range_ = full_range;
    bounds_changed = true;
  }
  collocation::Solution s;
  // After a late solve its last iterate is the better start: a run of late solves then
  // goes on converging instead of starting over from the same stale plan each period.
  const collocation::Solution& from = have_late_ ? late_ : plan_;
  if (have_plan_ && !fallback_ && t_start >= from.times(0) && t_start < from.times(N)) {
    // Warm: the previous solution moved to the new knots, primal and dual.
    solvers::WarmStart w = shifted_warm_start(from, t_start, x0);
    // The old plan's wrench uses the fan just bounded: it cannot be the new plan's start.
    if (options_.plan_start == PlanStart::joined && !bounds_changed) {
      // The feedforward in force then is the old plan's wrench at t_start (inside the
      // EDFs' bounds, between two of its knots): the new plan starts from it.
      const Vec4<double> u_then = plan_.control(t_start);
      ocp_->set_start_control(&u_then);
      w.x.segment(L.control_index(0), L.nu) = u_then;
    } else {
      ocp_->set_start_control(nullptr);
    }
    s = ocp_->solve(w);
  } else {
    // Cold: the state held, moving forward at the gait's speed; PD's wrench.
    collocation::Guess g;
    g.final_time = options_.horizon;
    g.states.resize(13, N + 1);
    g.controls.resize(4, N + 1);
    const Vec4<double> u0 = pd_.wanted_wrench(x);
    for (int j = 0; j <= N; ++j) {
      g.states.col(j) = x0;
      g.states(0, j) += x0(6) * j * h;
      g.controls.col(j) = have_plan_ ? plan_.control(t_start + j * h) : Eigen::VectorXd(u0);
    }
    ocp_->set_start_control(nullptr);
    s = ocp_->solve(g);
  }
  SolveRecord rec = record_of(s, t_start);
  rec.read_t = t;
  rec.late = s.nlp.deadline_reached;
  rec.predict_ms = 1e3 * predict_s;
  const double wall_s = predict_s + s.nlp.total_seconds;
  if (options_.latency == MpcLatency::measured) last_wall_s_ = wall_s;
  const double latency = latency_of(wall_s);
  rec.applied_t = t + std::max(latency, ahead);
  solves_.push_back(rec);
  Pending next;
  next.from = rec.applied_t;
  have_late_ = rec.late && have_plan_ && !fallback_;
  if (rec.success) {
    if (keep_plans) plans_.push_back(s);
    next.outcome = Pending::Outcome::new_plan;
    next.plan = std::move(s);
  } else if (rec.late && have_plan_ && !fallback_) {
    next.outcome = Pending::Outcome::keep;  // the previous plan, followed on in time
    late_ = s;
  } else {
    next.outcome = Pending::Outcome::pd;
  }
  pending_ = std::move(next);
  have_pending_ = true;
  if (on_solve) on_solve(rec);
  return rec.applied_t;
}

void MpcThrust::take_pending(double t) {
  if (!have_pending_ || t < pending_.from - 1e-12) return;
  switch (pending_.outcome) {
    case Pending::Outcome::new_plan:
      plan_ = std::move(pending_.plan);
      have_plan_ = true;
      fallback_ = false;
      break;
    case Pending::Outcome::keep: break;
    case Pending::Outcome::pd: fallback_ = true; break;
  }
  have_pending_ = false;
}

ThrustCommand MpcThrust::compute(const State& x, double t) {
  take_pending(t);
  if (t >= next_solve_ - 1e-12) {
    // One solver: the next solve starts a period later, or at the first period boundary
    // after this one's outcome has taken effect.
    const double applied = solve_at(x, t);
    const double periods = std::ceil((applied - t) / options_.period - 1e-9);
    next_solve_ = t + std::max(1.0, periods) * options_.period;
    take_pending(t);  // no latency: at once
  }
  // A plan kept through late solves past its horizon's end has nothing left to follow.
  if (fallback_ || !have_plan_ || t > plan_.times(plan_.times.size() - 1)) {
    return pd_.compute(x, t);
  }
  add_deviation(PlanTracker::deviation(plan_, x, t), max_dev_, sum_dev2_, n_dev_);
  return tracker_.command(plan_, x, t);
}

OptimizerReport MpcThrust::report() const {
  OptimizerReport r;
  r.objective = to_string(OcpObjective::tracking);
  std::map<std::string, int> count;
  for (const SolveRecord& s : solves_) {
    ++count[s.status];
    r.solve_iterations += s.iterations;
  }
  int best = -1;
  for (const auto& [status, n] : count)
    if (n > best) {
      best = n;
      r.solve_status = status;
    }
  r.t_f = options_.horizon;
  solve_time_stats(solves_, r);
  r.solve_count = static_cast<long>(solves_.size());
  r.fallback_count = 0;
  for (const SolveRecord& s : solves_) {
    if (!s.success && !s.late) ++r.fallback_count;
    if (s.late) ++r.deadline_misses;
  }
  r.plan_tracking_error_deg = max_dev_ * kRadToDeg;
  r.plan_tracking_rms_deg = n_dev_ ? std::sqrt(sum_dev2_ / n_dev_) * kRadToDeg : 0.0;
  return r;
}

}  // namespace hrom
