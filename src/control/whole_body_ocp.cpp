// The whole-body plan. Every AD instantiation of its 36 x 16 problem (the Jacobian's
// AD<53>, the Hessian's Dual2<17>, Dual2<10> and the running cost's Dual2<32>) is in
// this one translation unit: the header declares WholeBodyOcp with out-of-line members
// so that no other file compiles them.
#include "hrom/control/whole_body_ocp.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hrom/control/optimal_thrust.hpp"
#include "hrom/core/option_error.hpp"
#include "hrom/gait/trot_gait.hpp"

namespace hrom {

namespace {
constexpr int kNx = whole_body::kNx, kNu = whole_body::kNu;
/// The hold of the continuation's first free-legs step [1/rad^2 per knot], and its rate
/// weight's ratio to it [s^2].
constexpr double kHoldWeight = 1e4, kHoldRateScale = 1e-2;

template <int N>
Eigen::Matrix<double, N, N> cholesky_factor(const Eigen::Matrix<double, N, N>& Q, const char* name) {
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(Q);
  if (llt.info() != Eigen::Success)
    throw std::invalid_argument(std::string("whole-body OCP: ") + name + " must be symmetric positive definite");
  return llt.matrixL();
}

/// Where in its swing leg `leg` is at gait time s: (s - t_begin) / (t_end - t_begin), or
/// -1 in stance.
double swing_phase(const TrotGait& gait, int leg, double s) {
  const GaitSegment& seg = gait.segment(leg, s);
  if (seg.stance) return -1.0;
  const double t = gait.periodic_time(s);
  return (t - seg.t_begin) / std::max(1e-12, seg.t_end - seg.t_begin);
}

/// The running cost for an objective (min_time scales the tracking weights).
WholeBodyRunningCost running_cost_for(const ThrustOcpOptions& o, const Model& model, OcpObjective objective) {
  const double w = objective == OcpObjective::min_time ? o.min_time_tracking_weight : 1.0;
  WholeBodyRunningCost c;
  c.C_attitude = cholesky_factor<3>(w * o.Q_attitude, "Q_attitude");
  c.C_rate = cholesky_factor<3>(w * o.Q_rate, "Q_rate");
  c.C_wrench = cholesky_factor<4>(w * o.R_wrench, "R_wrench");
  c.CA = c.C_wrench.transpose() * model.thrusters.allocation_matrix();
  c.sqrt_acceleration_weight = std::sqrt(w * o.joint_acceleration_weight);
  return c;
}
}  // namespace

WholeBodyOcp::WholeBodyOcp(const PlannedWalk& walk, const ThrustOcpOptions& options) : walk_(walk), options_(options) {
  const int N = options.intervals;
  if (N < 1) throw std::invalid_argument("WholeBodyOcp: need at least one interval");
  const Terrain& terrain = walk.model.terrain;
  if (terrain.type == TerrainType::beam && !(options.edge_margin < 0.5 * terrain.width))
    throw OptionError("ocp.edge_margin", "ocp.edge_margin = " + std::to_string(options.edge_margin) +
                                             " m leaves no room for a stance foot on the beam of terrain.width = " +
                                             std::to_string(terrain.width) + " m (it must be below half the width)");
  const TrotGait gait = make_gait(walk.model, walk.gait, walk.x0, walk.duration);
  table_ = std::make_unique<JointTrajectoryTable>(gait, walk.duration);

  WholeBodyOcpModel f;
  f.model = walk.model;
  f.smoothing = options.smoothing;
  auto base = collocation::make_problem<kNx, kNu>(f, N);
  base.set_final_time(walk.duration);

  // The schedule, and the feet's bounds knot by knot. A stance foot: on the top face
  // (between max_sink below and stance_lift above), inside the edges by edge_margin and
  // sunk less than its distance to the nearer side by as much, its slip within
  // max_slip_speed. A swing foot: above the sink limit, and clear of the
  // face by swing_clearance over the middle half of its swing.
  const double inf = collocation::kInfinity;
  const double half = terrain.type == TerrainType::beam ? 0.5 * terrain.width - options.edge_margin : inf;
  std::vector<collocation::Bounds> feet(static_cast<std::size_t>(N + 1));
  stance_.resize(static_cast<std::size_t>(N + 1));
  const Eigen::VectorXd tau = base.knot_fractions();
  for (int j = 0; j <= N; ++j) {
    collocation::Bounds b = collocation::Bounds::free(whole_body::kPathRows);
    const double s = tau(j) * walk.duration;
    for (int i = 0; i < 4; ++i) {
      const int r = whole_body::kFootRows * i;
      const double phase = swing_phase(gait, i, s);
      const bool stands = phase < 0.0;
      stance_[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)] = stands;
      b.lower(r + 1) = -options.max_sink;
      if (stands) {
        b.lower(r) = -half;
        b.upper(r) = half;
        // The top face nearer than either side (|y| + depth < width/2), else the
        // ground's nearest-face law pushes the foot off sideways: fast steps sink
        // the feet deeper than the foot's distance to the edge of a narrow beam.
        b.upper(r + 4) = half;
        b.upper(r + 5) = half;
        b.upper(r + 1) = options.stance_lift;
        for (int k = 2; k < 4; ++k) {
          b.lower(r + k) = -options.max_slip_speed;
          b.upper(r + k) = options.max_slip_speed;
        }
      } else if (phase >= 0.25 && phase <= 0.75) {
        b.lower(r + 1) = options.swing_clearance;
      }
    }
    feet[static_cast<std::size_t>(j)] = b;
  }

