// mpc.plan_start: joined plans start at the feedforward wrench the previous plan had at
// the new solve's instant, so the command does not jump at a re-solve; free ones do.
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

#include "hrom/control/optimal_thrust.hpp"
#include "hrom/io/config.hpp"
#include "hrom/io/controllers.hpp"
#include "hrom/sim/walk.hpp"
#include "support/mpc_time_limit.hpp"

using namespace hrom;

namespace {

/// The largest jump of the planned wrench at a re-solve: |u_new(t_k) - u_old(t_k)|.
double largest_jump(const std::string& plan_start) {
  const Config cfg = load_config(default_config_path(),
                                 {"sim.duration=0.1", "mpc.plan_start=" + plan_start, hrom::test::kNoMpcTimeLimit});
  MpcThrust mpc = make_mpc_thrust(cfg);
  mpc.keep_plans = true;
  const WalkResult r = run_walk(cfg, mpc);
  REQUIRE_FALSE(r.fell);
  const auto& plans = mpc.plans();
  REQUIRE(plans.size() == 5);  // a solve every 20 ms, none failed
  double jump = 0.0;
  for (std::size_t k = 1; k < plans.size(); ++k) {
    const double t = plans[k].times(0);
    jump = std::max(jump, (plans[k].control(t) - plans[k - 1].control(t)).cwiseAbs().maxCoeff());
  }
  return jump;
}

}  // namespace

TEST_CASE("joined receding-horizon plans meet without a jump in the wrench, free ones do not", "[mpc]") {
  const double joined = largest_jump("joined"), free = largest_jump("free");
  INFO("largest jump at a re-solve: joined " << joined << ", free " << free << " (N, N m)");
  CHECK(joined < 1e-9);
  CHECK(free > 1e-2);
}
