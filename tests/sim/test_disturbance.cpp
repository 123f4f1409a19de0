// The walk's disturbances (sim/disturbance.hpp): a push changes a free body's momentum
// by its impulse; the random ones repeat with their seed; a fan fault starts at its time;
// a model mismatch changes the controllers' model and nothing simulated; a fan known
// dead is never commanded.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "hrom/control/pd_thrust.hpp"
#include "hrom/io/config.hpp"
#include "hrom/io/controllers.hpp"
#include "hrom/io/output.hpp"
#include "hrom/io/walk_output.hpp"
#include "hrom/sim/walk.hpp"

using namespace hrom;

namespace {

Config config(std::vector<std::string> overrides) { return load_config(default_config_path(), overrides); }

std::vector<WalkSample> walk(const Config& cfg, ThrustController& c) {
  std::vector<WalkSample> rows;
  (void)run_walk(cfg, c, [&](const WalkSample& s) { rows.push_back(s); });
  return rows;
}

/// A body in free flight (no ground, no gravity, no thrust) pushed by `push` (its
/// `--set` values), dt [s]: its linear momentum m v and angular momentum R I w, world
/// axes, at the end minus at the start.
void free_flight_momenta(const std::vector<std::string>& push, double dt, Vec3<double>& dP, Vec3<double>& dL) {
  std::vector<std::string> o = {"terrain.type=none", "body.gravity=0", "sim.duration=0.3",
                                "sim.dt=" + format_double(dt), "sim.control_rate=1000", "sim.output_rate=1000", "ground.stiffness=100",
                                "fall.max_rise=10"};
  o.insert(o.end(), push.begin(), push.end());
  const Config cfg = config(o);
  NoThrust none;
  Walk w(cfg, none);
  const State x0 = w.state();
  w.run();
  REQUIRE_FALSE(w.result().fell);
  const State& x1 = w.state();
  const auto L = [&](const State& x) {
    const Mat3<double> R = rotation_zyx<double>(Vec3<double>(euler(x)));
    return Vec3<double>(R * (cfg.model.inertia_B() * omega(x)));
  };
  dP = cfg.model.mass * (vel(x1) - vel(x0));
  dL = L(x1) - L(x0);
}

/// The CSV text of a 0.4 s PD walk of cfg with its disturbance columns.
std::string csv_of(const Config& cfg) {
  PdThrust pd(cfg.model, cfg.pd);
  const CsvFormatter fmt;
  std::string text = fmt.header(walk_csv_columns(cfg.disturbance)) + "\n", line;
  std::vector<double> v;
  (void)run_walk(cfg, pd, [&](const WalkSample& s) {
    walk_csv_values(s, cfg.disturbance, v);
    fmt.row(line, v.data(), v.size());
    text += line + "\n";
  });
  return text;
}

}  // namespace

TEST_CASE("a push on a body in free flight changes its momentum by the push's impulse", "[disturbance]") {
  const Vec3<double> F(3.0, -7.0, 2.0);
  Vec3<double> dP, dL;
  // A window on whole steps: each step holds the force over all of its stages, exactly.
  free_flight_momenta({"disturbance.push.force=[3,-7,2]", "disturbance.push.start=0.05",
                       "disturbance.push.duration=0.1"},
                      1e-4, dP, dL);
  CHECK((dP - 0.1 * F).norm() <= 1e-9 * F.norm());
  CHECK(dL.norm() <= 1e-12);  // at the CoM: no torque
  // A window between steps: each step holds the push when its midpoint is in the window,
  // so the impulse is off by at most one step's, a bound that shrinks with dt.
  for (const double dt : {5e-4, 2.5e-4, 1.25e-4}) {
    free_flight_momenta({"disturbance.push.force=[3,-7,2]", "disturbance.push.start=0.05013",
                         "disturbance.push.duration=0.10007"},
                        dt, dP, dL);
    const double err = (dP - 0.10007 * F).norm();
    INFO("dt " << dt << " error " << err);
    CHECK(err <= F.norm() * dt);
  }
}

TEST_CASE("a push's torque changes a free body's angular momentum by its impulse, to RK4's order",
          "[disturbance]") {
  const Vec3<double> tau(0.05, -0.02, 0.01);
  Vec3<double> dP, dL, dL_fine;
  const std::vector<std::string> push = {"disturbance.push.torque=[0.05,-0.02,0.01]", "disturbance.push.start=0",
                                         "disturbance.push.duration=0.2", "init.omega=[1,0.5,-0.3]"};
  free_flight_momenta(push, 2e-4, dP, dL);
  free_flight_momenta(push, 1e-4, dP, dL_fine);
  const double err = (dL - 0.2 * tau).norm(), err_fine = (dL_fine - 0.2 * tau).norm();
  INFO("errors " << err << " " << err_fine);
  CHECK(err_fine <= 1e-9);
  CHECK(dP.norm() <= 1e-12);
  // A push at a point off the CoM: its torque (R r) x F turns the body.
  free_flight_momenta({"disturbance.push.force=[0,5,0]", "disturbance.push.point=[0.2,0,0]",
                       "disturbance.push.start=0", "disturbance.push.duration=0.01"},
                      1e-4, dP, dL);
  CHECK((dP - Vec3<double>(0, 0.05, 0)).norm() <= 1e-9);
  CHECK(dL(2) == Approx(0.2 * 5.0 * 0.01).epsilon(1e-3));  // r x F about +z, the body barely turned
}