  // Phi, q_L, w_B, q_L_dot, u and t (the hold reads the legs and the time).
  std::vector<int> cost_inputs;
  for (int k = 3; k < whole_body::kNz; ++k)
    if (k < StateLayout::v_W || k >= StateLayout::w_B) cost_inputs.push_back(k);
  std::vector<int> path_inputs;
  for (int k = 1; k < kNx; ++k)
    if (k != 20) path_inputs.push_back(k);  // not p_x (no row reads it) nor v_z
  WholeBodyFeet rows{f};
  auto problem = base.with_running_cost(running_cost_for(options, walk.model, options.objective),
                                        collocation::CostQuadrature::knot_sum, cost_inputs)
                     .with_terminal_cost(ThrustSpeedCost{options.speed_weight, walk.gait.velocity, walk.x0(0), 0.0})
                     .with_path_constraint(rows, whole_body::kPathRows, path_inputs);
  problem.knot_path_bounds = feet;
  problem.boundary_inputs = {kNx, 2 * kNx};  // p_x of x_N, and t_f
  WholeBodyProblem full(std::move(problem));
  full.set_initial_state(walk.x0);
  transcription_ = std::make_unique<WholeBodyTranscription>(full);
  set_objective(options.objective);
  configure(options.hessian, options.free_max_iterations, options.tolerance, options.ipopt);
  transcription_->set_threads(options.threads);
  solve_options_.threads = options.threads;
}

WholeBodyOcp::~WholeBodyOcp() = default;

void WholeBodyOcp::set_objective(OcpObjective objective) {
  options_.objective = objective;
  const bool min_time = objective == OcpObjective::min_time;
  transcription_->modify([&](WholeBodyProblem& p) {
    p.running_cost = running_cost_for(options_, walk_.model, objective);
    if (hold_weight_ > 0.0 || hold_rate_weight_ > 0.0) {
      p.running_cost.hold_table = table_.get();
      p.running_cost.sqrt_hold_weight = std::sqrt(hold_weight_);
      p.running_cost.sqrt_hold_rate_weight = std::sqrt(hold_rate_weight_);
    }
    ThrustSpeedCost speed{options_.speed_weight, walk_.gait.velocity, walk_.x0(0), 0.0};
    if (objective == OcpObjective::time_weighted) speed.time_weight = options_.time_weight;
    if (min_time) speed = ThrustSpeedCost{0.0, walk_.gait.velocity, walk_.x0(0), 1.0};
    p.terminal_cost = speed;
  });
  set_bounds();
}

void WholeBodyOcp::set_hold(double weight, double rate_weight) {
  if (!(weight >= 0.0) || !(rate_weight >= 0.0))
    throw std::invalid_argument("WholeBodyOcp::set_hold: weights must be >= 0");
  hold_weight_ = weight;
  hold_rate_weight_ = rate_weight;
  set_objective(options_.objective);
}

