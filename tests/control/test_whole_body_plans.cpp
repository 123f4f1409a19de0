/// Whole-body plans solved on a short walk (1.2 s, 60 intervals): the free legs cost no
/// more than the scripted ones, the sensitivity of the optimal cost to t_f agrees with
/// re-solves, and min_time held by a joint-speed limit moves with that limit.
#include <catch2/catch.hpp>

#include "hrom/control/whole_body_ocp.hpp"
#include "hrom/io/config.hpp"
#include "hrom/sim/walk.hpp"

using namespace hrom;

namespace {

Config short_walk() {
  Config cfg = load_config(default_config_path());
  cfg.sim.duration = 1.2;  // two trot cycles; the knots 20 ms apart, as in the default plan
  cfg.ocp.intervals = 60;
  cfg.ocp.legs = OcpLegs::free;
  cfg.ocp.objective = OcpObjective::tracking;
  return cfg;
}

/// The tracking plan's continuation, solved once for the tests that read it.
struct TrackingPlan {
  Config cfg = short_walk();
  std::vector<WholeBodyStep> steps;
  std::unique_ptr<WholeBodyOcp> ocp;
  TrackingPlan() { ocp = solve_whole_body_plan(planned_walk(cfg), cfg.ocp, pd_rollout(cfg, cfg.pd), steps); }
};

const TrackingPlan& tracking_plan() {
  static const TrackingPlan plan;
  return plan;
}

/// dL/dy at the solution's primal and constraint multipliers: grad f + J^T lambda (n).
Eigen::VectorXd lagrangian_gradient(WholeBodyTranscription& t, const solvers::NlpResult& r) {
  Eigen::VectorXd g(t.num_variables());
  t.objective_gradient(r.x, g);
  solvers::IndexVec rows, cols;
  t.jacobian_structure(rows, cols);
  Eigen::VectorXd values(t.jacobian_nonzeros());
  t.jacobian_values(r.x, values);
  for (Eigen::Index k = 0; k < values.size(); ++k) g(cols(k)) += r.lambda(rows(k)) * values(k);
  return g;
}

}  // namespace

TEST_CASE("whole-body plan on a short walk: the free legs cost no more than the scripted legs",
          "[control][whole_body][slow]") {
  const TrackingPlan& p = tracking_plan();
  REQUIRE(p.steps.size() == 3);  // scripted legs, legs held, legs released
  for (const WholeBodyStep& s : p.steps) {
    INFO(s.name << ": " << s.solution.status() << " after " << s.solution.iterations() << " iterations");
    REQUIRE(s.solution.success());
  }
  const collocation::Solution &scripted = p.steps[0].solution, &held = p.steps[1].solution,
                              &free = p.steps[2].solution;
  // The held step's point is feasible for the free problem (the same constraints, the
  // hold only in the cost): the free optimum started from it is no dearer than it is
  // under the free cost.
  const double held_free_cost = p.ocp->transcription().objective(held.nlp.x);
  INFO("costs: scripted " << scripted.cost << ", held point under the free cost " << held_free_cost << ", free "
                          << free.cost);
  CHECK(free.cost <= held_free_cost * (1.0 + 1e-9));
  CHECK(free.cost <= scripted.cost);
  // The limits hold at every knot: joints and their rates, the EDF forces.
  const LegLimits& L = p.cfg.model.leg_limits;
  for (int i = 0; i < 4; ++i) {
    CHECK(free.states.row(StateLayout::qd_L + 3 * i).cwiseAbs().maxCoeff() <= L.phi_rate_max + 1e-6);
    CHECK(free.states.row(StateLayout::qd_L + 3 * i + 1).cwiseAbs().maxCoeff() <= L.gamma_rate_max + 1e-6);
    CHECK(free.states.row(StateLayout::qd_L + 3 * i + 2).cwiseAbs().maxCoeff() <= L.length_rate_max + 1e-6);
    CHECK(free.states.row(StateLayout::q_L + 3 * i + 2).minCoeff() >= L.length_min - 1e-6);
    CHECK(free.states.row(StateLayout::q_L + 3 * i + 2).maxCoeff() <= L.length_max + 1e-6);
  }
  const Eigen::MatrixXd forces = WholeBodyOcp::edf_forces(free.controls);
  CHECK(forces.minCoeff() >= -1e-6);
  CHECK(forces.maxCoeff() <= p.cfg.model.thrusters.max_force + 1e-6);
}

