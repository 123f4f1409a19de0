// The simulator as a stepped object: stepping a Walk gives the same rows and metrics as
// run_walk, for a walk that ends at its duration and one that ends at a fall, and a
// WalkSetup filled in code (no config file) walks like the loaded config it copies.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "hrom/control/pd_thrust.hpp"
#include "hrom/io/config.hpp"
#include "hrom/sim/walk.hpp"

using namespace hrom;

namespace {

struct Rows {
  std::vector<double> t;
  std::vector<State> x;
};

void check_same(const Rows& a, const Rows& b) {
  REQUIRE(a.t.size() == b.t.size());
  for (std::size_t i = 0; i < a.t.size(); ++i) {
    CHECK(a.t[i] == b.t[i]);
    CHECK((a.x[i] - b.x[i]).cwiseAbs().maxCoeff() == 0.0);
  }
}

void check_same(const WalkResult& a, const WalkResult& b) {
  CHECK(a.steps == b.steps);
  CHECK(a.duration_s == b.duration_s);
  CHECK(a.distance_m == b.distance_m);
  CHECK(a.rms_attitude_error_deg == b.rms_attitude_error_deg);
  CHECK(a.thrust_total_variation_N == b.thrust_total_variation_N);
  CHECK(a.thrust_rate_p95_Nps == b.thrust_rate_p95_Nps);
  CHECK(a.feet_off_path == b.feet_off_path);
  CHECK(a.fell == b.fell);
  CHECK(a.fall_reason == b.fall_reason);
  CHECK(a.fall_message == b.fall_message);
}

}  // namespace

TEST_CASE("stepping a Walk is running it: the same rows and metrics", "[walk][step]") {
  for (const std::vector<std::string>& overrides :
       {std::vector<std::string>{"sim.duration=0.6"},
        // The feet beside a 5 cm beam: it falls (test_walk_falls.cpp).
        std::vector<std::string>{"terrain.width=0.05", "init.stance=free"}}) {
    const Config cfg = load_config(default_config_path(), overrides);
    INFO(overrides.front());
    PdThrust pd_run(cfg.model, cfg.pd), pd_step(cfg.model, cfg.pd);
    Rows run_rows, step_rows;
    const WalkResult ran = run_walk(cfg, pd_run, [&](const WalkSample& s) {
      run_rows.t.push_back(s.t);
      run_rows.x.push_back(s.x);
    });
    Walk walk(cfg, pd_step, [&](const WalkSample& s) {
      step_rows.t.push_back(s.t);
      step_rows.x.push_back(s.x);
    });
    CHECK_FALSE(walk.done());
    CHECK(walk.time() == 0.0);
    long steps = 0;
    double t_prev = -1.0;
    while (walk.step()) {
      ++steps;
      CHECK(walk.time() > t_prev);
      t_prev = walk.time();
    }
    CHECK(walk.done());
    CHECK_FALSE(walk.step());  // over: nothing more happens
    CHECK(walk.steps() == ran.steps);
    CHECK(steps + 1 == ran.steps);  // the last step returned false
    CHECK((walk.state() - step_rows.x.back()).cwiseAbs().maxCoeff() == 0.0);
    check_same(run_rows, step_rows);
    check_same(ran, walk.result());
    CHECK(ran.fell == (overrides.size() == 2));
  }
}

TEST_CASE("a WalkSetup filled in code walks as the config it copies", "[walk][step]") {
  const Config cfg = load_config(default_config_path(), {"sim.duration=0.4"});
  WalkSetup setup;  // member by member, as a program without a config file would
  setup.model = cfg.model;
  setup.init = cfg.init;
  setup.gait = cfg.gait;
  setup.joints = cfg.joints;
  setup.sim = cfg.sim;
  setup.fall = cfg.fall;
  PdThrust a(cfg.model, cfg.pd), b(cfg.model, cfg.pd);
  check_same(run_walk(cfg, a), run_walk(setup, b));
  // A walk of no steps is over at once, with its one row at t = 0.
  setup.sim.duration = 0.0;
  int rows = 0;
  Walk empty(setup, a, [&](const WalkSample& s) {
    ++rows;
    CHECK(s.t == 0.0);
  });
  CHECK(empty.done());
  CHECK(rows == 1);
  CHECK(empty.result().steps == 0);
}
