/// The scripted plan where the PD walk is a poor start: on the 0.01 m beam at 2 N per
/// EDF the PD walk saturates its fans, the plan from it does not converge, and the
/// continuation on the EDF limit (the plan at the force budget, then the true limit
/// from there) finds one that walks the beam.
#include <catch2/catch.hpp>

#include "hrom/control/optimal_thrust.hpp"
#include "hrom/io/config.hpp"
#include "hrom/io/controllers.hpp"
#include "hrom/sim/walk.hpp"

using namespace hrom;

TEST_CASE("optimal on a 0.01 m beam at 2 N per EDF: the continuation on the EDF limit finds the plan",
          "[control][ocp][continuation]") {
  Config cfg = load_config(default_config_path());
  cfg.model.terrain.width = 0.01;
  cfg.model.thrusters.max_force = 2.0;
  REQUIRE(cfg.model.thrusters.max_force < cfg.ocp.force_budget);
  OptimalThrust opt = make_optimal_thrust(cfg);
  const std::vector<SolveRecord>& solves = opt.solves();
  for (const SolveRecord& s : solves) INFO(s.status << " after " << s.iterations << " iterations");
  // From PD, then at the budget, then at the limit from there. Were the first one to
  // converge, the continuation would be untested here: the test would need a new case.
  REQUIRE(solves.size() == 3);
  CHECK_FALSE(solves[0].success);
  CHECK(solves[1].success);
  CHECK(solves[2].success);
  const Eigen::MatrixXd forces = opt.plan_forces();
  CHECK(forces.maxCoeff() <= cfg.model.thrusters.max_force + 1e-6);
  CHECK(forces.minCoeff() >= -1e-6);
  const WalkResult r = run_walk(cfg, opt);
  INFO("fell " << r.fell << " at " << r.fall_time_s << " s");
  CHECK_FALSE(r.fell);
}