TEST_CASE("whole-body plan on a short walk: dJ*/dt_f from the multipliers equals re-solves at t_f +- delta",
          "[control][whole_body][slow]") {
  // With t_f a parameter (its bounds equal), the envelope theorem gives the optimal
  // cost's derivative as the Lagrangian's partial in t_f at the optimum: the
  // multipliers and the exact derivatives predict what two warm re-solves measure.
  const TrackingPlan& p = tracking_plan();
  REQUIRE(p.steps.back().solution.success());
  const collocation::Solution& plan = p.steps.back().solution;
  WholeBodyOcp& ocp = *p.ocp;
  const int tf = ocp.transcription().layout().tf_index();
  const double predicted = lagrangian_gradient(ocp.transcription(), plan.nlp)(tf);
  const double T = plan.final_time, delta = 0.005 * T;
  // Started near the optimum with a small barrier, so that each re-solve stays on the
  // optimum's branch (the free legs' problem has others nearby).
  ocp.configure(OcpHessian::exact, 1000, 1e-8,
                {{"mu_init", 1e-6}, {"bound_push", 1e-8}, {"bound_frac", 1e-8}});
  double J[2];
  for (int k = 0; k < 2; ++k) {
    const double t = T + (k == 0 ? -delta : delta);
    ocp.set_final_time_range(t, t);
    Eigen::VectorXd y = plan.nlp.x;
    y(tf) = t;
    const collocation::Solution s = ocp.solve_from(y);
    INFO("t_f = " << t << ": " << s.status() << " after " << s.iterations() << " iterations");
    REQUIRE(s.success());
    J[k] = s.cost;
  }
  ocp.set_final_time_range(T, T);
  const double measured = (J[1] - J[0]) / (2.0 * delta);
  INFO("dJ*/dt_f: multipliers " << predicted << ", re-solves " << measured << " (J* = " << plan.cost << ")");
  CHECK(std::abs(predicted - measured) <= 0.05 * std::abs(measured) + 1e-3);
}

TEST_CASE("whole-body plan on a short walk: min_time held by the leg-speed limit moves with it",
          "[control][whole_body][slow]") {
  // The free legs' min_time ends where a leg extends at legs.length_rate_max: raising
  // that limit must shorten the walk, lowering it lengthen it, each t_f strictly inside
  // its bounds and the limit named among the active constraints.
  const double limits[3] = {0.8, 1.0, 1.25};  // [m/s]; 1.0 is the default
  double t_f[3];
  for (int k = 0; k < 3; ++k) {
    Config cfg = short_walk();
    cfg.ocp.objective = OcpObjective::min_time;
    cfg.model.leg_limits.length_rate_max = limits[k];
    std::vector<WholeBodyStep> steps;
    const auto ocp = solve_whole_body_plan(planned_walk(cfg), cfg.ocp, pd_rollout(cfg, cfg.pd), steps);
    const collocation::Solution& plan = steps.back().solution;
    const std::string active = whole_body_active_constraints(*ocp, plan);
    INFO("length_rate_max " << limits[k] << " m/s: t_f " << plan.final_time << " s, " << plan.status() << " after "
                            << plan.iterations() << " iterations, active " << active);
    REQUIRE(plan.success());
    const double T = cfg.sim.duration;
    CHECK(plan.final_time > cfg.ocp.free_tf_min_ratio * T + 1e-3);
    CHECK(plan.final_time < cfg.ocp.tf_max_ratio * T - 1e-3);
    CHECK(active.find("length_rate:") != std::string::npos);
    CHECK(active.find("t_f_m") == std::string::npos);
    t_f[k] = plan.final_time;
  }
  INFO("t_f at 0.8, 1.0, 1.25 m/s: " << t_f[0] << ", " << t_f[1] << ", " << t_f[2] << " s");
  CHECK(t_f[0] > t_f[1] * 1.02);
  CHECK(t_f[1] > t_f[2] * 1.02);
}
