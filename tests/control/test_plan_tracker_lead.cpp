// Fans that lag: the plan tracker leads the plan's wrench by the fans' time constant, so
// that a first-order fan delivers the plan's forces, not a lagged copy of them.
#include <catch2/catch.hpp>

#include <cmath>

#include "hrom/control/optimal_thrust.hpp"
#include "hrom/core/thrusters.hpp"
#include "hrom/integrators/rk4.hpp"
#include "hrom/io/config.hpp"

using namespace hrom;

namespace {

/// A level, resting two-knot plan over [0, 1] s whose wrench ramps from u0 to u1.
collocation::Solution ramp_plan(const Vec4<double>& u0, const Vec4<double>& u1) {
  collocation::Solution p;
  p.times = Eigen::Vector2d(0.0, 1.0);
  p.states = Eigen::MatrixXd::Zero(13, 2);
  p.states.row(12).setOnes();
  p.state_derivatives = Eigen::MatrixXd::Zero(13, 2);
  p.controls.resize(4, 2);
  p.controls.col(0) = u0;
  p.controls.col(1) = u1;
  p.final_time = 1.0;
  return p;
}

}  // namespace

TEST_CASE("with lagging fans the tracker commands u + tau u_dot, and the lag returns u", "[control][lag]") {
  Config cfg = load_config(default_config_path(), {"thrusters.time_constant=0.05"});
  const double tau = cfg.model.thrusters.time_constant;
  const Vec4<double> u0(12.0, 0.1, -0.2, 0.01), u1(16.0, -0.3, 0.4, 0.03);  // [N, N m], per s
  const collocation::Solution plan = ramp_plan(u0, u1);
  const PlanTracker lagged(cfg.model, cfg.pd, cfg.model.thrusters.max_force);
  const Vec3<double> level = Vec3<double>::Zero(), still = Vec3<double>::Zero();
  for (double t : {0.1, 0.5, 0.9}) {
    const Vec4<double> want = lagged.wanted_wrench(plan, level, still, t);
    const Vec4<double> u = u0 + t * (u1 - u0);
    CHECK((want - (u + tau * (u1 - u0))).cwiseAbs().maxCoeff() < 1e-6);
    // Without the lead (ideal fans, or lead = false) the plan's wrench itself.
    CHECK((lagged.wanted_wrench(plan, level, still, t, false) - u).cwiseAbs().maxCoeff() < 1e-12);
  }
  Config ideal = cfg;
  ideal.model.thrusters.time_constant = 0.0;
  const PlanTracker at_once(ideal.model, ideal.pd, ideal.model.thrusters.max_force);
  CHECK((at_once.wanted_wrench(plan, level, still, 0.5) - 0.5 * (u0 + u1)).cwiseAbs().maxCoeff() < 1e-12);

  // The fans' forces under the lead: a first-order fan started at the plan's forces and
  // driven by the allocated commands follows the plan's forces (the allocation is linear
  // inside the bounds), where without the lead it trails them by tau u_dot.
  const Mat4<double> A_inv = wrench_to_forces(cfg.model.thrusters);
  auto run_fans = [&](bool lead) {
    ThrustVec<double> T = A_inv * u0;
    const double dt = 1e-3;
    auto f = [&](const ThrustVec<double>& Ts, double t, ThrustVec<double>& Td) {
      const ThrustVec<double> cmd = A_inv * lagged.wanted_wrench(plan, level, still, t, lead);
      Td = fan_force_rates(cfg.model.thrusters, Ts, cmd);
    };
    for (int k = 0; k < 800; ++k) rk4_step(f, k * dt, dt, T);
    return (T - A_inv * (u0 + 0.8 * (u1 - u0))).cwiseAbs().maxCoeff();
  };
  const double err_lead = run_fans(true), err_plain = run_fans(false);
  INFO("force error at 0.8 s: with lead " << err_lead << " N, without " << err_plain << " N");
  CHECK(err_lead < 1e-6);
  CHECK(err_plain > 0.01);
}