void WholeBodyOcp::set_bounds() {
  const bool min_time = options_.objective == OcpObjective::min_time;
  const LegLimits& L = walk_.model.leg_limits;
  const double inf = collocation::kInfinity;
  transcription_->modify([&](WholeBodyProblem& p) {
    Eigen::VectorXd lo = Eigen::VectorXd::Constant(kNx, -inf), hi = Eigen::VectorXd::Constant(kNx, inf);
    for (int i = 0; i < 4; ++i) {
      const int q = StateLayout::q_L + 3 * i, qd = StateLayout::qd_L + 3 * i;
      lo(q) = -L.phi_max;
      hi(q) = L.phi_max;
      lo(q + 1) = -L.gamma_max;
      hi(q + 1) = L.gamma_max;
      lo(q + 2) = L.length_min;
      hi(q + 2) = L.length_max;
      lo(qd) = -L.phi_rate_max;
      hi(qd) = L.phi_rate_max;
      lo(qd + 1) = -L.gamma_rate_max;
      hi(qd + 1) = L.gamma_rate_max;
      lo(qd + 2) = -L.length_rate_max;
      hi(qd + 2) = L.length_rate_max;
    }
    // The body's height: free legs would otherwise stand the body up on straight legs
    // wherever that lowers the cost.
    lo(StateLayout::p_W + 2) = walk_.x0(StateLayout::p_W + 2) - options_.max_height_change;
    hi(StateLayout::p_W + 2) = walk_.x0(StateLayout::p_W + 2) + options_.max_height_change;
    if (min_time) {
      lo(4) = -options_.max_pitch;
      hi(4) = options_.max_pitch;
      lo(5) = -options_.max_roll;
      hi(5) = options_.max_roll;
    }
    p.set_state_bounds(lo, hi);
    const double max_force = walk_.model.thrusters.max_force;
    const double margin = std::min(options_.force_margin, 0.25 * max_force);
    const double upper = (min_time ? max_force : std::min(max_force, options_.force_budget)) - margin;
    Eigen::VectorXd ulo = Eigen::VectorXd::Constant(kNu, -inf), uhi = Eigen::VectorXd::Constant(kNu, inf);
    ulo.tail<4>().setConstant(margin);
    uhi.tail<4>().setConstant(upper);
    p.set_control_bounds(ulo, uhi);
  });
}

void WholeBodyOcp::set_final_time_range(double tf_lo, double tf_hi) {
  if (!(tf_lo > 0.0) || !(tf_lo <= tf_hi))
    throw std::invalid_argument("WholeBodyOcp: t_f range must satisfy 0 < lo <= hi");
  transcription_->modify([&](WholeBodyProblem& p) { p.set_final_time_bounds(tf_lo, tf_hi); });
}

void WholeBodyOcp::set_min_distance(double distance) {
  transcription_->modify([&](WholeBodyProblem& p) {
    p.final_state.lower(0) = distance < 0.0 ? -collocation::kInfinity : walk_.x0(0) + distance;
  });
}

void WholeBodyOcp::configure(OcpHessian hessian, int max_iterations, double tolerance,
                             const std::map<std::string, solvers::IpoptOption>& extra) {
  const int threads = solve_options_.threads;
  solve_options_ = solvers::SolveOptions{};
  solve_options_.threads = threads;
  solve_options_.hessian = hessian == OcpHessian::limited_memory ? solvers::HessianMode::limited_memory
                           : hessian == OcpHessian::gauss_newton ? solvers::HessianMode::gauss_newton
                                                                 : solvers::HessianMode::exact;
  transcription_->set_hessian_model(solve_options_.hessian);
  solve_options_.ipopt["max_iter"] = max_iterations;
  solve_options_.ipopt["tol"] = tolerance;
  solve_options_.ipopt["acceptable_tol"] = 10.0 * tolerance;
  if (solve_options_.hessian == solvers::HessianMode::exact) solve_options_.ipopt["mumps_pivtol"] = 1e-7;
  for (const auto& [k, v] : extra) solve_options_.ipopt[k] = v;
}

collocation::Solution WholeBodyOcp::solve(const collocation::Guess& guess) {
  transcription_->set_guess(guess);
  solvers::SolveOptions o = solve_options_;
  o.warm_start = {};
  return collocation::solve(*transcription_, o);
}

