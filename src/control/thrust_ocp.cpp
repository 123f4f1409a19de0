#include "hrom/control/thrust_ocp.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hrom/gait/trot_gait.hpp"

namespace hrom {

namespace {
template <int N>
Eigen::Matrix<double, N, N> cholesky_factor(const Eigen::Matrix<double, N, N>& Q, const char* name) {
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(Q);
  const bool symmetric = (Q - Q.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + Q.cwiseAbs().maxCoeff());
  if (!symmetric || llt.info() != Eigen::Success)
    throw std::invalid_argument(std::string("thrust OCP: ") + name + " must be symmetric positive definite");
  return llt.matrixL();
}
}  // namespace

ThrustRunningCost ThrustRunningCost::from_weights(const Mat3<double>& Q_attitude, const Mat3<double>& Q_rate,
                                                  const Mat4<double>& R_wrench) {
  ThrustRunningCost c;
  c.C_attitude = cholesky_factor<3>(Q_attitude, "Q_attitude");
  c.C_rate = cholesky_factor<3>(Q_rate, "Q_rate");
  c.C_wrench = cholesky_factor<4>(R_wrench, "R_wrench");
  return c;
}

ThrustOcpState ocp_state(const State& x, double sigma) {
  ThrustOcpState b;
  b << pos(x), euler(x), vel(x), omega(x), sigma;
  return b;
}

ThrustOcp::ThrustOcp(const PlannedWalk& walk, const ThrustOcpOptions& options, int intervals, double tf_lo,
                     double tf_hi, bool free_time_scale)
    : walk_(walk), gait_duration_(walk.duration), A_inv_(wrench_to_forces(walk.model.thrusters)) {
  if (intervals < 1) throw std::invalid_argument("ThrustOcp: need at least one interval");
  const TrotGait gait = make_gait(walk.model, walk.gait, walk.x0, walk.duration);
  // The table covers the walk; horizons past its end see the gait go on (it repeats its
  // last cycle), so the model has no jump where the walk ends.
  table_ = std::make_unique<JointTrajectoryTable>(gait, walk.duration);

  ThrustOcpModel f;
  f.model = walk.model;
  f.smoothing = options.smoothing;
  f.legs = table_.get();
  constexpr int nx = ThrustOcpModel::nx, nu = ThrustOcpModel::nu;
  auto base = collocation::make_problem<nx, nu>(f, intervals);
  const double T = walk.duration;
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(nx, -collocation::kInfinity);
  Eigen::VectorXd hi = Eigen::VectorXd::Constant(nx, collocation::kInfinity);
  if (free_time_scale) {
    lo(12) = T / tf_hi;
    hi(12) = T / tf_lo;
  } else {
    lo(12) = hi(12) = 1.0;
  }
  base.set_state_bounds(lo, hi);
  base.set_final_time_bounds(tf_lo, tf_hi);

  const bool min_time = options.objective == OcpObjective::min_time;
  if (min_time) {
    // |pitch| and |roll| bounded at every knot (Phi = (yaw, pitch, roll)).
    lo(4) = -options.max_pitch;
    hi(4) = options.max_pitch;
    lo(5) = -options.max_roll;
    hi(5) = options.max_roll;
    base.set_state_bounds(lo, hi);
  }
  const double w_track = min_time ? options.min_time_tracking_weight : 1.0;
  if (!(w_track > 0.0)) throw std::invalid_argument("ThrustOcp: the tracking weight must be > 0");
  const ThrustRunningCost running = ThrustRunningCost::from_weights(
      w_track * options.Q_attitude, w_track * options.Q_rate, w_track * options.R_wrench);
  ThrustSpeedCost speed{options.speed_weight, walk.gait.velocity, 0.0, 0.0};
  if (options.objective == OcpObjective::time_weighted) speed.time_weight = options.time_weight;
  if (min_time) speed = ThrustSpeedCost{0.0, walk.gait.velocity, 0.0, 1.0};
  EdfForces edf{A_inv_};
  // L depends on the attitude, the body rates and the wrench only.
  const std::vector<int> cost_inputs = {3, 4, 5, 9, 10, 11, 13, 14, 15, 16};
  auto problem = base.with_running_cost(running, collocation::CostQuadrature::knot_sum, cost_inputs)
                     .with_terminal_cost(speed)
                     .with_path_constraint(edf, 4, {13, 14, 15, 16});  // the wrench only
  const double margin = std::min(options.force_margin, 0.25 * walk.model.thrusters.max_force);
  // min_time may use each EDF's whole range; the other objectives keep the thrust budget.
  const double upper =
      (min_time ? walk.model.thrusters.max_force : std::min(walk.model.thrusters.max_force, options.force_budget)) -
      margin;
  problem.path_bounds = {Eigen::VectorXd::Constant(4, margin), Eigen::VectorXd::Constant(4, upper)};
  built_edf_bounds_ = problem.path_bounds;
  // All zero is no rate cost at all (and no Hessian pattern for it).
  if ((options.R_rate.array() != 0.0).any()) problem.control_rate_weight = Mat4<double>(options.R_rate.asDiagonal());
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(free_time_scale ? 1 : 0);
  ThrustProblem full = problem.with_boundary_constraint(GaitTimeBoundary{T}, zero, zero);
  // The speed cost reads p_x of x_N and t_f, the gait-time row sigma of x_0 and t_f.
  full.boundary_inputs = {12, nx, 2 * nx};
  transcription_ = std::make_unique<ThrustTranscription>(full);
  configure(options.hessian, options.max_iterations, options.tolerance, options.ipopt);
  set_solver(options.solver);
  set_threads(options.threads);
}

std::unique_ptr<ThrustOcp> ThrustOcp::whole_walk(const PlannedWalk& walk, const ThrustOcpOptions& options) {
  const double T = walk.duration;
  const bool fixed = options.objective == OcpObjective::tracking;
  const double lo = fixed ? T : options.tf_min_ratio * T, hi = fixed ? T : options.tf_max_ratio * T;
  std::unique_ptr<ThrustOcp> ocp(new ThrustOcp(walk, options, options.intervals, lo, hi, true));
  ocp->set_start_state(0.0, ocp_state(walk.x0));
  return ocp;
}

std::unique_ptr<ThrustOcp> ThrustOcp::receding(const PlannedWalk& walk, const ThrustOcpOptions& options, double horizon,
                                               int intervals) {
  std::unique_ptr<ThrustOcp> ocp(new ThrustOcp(walk, options, intervals, horizon, horizon, false));
  ocp->set_start_state(0.0, ocp_state(walk.x0));
  return ocp;
}

ThrustOcp::~ThrustOcp() = default;

void ThrustOcp::set_start_state(double t0, const ThrustOcpState& x0) {
  transcription_->modify([&](ThrustProblem& p) {
    p.t0 = t0;
    Eigen::VectorXd lo = x0, hi = x0;
    // The time scale keeps its range (free for the whole walk, 1 for the receding horizon).
    lo(12) = p.state.lower(12);
    hi(12) = p.state.upper(12);
    p.initial_state = {lo, hi};
    p.terminal_cost.x_start = x0(0);
  });
}

void ThrustOcp::set_start_control(const Vec4<double>* u0) {
  transcription_->modify([&](ThrustProblem& p) {
    p.initial_control = u0 ? collocation::Bounds::fixed(Eigen::VectorXd(*u0)) : p.control;
  });
}

void ThrustOcp::set_dead_fan(int fan) {
  if (fan < 0 || fan > 3) throw std::invalid_argument("ThrustOcp: a fan is 0 (FR) to 3 (HL)");
  transcription_->modify([&](ThrustProblem& p) {
    p.path_bounds.lower(fan) = 0.0;
    p.path_bounds.upper(fan) = 0.0;
    for (collocation::Bounds& b : p.knot_path_bounds) b.lower(fan) = b.upper(fan) = 0.0;
  });
}

void ThrustOcp::set_edf_force_range(double lo, double hi) {
  if (!(lo >= 0.0) || !(lo <= hi)) throw std::invalid_argument("ThrustOcp: EDF force range must satisfy 0 <= lo <= hi");
  transcription_->modify([&](ThrustProblem& p) {
    // A fan bounded to zero (set_dead_fan, or set_dead_fan_from at that knot) stays so.
    auto set = [&](collocation::Bounds& b) {
      for (int i = 0; i < 4; ++i) {
        const bool dead = b.lower(i) == 0.0 && b.upper(i) == 0.0;
        b.lower(i) = dead ? 0.0 : lo;
        b.upper(i) = dead ? 0.0 : hi;
      }
    };
    set(p.path_bounds);
    for (collocation::Bounds& b : p.knot_path_bounds) set(b);
  });
}

int ThrustOcp::set_dead_fan_from(int fan, double from_s, double t_f) {
  if (fan < 0 || fan > 3) throw std::invalid_argument("ThrustOcp: a fan is 0 (FR) to 3 (HL)");
  const Eigen::VectorXd t = collocation::knot_times(problem(), t_f);
  const int knots = static_cast<int>(t.size());
  // A knot computed as 0.99999999 s is at a fault from 1 s.
  const double eps = 1e-9 * std::max(1.0, std::abs(from_s));
  int first = 0;
  while (first < knots && t(first) < from_s - eps) ++first;
  transcription_->modify([&](ThrustProblem& p) {
    p.knot_path_bounds.assign(static_cast<std::size_t>(knots), p.path_bounds);
    for (int j = first; j < knots; ++j) {
      collocation::Bounds& b = p.knot_path_bounds[static_cast<std::size_t>(j)];
      b.lower(fan) = b.upper(fan) = 0.0;
    }
  });
  return first;
}

void ThrustOcp::set_final_time_range(double tf_lo, double tf_hi) {
  if (!(tf_lo > 0.0) || !(tf_lo <= tf_hi))
    throw std::invalid_argument("ThrustOcp: t_f range must satisfy 0 < lo <= hi");
  const double T = gait_duration_;
  transcription_->modify([&](ThrustProblem& p) {
    if (p.state.lower(12) == p.state.upper(12) && p.num_boundary == 0)
      throw std::invalid_argument("ThrustOcp: the receding horizon's t_f is fixed");
    p.set_final_time_bounds(tf_lo, tf_hi);
    for (collocation::Bounds* b : {&p.state, &p.initial_state, &p.final_state}) {
      b->lower(12) = T / tf_hi;
      b->upper(12) = T / tf_lo;
    }
  });
}

void ThrustOcp::configure(OcpHessian hessian, int max_iterations, double tolerance,
                          const std::map<std::string, solvers::IpoptOption>& extra) {
  if (hessian == OcpHessian::automatic) {
    const ThrustProblem& p = problem();
    hessian = p.tf_lower < p.tf_upper ? OcpHessian::exact : OcpHessian::gauss_newton;
  }
  const int threads = solve_options_.threads;  // set_threads() keeps its count
  solve_options_ = solvers::SolveOptions{};
  solve_options_.threads = threads;
  solve_options_.hessian = hessian == OcpHessian::limited_memory ? solvers::HessianMode::limited_memory
                           : hessian == OcpHessian::gauss_newton ? solvers::HessianMode::gauss_newton
                                                                 : solvers::HessianMode::exact;
  // Also now, for whoever evaluates the transcription before the next solve.
  transcription_->set_hessian_model(solve_options_.hessian);
  solve_options_.max_iterations = max_iterations;
  solve_options_.tolerance = tolerance;
  solve_options_.acceptable_tolerance = 10.0 * tolerance;
  // The exact Hessian makes the KKT matrix indefinite. At MUMPS's default pivot tolerance
  // (1e-6) the time_weighted plan delays so many pivots that its factorizations take 3x
  // as long; smaller tolerances trade that against more iterations, and 1e-7 kept both
  // free-t_f objectives well inside their iteration limit (docs/controllers.md, "MUMPS's
  // pivot tolerance"). An `extra` entry wins.
  if (solve_options_.hessian == solvers::HessianMode::exact) solve_options_.ipopt["mumps_pivtol"] = 1e-7;
  for (const auto& [k, v] : extra) solve_options_.ipopt[k] = v;
}

void ThrustOcp::set_solver(OcpSolver solver) {
  if (solver == OcpSolver::ipopt) interior_point_.reset();
  else if (!interior_point_) interior_point_ = std::make_unique<solvers::InteriorPoint>(interior_point_options_);
}

void ThrustOcp::set_interior_point_options(const solvers::InteriorPointOptions& options) {
  interior_point_options_ = options;
  if (interior_point_) interior_point_->set_options(options);
}

collocation::Solution ThrustOcp::run(solvers::SolveOptions o) {
  o.max_wall_seconds = wall_time_limit_;
  o.max_interval_error = interval_error_limit_;
  o.solver = interior_point_ ? static_cast<solvers::NlpSolver*>(interior_point_.get()) : ipopt_.get();
  collocation::Solution s = collocation::solve(*transcription_, o);
  const solvers::SolveStatus st = s.nlp.status;
  if (!interior_point_ || (st != solvers::SolveStatus::restoration_failed &&
                           st != solvers::SolveStatus::step_computation_error &&
                           st != solvers::SolveStatus::infeasible &&
                           st != solvers::SolveStatus::not_a_minimum))
    return s;
  // What hrom's interior point cannot do, Ipopt solves again from the same start, within
  // what is left of the wall-clock limit: a line search that finds no acceptable step (it
  // has no restoration phase; its local infeasibility test is no substitute for one
  // either), no factorization it can trust (it does not pivot), and a
  // converged point under the exact Hessian whose inertia shows no minimum (MUMPS, with
  // its 2x2 pivots, gives Ipopt the true inertia). The result carries both solves' time
  // and iterations.
  const solvers::NlpResult first = s.nlp;
  if (o.max_wall_seconds > 0.0) {
    o.max_wall_seconds -= first.total_seconds;
    if (o.max_wall_seconds <= 0.0) return s;
  }
  o.solver = nullptr;
  collocation::Solution r = collocation::solve(*transcription_, o);
  r.nlp.iterations += first.iterations;
  r.nlp.total_seconds += first.total_seconds;
  r.nlp.function_seconds += first.function_seconds;
  r.nlp.derivative_seconds += first.derivative_seconds;
  ++ipopt_rescues_;
  return r;
}

collocation::Solution ThrustOcp::solve(const collocation::Guess& guess) {
  transcription_->set_guess(guess);
  solvers::SolveOptions o = solve_options_;
  o.warm_start = {};
  return run(o);
}

collocation::Solution ThrustOcp::solve_from(const Eigen::VectorXd& y) {
  transcription_->set_start(y);
  solvers::SolveOptions o = solve_options_;
  o.warm_start = {};
  return run(o);
}

collocation::Solution ThrustOcp::solve(const solvers::WarmStart& warm) {
  solvers::SolveOptions o = solve_options_;
  o.warm_start = warm;
  transcription_->set_start(warm.x);
  return run(o);
}

}  // namespace hrom
