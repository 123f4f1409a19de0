// mpc.solver: the receding horizon on hrom's interior-point solver walks as it does on
// Ipopt, and keeps one symbolic analysis of its KKT matrix for the whole walk.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>
#include <vector>

#include "hrom/control/optimal_thrust.hpp"
#include "hrom/io/config.hpp"
#include "hrom/io/controllers.hpp"
#include "hrom/sim/walk.hpp"
#include "support/mpc_time_limit.hpp"

using namespace hrom;

namespace {

struct SolverRun {
  WalkResult walk;
  OptimizerReport report;
  std::vector<SolveRecord> solves;
  int analyses = -1;  // the interior point's symbolic analyses; -1 under Ipopt
};

SolverRun run(const std::string& solver) {
  const Config cfg = load_config(default_config_path(), {"sim.duration=0.6", "mpc.solver=" + solver,
                                                         hrom::test::kNoMpcTimeLimit});
  MpcThrust mpc = make_mpc_thrust(cfg);
  SolverRun r;
  r.walk = run_walk(cfg, mpc);
  r.report = mpc.report();
  r.solves = mpc.solves();
  if (const solvers::InteriorPoint* ipm = mpc.ocp().interior_point()) r.analyses = ipm->symbolic_analyses();
  return r;
}

}  // namespace

TEST_CASE("mpc walks the same on the interior-point solver as on Ipopt", "[mpc][interior_point]") {
  const SolverRun ipopt = run("ipopt");
  const SolverRun own = run("interior_point");
  CHECK(ipopt.analyses == -1);
  // The first (cold) solve and every warm one share one KKT pattern.
  CHECK(own.analyses == 1);
  REQUIRE_FALSE(own.walk.fell);
  REQUIRE(own.solves.size() == ipopt.solves.size());
  CHECK(own.report.fallback_count == 0);
  for (const SolveRecord& s : own.solves) CHECK(s.success);
  // Both stop each solve at Ipopt's acceptable level (mpc.tolerance 0.1), so the walks
  // differ in the last digits only.
  CHECK(own.walk.rms_attitude_error_deg == Approx(ipopt.walk.rms_attitude_error_deg).epsilon(1e-3));
  CHECK(own.walk.distance_m == Approx(ipopt.walk.distance_m).epsilon(1e-4));
  CHECK(own.walk.thrust_max_N <= ipopt.walk.thrust_max_N + 0.05);
  CHECK(std::abs(own.report.ipopt_iterations - ipopt.report.ipopt_iterations) <= ipopt.report.ipopt_iterations / 10);
}