collocation::Solution WholeBodyOcp::solve_from(const Eigen::VectorXd& y) {
  transcription_->set_start(y);
  solvers::SolveOptions o = solve_options_;
  o.warm_start = {};
  return collocation::solve(*transcription_, o);
}

namespace {
/// The clamped cubic spline through q_j (one joint's values at N + 1 knots h apart) with
/// end slopes qd_0 and qd_N: its rates qd_j and second derivatives qdd_j at the knots. A
/// cubic with a piecewise-linear second derivative is what Hermite-Simpson integrates
/// exactly (q_ddot = u linear between the knots), so the legs' defects vanish on it.
void clamped_spline(const Eigen::VectorXd& q, double h, double qd_0, double qd_N, Eigen::VectorXd& qd,
                    Eigen::VectorXd& qdd) {
  const Eigen::Index n = q.size();
  Eigen::VectorXd a = Eigen::VectorXd::Ones(n), b = Eigen::VectorXd::Constant(n, 4.0), c = Eigen::VectorXd::Ones(n),
                  d(n);
  b(0) = b(n - 1) = 2.0;
  d(0) = 6.0 / h * ((q(1) - q(0)) / h - qd_0);
  d(n - 1) = 6.0 / h * (qd_N - (q(n - 1) - q(n - 2)) / h);
  for (Eigen::Index j = 1; j + 1 < n; ++j) d(j) = 6.0 / (h * h) * (q(j + 1) - 2.0 * q(j) + q(j - 1));
  // Thomas' algorithm (the system is diagonally dominant).
  for (Eigen::Index j = 1; j < n; ++j) {
    const double m = a(j) / b(j - 1);
    b(j) -= m * c(j - 1);
    d(j) -= m * d(j - 1);
  }
  qdd.resize(n);
  qdd(n - 1) = d(n - 1) / b(n - 1);
  for (Eigen::Index j = n - 2; j >= 0; --j) qdd(j) = (d(j) - c(j) * qdd(j + 1)) / b(j);
  qd.resize(n);
  for (Eigen::Index j = 0; j + 1 < n; ++j) qd(j) = (q(j + 1) - q(j)) / h - h * (2.0 * qdd(j) + qdd(j + 1)) / 6.0;
  qd(n - 1) = qd_N;
}
}  // namespace

collocation::Guess WholeBodyOcp::scripted_guess(const collocation::Solution& scripted) const {
  const int N = problem().num_intervals;
  if (scripted.states.rows() != ThrustOcpModel::nx || scripted.states.cols() != N + 1)
    throw std::invalid_argument("WholeBodyOcp::scripted_guess: the scripted plan has " +
                                std::to_string(scripted.states.cols()) + " knots, not " + std::to_string(N + 1));
  const Mat4<double> A_inv = wrench_to_forces(walk_.model.thrusters);
  collocation::Guess g;
  g.states.resize(kNx, N + 1);
  g.controls.resize(kNu, N + 1);
  g.final_time = scripted.final_time;
  Eigen::MatrixXd q(12, N + 1);
  double qd_end[12];
  for (int j = 0; j <= N; ++j) {
    const auto b = scripted.states.col(j);
    const double sigma = b(12), s = sigma * (scripted.times(j) - scripted.times(0));
    std::array<JointVec<double>, 4> c;
    table_->taylor(s, c);
    q.col(j) = j == 0 ? JointVec<double>(legs(walk_.x0)) : c[0];
    if (j == N)
      for (int k = 0; k < 12; ++k) qd_end[k] = sigma * c[1](k);
    g.states.col(j).segment<3>(StateLayout::p_W) = b.segment<3>(0);
    g.states.col(j).segment<3>(StateLayout::euler) = b.segment<3>(3);
    g.states.col(j).segment<3>(StateLayout::v_W) = b.segment<3>(6);
    g.states.col(j).segment<3>(StateLayout::w_B) = b.segment<3>(9);
    g.controls.col(j).tail<4>() = A_inv * Vec4<double>(scripted.controls.col(j));
  }
  // The legs: the spline through the table's joints at the knots (uniform knots).
  const double h = scripted.final_time / N;
  for (int k = 0; k < 12; ++k) {
    Eigen::VectorXd qd, qdd;
    clamped_spline(q.row(k).transpose(), h, walk_.x0(StateLayout::qd_L + k), qd_end[k], qd, qdd);
    g.states.row(StateLayout::q_L + k) = q.row(k);
    g.states.row(StateLayout::qd_L + k) = qd.transpose();
    g.controls.row(k) = qdd.transpose();
  }
  return g;
}