TEST_CASE("sensor noise and gusts repeat with their seed and change with it", "[disturbance]") {
  const std::vector<std::string> d = {"sim.duration=0.4", "disturbance.noise.attitude=[0.01,0.01,0.01]",
                                      "disturbance.noise.rate=[0.05,0.05,0.05]", "disturbance.noise.delay=0.003",
                                      "disturbance.wind.gust_intensity=[2,2,0]"};
  auto with_seed = [&](const char* seed) {
    std::vector<std::string> o = d;
    o.push_back(std::string("sim.seed=") + seed);
    return csv_of(config(o));
  };
  const std::string a = with_seed("7"), b = with_seed("7"), c = with_seed("8");
  CHECK(a == b);
  CHECK(a != c);
  CHECK(a.find("meas_roll") != std::string::npos);
  CHECK(a.find("dist_fy") != std::string::npos);
  // Without disturbances the columns are the plain walk's.
  CHECK(walk_csv_columns(DisturbanceOptions{}) == walk_csv_columns());
}

TEST_CASE("the measured state is the true one delayed, with bias and noise", "[disturbance]") {
  const Config cfg = config({"sim.duration=0.2", "sim.output_rate=1000", "disturbance.noise.delay=0.005",
                             "disturbance.noise.rate_bias=[0.1,0,0]"});
  PdThrust pd(cfg.model, cfg.pd);
  const std::vector<WalkSample> rows = walk(cfg, pd);
  REQUIRE(rows.size() > 100);
  for (std::size_t k = 10; k + 1 < rows.size(); ++k) {
    CHECK(rows[k].x_measured(StateLayout::w_B) == rows[k - 5].x(StateLayout::w_B) + 0.1);
    CHECK(rows[k].x_measured(StateLayout::euler + 2) == rows[k - 5].x(StateLayout::euler + 2));
  }
}

TEST_CASE("a fan fault starts at its time and not before", "[disturbance]") {
  // Between two control periods (1 ms) and on a step (0.1 ms): rows at every step.
  for (const char* mode : {"stuck", "off", "fraction"}) {
    const Config cfg = config({"sim.duration=0.3", "sim.output_rate=10000", std::string("disturbance.fault.mode=") + mode,
                               "disturbance.fault.fan=HR", "disturbance.fault.start=0.20035",
                               "disturbance.fault.force=7", "disturbance.fault.fraction=0.25"});
    PdThrust pd(cfg.model, cfg.pd);
    const std::vector<WalkSample> rows = walk(cfg, pd);
    REQUIRE(rows.size() > 2900);
    int before = 0, after = 0;
    for (const WalkSample& s : rows) {
      const double want = std::string(mode) == "stuck" ? 7.0 : std::string(mode) == "off" ? 0.0 : 0.25 * s.thrust_cmd_N(1);
      if (s.t < 0.20035) {
        ++before;
        REQUIRE(s.thrust_N == s.thrust_cmd_N);
      } else {
        ++after;
        REQUIRE(s.thrust_N(1) == want);
        REQUIRE(s.thrust_N(0) == s.thrust_cmd_N(0));
      }
    }
    CHECK(before == 2004);  // from the first step at or after 0.20035 s
    CHECK(after > 900);
  }
}

TEST_CASE("a model mismatch changes the controllers' model and nothing simulated", "[disturbance]") {
  const std::vector<std::string> mismatch = {"disturbance.mismatch.mass_scale=1.2",
                                             "disturbance.mismatch.inertia_scale=0.7",
                                             "disturbance.mismatch.com_offset=[0.01,-0.005,0]",
                                             "disturbance.mismatch.ground_stiffness_scale=2",
                                             "disturbance.mismatch.friction_scale=0.5"};
  std::vector<std::string> o = {"sim.duration=0.4"};
  const Config plain = config(o);
  o.insert(o.end(), mismatch.begin(), mismatch.end());
  const Config off = config(o);
  const Config believed = controllers_setup(off);
  CHECK(believed.model.mass == Approx(1.2 * off.model.mass));
  CHECK(believed.model.inertia_B()(1, 1) == Approx(0.7 * off.model.inertia_B()(1, 1)));
  CHECK(believed.model.hip_B[0](0) == Approx(off.model.hip_B[0](0) - 0.01));
  CHECK(believed.model.thrusters.position_B[2](1) == Approx(off.model.thrusters.position_B[2](1) + 0.005));
  CHECK(believed.model.ground.stiffness == Approx(2.0 * off.model.ground.stiffness));
  CHECK(believed.model.ground.mu_static == Approx(0.5 * off.model.ground.mu_static));
  CHECK(off.model.mass == plain.model.mass);  // the simulated robot is the config's
  // The same controller on the config with and without the mismatch: the same walk.
  PdThrust pd_a(plain.model, plain.pd), pd_b(plain.model, plain.pd);
  const std::vector<WalkSample> a = walk(plain, pd_a), b = walk(off, pd_b);
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) REQUIRE(a[k].x == b[k].x);
  // The controller built on the believed model commands otherwise (its weight differs).
  PdThrust pd_c(believed.model, believed.pd);
  const std::vector<WalkSample> c = walk(off, pd_c);
  CHECK(c[5].thrust_cmd_N.sum() == Approx(1.2 * a[5].thrust_cmd_N.sum()).epsilon(0.05));
}

TEST_CASE("a wrong EDF gain: the fans give the command over the believed gain", "[disturbance]") {
  const Config cfg = config({"sim.duration=0.2", "disturbance.mismatch.edf_gain_scale=0.8"});
  const Config believed = controllers_setup(cfg);
  CHECK(believed.model.thrusters.max_force == Approx(0.8 * cfg.model.thrusters.max_force));
  PdThrust pd(believed.model, believed.pd);
  for (const WalkSample& s : walk(cfg, pd)) REQUIRE((s.thrust_N - s.thrust_cmd_N / 0.8).norm() <= 1e-12);
}

TEST_CASE("a fan known dead is never commanded by PD or the MPC, and its plans give it no force",
          "[disturbance]") {
  const Config cfg = config({"sim.duration=0.8", "disturbance.fault.mode=off", "disturbance.fault.fan=FL",
                             "disturbance.fault.start=0.4", "disturbance.fault.known=true"});
  PdThrust pd(cfg.model, cfg.pd);
  pd.set_fan_outage(2, 0.4);
  MpcThrust mpc = make_mpc_thrust(cfg);
  mpc.set_fan_outage(2, 0.4);
  mpc.keep_plans = true;
  for (ThrustController* c : {static_cast<ThrustController*>(&pd), static_cast<ThrustController*>(&mpc)}) {
    INFO(c->name());
    const std::vector<WalkSample> rows = walk(cfg, *c);
    REQUIRE(rows.back().t > 0.79);
    bool used_before = false;
    for (const WalkSample& s : rows) {
      if (s.t < 0.4) used_before = used_before || s.thrust_cmd_N(2) > 0.0;
      else REQUIRE(s.thrust_cmd_N(2) == 0.0);
    }
    CHECK(used_before);
  }
  int bounded = 0;
  for (const collocation::Solution& p : mpc.plans())
    if (p.times(0) >= 0.4) {
      ++bounded;
      CHECK(mpc.plan_forces(p).row(2).cwiseAbs().maxCoeff() <= 1e-6);
    }
  CHECK(bounded >= 15);
}

TEST_CASE("mpc after a push past mpc.full_range_tilt plans over the EDFs' whole budget, within the margin before",
          "[disturbance][mpc]") {
  // A 3.5 N lateral push at 1.0 s tilts the body past 0.3 deg within 0.1 s.
  const std::vector<std::string> push = {"sim.duration=1.3", "thrusters.max_force=3.9",
                                         "disturbance.push.force=[0,3.5,0]", "disturbance.push.start=1.0",
                                         "disturbance.push.duration=0.1"};
  const Config cfg = config(push);
  const double lo = cfg.ocp.force_margin, hi = cfg.ocp.force_budget - cfg.ocp.force_margin;  // 0.3, 3.6 N
  // The largest excursion of a plan's EDF forces out of [lo, hi] [N], before and after the push.
  auto excursions = [&](const Config& c) {
    MpcThrust mpc = make_mpc_thrust(c);
    mpc.keep_plans = true;
    (void)walk(c, mpc);
    double before = 0.0, after = 0.0;
    for (const collocation::Solution& p : mpc.plans()) {
      const Eigen::MatrixXd T = mpc.plan_forces(p);
      const double out = std::max(lo - T.minCoeff(), T.maxCoeff() - hi);
      (p.times(0) < 1.0 ? before : after) = std::max(p.times(0) < 1.0 ? before : after, out);
      CHECK(T.minCoeff() >= -1e-6);  // within [0, budget] always
      CHECK(T.maxCoeff() <= cfg.ocp.force_budget + 1e-6);
    }
    return std::make_pair(before, after);
  };
  const auto [before, after] = excursions(cfg);
  CHECK(before <= 1e-6);  // a calm walk: tilt below 0.3 deg, the margin kept
  CHECK(after > 0.1);     // tilted: the plans use the margin
  std::vector<std::string> never = push;
  never.push_back("mpc.full_range_tilt=0");
  const auto [before0, after0] = excursions(config(never));
  CHECK(before0 <= 1e-6);
  CHECK(after0 <= 1e-6);  // 0: the margin always
}