std::string whole_body_active_constraints(const WholeBodyOcp& ocp, const collocation::Solution& plan) {
  const WholeBodyProblem& p = ocp.problem();
  constexpr double kTol = 1e-4;  // within this (relative to the bound's scale) counts as on it
  const auto on = [](double v, double bound) { return std::isfinite(bound) && std::abs(v - bound) <= kTol * std::max(1.0, std::abs(bound)); };
  std::map<std::string, long> count;
  const std::vector<std::string> order = {"edf_force_min", "edf_force_max", "roll",   "pitch",  "height",
                                          "phi_rate",      "gamma_rate",    "length_rate", "phi", "gamma",
                                          "length",        "slip",          "edge",   "clearance", "sink"};
  const int N = p.num_intervals;
  Eigen::VectorXd g(whole_body::kPathRows);
  for (int j = 0; j <= N; ++j) {
    std::map<std::string, bool> hit;
    const collocation::Bounds xb = p.state_bounds_at(j), ub = p.control_bounds_at(j);
    const auto x = plan.states.col(j);
    const auto u = plan.controls.col(j);
    for (int i = 0; i < 4; ++i) {
      const int T = whole_body::kThrust + i;
      hit["edf_force_min"] = hit["edf_force_min"] || on(u(T), ub.lower(T));
      hit["edf_force_max"] = hit["edf_force_max"] || on(u(T), ub.upper(T));
      const char* names[6] = {"phi", "gamma", "length", "phi_rate", "gamma_rate", "length_rate"};
      for (int k = 0; k < 6; ++k) {
        const int e = (k < 3 ? StateLayout::q_L : StateLayout::qd_L) + 3 * i + k % 3;
        hit[names[k]] = hit[names[k]] || on(x(e), xb.lower(e)) || on(x(e), xb.upper(e));
      }
    }
    // A fixed start is no limit of the robot's.
    if (j > 0) {
      hit["pitch"] = on(x(4), xb.lower(4)) || on(x(4), xb.upper(4));
      hit["roll"] = on(x(5), xb.lower(5)) || on(x(5), xb.upper(5));
      const int z = StateLayout::p_W + 2;
      hit["height"] = on(x(z), xb.lower(z)) || on(x(z), xb.upper(z));
    } else {
      for (const char* k : {"phi", "gamma", "length", "phi_rate", "gamma_rate", "length_rate"}) hit[k] = false;
    }
    p.path_constraint(Eigen::Matrix<double, kNx, 1>(x), Eigen::Matrix<double, kNu, 1>(u), g);
    const collocation::Bounds& gb = p.path_bounds_at(j);
    for (int i = 0; i < 4; ++i) {
      const int r = whole_body::kFootRows * i;
      if (ocp.stance(i, j)) {
        hit["edge"] = hit["edge"] || on(g(r), gb.lower(r)) || on(g(r), gb.upper(r)) || on(g(r + 4), gb.upper(r + 4)) ||
                      on(g(r + 5), gb.upper(r + 5));
        hit["slip"] = hit["slip"] || on(g(r + 2), gb.lower(r + 2)) || on(g(r + 2), gb.upper(r + 2)) ||
                      on(g(r + 3), gb.lower(r + 3)) || on(g(r + 3), gb.upper(r + 3));
        hit["sink"] = hit["sink"] || on(g(r + 1), gb.lower(r + 1));
      } else {
        const bool mid = gb.lower(r + 1) > 0.0;
        hit[mid ? "clearance" : "sink"] = hit[mid ? "clearance" : "sink"] || on(g(r + 1), gb.lower(r + 1));
      }
    }
    for (const auto& [k, v] : hit) count[k] += v;
  }
  std::string out;
  for (const std::string& k : order) {
    if (count[k] == 0) continue;
    if (!out.empty()) out += ',';
    out += k + ':' + std::to_string(count[k]);
  }
  if (p.tf_lower < p.tf_upper) {
    constexpr double kTimeTol = 1e-4;  // [s]
    if (plan.final_time <= p.tf_lower + kTimeTol) out += out.empty() ? "t_f_min" : ",t_f_min";
    if (plan.final_time >= p.tf_upper - kTimeTol) out += out.empty() ? "t_f_max" : ",t_f_max";
  }
  return out.empty() ? "none" : out;
}

std::unique_ptr<WholeBodyOcp> solve_whole_body_plan(const PlannedWalk& walk, const ThrustOcpOptions& options,
                                                    const BodyTrajectory& first_guess,
                                                    std::vector<WholeBodyStep>& steps) {
  const auto record = [&steps, &options](const std::string& name, collocation::Solution s) {
    steps.push_back({name, std::move(s)});
    const collocation::Solution& last = steps.back().solution;
    if (last.success()) return;
    OptimizerReport r;
    r.solve_status = last.status();
    for (const WholeBodyStep& k : steps) r.solve_iterations += k.solution.iterations();
    r.t_f = last.final_time;
    r.objective = to_string(options.objective);
    r.solve_count = static_cast<long>(steps.size());
    throw PlanNotConverged("the whole-body plan's step '" + name + "' did not converge: Ipopt returned " +
                               last.status() + " after " + std::to_string(last.iterations()) + " iterations",
                           r);
  };
  const double T = walk.duration;
  // Built first, so that a bad option is refused before any solve.
  auto ocp = std::make_unique<WholeBodyOcp>(walk, options);
  // (1) The legs held to the script: the scripted plan at t_f = T, from the PD walk.
  ThrustOcpOptions scripted = options;
  scripted.objective = OcpObjective::tracking;
  scripted.legs = OcpLegs::scripted;
  const std::unique_ptr<ThrustOcp> start = ThrustOcp::whole_walk(walk, scripted);
  std::vector<collocation::Solution> scripted_solves;
  solve_scripted_from_pd(*start, walk, scripted, first_guess, scripted_solves);
  for (std::size_t k = 0; k + 1 < scripted_solves.size(); ++k)
    steps.push_back({"scripted legs, a start", std::move(scripted_solves[k])});
  record("scripted legs (tracking, t_f = " + std::to_string(T) + " s)", std::move(scripted_solves.back()));
  // (2) The whole-body problem from the scripted plan, the legs held, then released.
  ocp->set_objective(OcpObjective::tracking);
  // automatic: the exact Hessian, with t_f fixed too. Gauss-Newton, which lacks the
  // defects' curvature through the contact, cycles on the held step (measured,
  // docs/whole_body.md).
  const auto hessian_for = [&options](bool /*free_tf*/) {
    return options.hessian == OcpHessian::automatic ? OcpHessian::exact : options.hessian;
  };
  ocp->configure(hessian_for(false), options.free_max_iterations, options.tolerance, options.ipopt);
  const double hold = kHoldWeight;
  ocp->set_hold(hold, hold * kHoldRateScale);
  record("legs held (tracking, t_f = " + std::to_string(T) + " s)", ocp->solve(ocp->scripted_guess(steps.back().solution)));
  ocp->set_hold(0.0, 0.0);
  record("legs released (tracking, t_f = " + std::to_string(T) + " s)", ocp->solve_from(steps.back().solution.nlp.x));
  if (options.objective == OcpObjective::tracking) return ocp;
  const collocation::Solution released = steps.back().solution;
  ocp->set_objective(options.objective);
  ocp->configure(hessian_for(true), options.free_max_iterations, options.tolerance, options.ipopt);
  // Both cover the distance the released plan covers (else the free legs would take
  // shorter steps), t_f freed in one solve down to free_tf_min_ratio: the free legs'
  // min_time is held by the robot's limits above that bound, and one solve from the
  // released plan converges where a bound brought down in steps leaves each step's
  // solve creeping along that bound (docs/whole_body.md).
  ocp->set_min_distance(released.states(0, released.states.cols() - 1) - released.states(0, 0));
  ocp->set_final_time_range(options.free_tf_min_ratio * T, options.tf_max_ratio * T);
  std::ostringstream name;
  name << to_string(options.objective) << ", t_f free (t_f >= " << options.free_tf_min_ratio * T << " s)";
  record(name.str(), ocp->solve_from(released.nlp.x));
  return ocp;
}

}  // namespace hrom
