/// Rules between keys (config_rules.hpp).
#include "config_rules.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "hrom/io/output.hpp"

namespace hrom {

namespace io_detail {
namespace {

/// A value the user gave, exactly.
std::string num(double v) { return format_double(v); }
/// A limit we computed, to 6 digits (its last bits are rounding noise).
std::string limit(double v) { return format_double(v, 6); }

std::optional<RuleViolation> step_rule(const Config& c) {
  const double dt = c.sim.dt, dt_max = max_stable_dt(c.model);
  if (dt <= dt_max) return std::nullopt;
  const double m = c.model.mass, k = c.model.ground.stiffness, d = c.model.ground.damping;
  RuleViolation v;
  v.keys.push_back({"sim.dt", "<= " + limit(dt_max) +
                                  " = 0.2 min(sqrt(m/(4k)), m/(4d)) with body.mass m = " + num(m) +
                                  " kg, ground.stiffness k = " + num(k) + " N/m, ground.damping d = " + num(d) +
                                  " N s/m, so that RK4 resolves the feet's contact dynamics"});
  const double s = dt / kStableStepShare;  // the contact time scale the step needs
  const bool spring_too_fast = k > 0.0 && kStableStepShare * std::sqrt(m / (4.0 * k)) < dt;
  const bool damper_too_fast = d > 0.0 && kStableStepShare * m / (4.0 * d) < dt;
  if (spring_too_fast)
    v.keys.push_back({"ground.stiffness", "<= " + limit(m / (4.0 * s * s)) + " for sim.dt = " + num(dt) +
                                              " s and body.mass = " + num(m) +
                                              " kg (dt <= 0.2 sqrt(m/(4k)) resolves the contact spring)"});
  if (damper_too_fast)
    v.keys.push_back({"ground.damping", "<= " + limit(m / (4.0 * s)) + " for sim.dt = " + num(dt) +
                                            " s and body.mass = " + num(m) +
                                            " kg (dt <= 0.2 m/(4d) resolves the contact damping)"});
  const double m_min = std::max(spring_too_fast ? 4.0 * k * s * s : 0.0, damper_too_fast ? 4.0 * d * s : 0.0);
  v.keys.push_back({"body.mass", ">= " + limit(m_min) + " for sim.dt = " + num(dt) + " s with ground.stiffness = " +
                                     num(k) + " N/m and ground.damping = " + num(d) +
                                     " N s/m (so that RK4 resolves the contact)"});
  return v;
}

/// rate <= 1/dt, with a relative tolerance so that e.g. 10000 Hz at 1e-4 s passes.
std::optional<RuleViolation> rate_rule(const char* rate_key, double rate, double dt, const char* what) {
  if (rate * dt <= 1.0 + 1e-9) return std::nullopt;
  RuleViolation v;
  v.keys.push_back({rate_key, "<= 1/sim.dt = " + limit(1.0 / dt) + " (" + what + " at most once per RK4 step)"});
  v.keys.push_back({"sim.dt", std::string("<= 1/") + rate_key + " = " + limit(1.0 / rate) + " (" + what +
                                  " at most once per RK4 step)"});
  return v;
}

/// A period of `steps` whole units, within round-off: its nearest whole count, or 0
/// when it is not whole.
long whole(double steps) {
  const double n = std::round(steps);
  return n >= 1.0 && n <= 1e15 && std::abs(steps - n) <= 1e-6 * n ? static_cast<long>(n) : 0;
}

/// `key`'s rate [Hz] must give a whole number of RK4 steps per period (the walk acts on
/// steps only; a rate between two would be met only on average, silently).
std::optional<RuleViolation> whole_steps_rule(const char* key, double rate, double dt, const char* what) {
  const double steps = 1.0 / (rate * dt);
  if (whole(steps) > 0) return std::nullopt;
  const double lo = std::floor(steps), hi = std::ceil(steps);
  std::string nearest = limit(1.0 / (hi * dt)) + " Hz (" + num(hi) + " steps)";
  if (lo >= 1.0) nearest = limit(1.0 / (lo * dt)) + " Hz (" + num(lo) + " steps) or " + nearest;
  RuleViolation v;
  v.keys.push_back({key, std::string("a whole number of sim.dt steps per period (") + what + " only at a step): " +
                             num(rate) + " Hz is " + limit(steps) + " steps of " + num(dt) + " s; the nearest are " +
                             nearest});
  return v;
}

/// The joint tracking u = kp e + kd e_dot is stiff: its fastest root |lambda| must stay
/// well inside RK4's stability region (|lambda dt| < 2.78 on the real axis).
std::optional<RuleViolation> joint_gain_rule(const Config& c) {
  constexpr double kMaxStepTimesRate = 2.5;
  const double kp = c.joints.kp, kd = c.joints.kd, dt = c.sim.dt;
  const double disc = kd * kd - 4.0 * kp;
  const double rate = disc >= 0.0 ? 0.5 * (kd + std::sqrt(disc)) : std::sqrt(kp);  // fastest |root| of s^2 + kd s + kp
  if (rate * dt <= kMaxStepTimesRate) return std::nullopt;
  const std::string why = " so that RK4 (|root| dt <= 2.5; its stability limit is 2.78) resolves the joint tracking, "
                          "whose fastest root is |s| = " + limit(rate) + " 1/s for joints.kp = " + num(kp) +
                          ", joints.kd = " + num(kd);
  RuleViolation v;
  v.keys.push_back({"joints.kd", "<= " + limit(kMaxStepTimesRate / dt) + " 1/s for sim.dt = " + num(dt) + " s," + why});
  v.keys.push_back({"joints.kp", "<= " + limit(std::pow(kMaxStepTimesRate / dt, 2)) + " 1/s^2 for sim.dt = " +
                                     num(dt) + " s," + why});
  v.keys.push_back({"sim.dt", "<= " + limit(kMaxStepTimesRate / rate) + " s," + why});
  return v;
}

/// At least one RK4 step, and at most kMaxDuration: the gait's curves and the output
/// grow with the duration, and a walk of hours is a sweep's job, not one run's.
std::optional<RuleViolation> duration_rule(const Config& c) {
  constexpr double kMaxDuration = 1e4;
  // The walk counts its steps, and the rates their periods, in longs.
  constexpr double kMaxSteps = 1e10;
  const double T = c.sim.duration, dt = c.sim.dt;
  if (T >= dt && T <= kMaxDuration && T <= kMaxSteps * dt) return std::nullopt;
  if (T <= kMaxDuration && T >= dt)
    return RuleViolation{{{"sim.dt", ">= sim.duration / 1e10 = " + num(T / kMaxSteps) + " s (at most 1e10 RK4 steps)"}}};
  if (T > kMaxDuration)
    return RuleViolation{{{"sim.duration", "<= " + num(kMaxDuration) + " s (2.8 hours)"}}};
  return RuleViolation{{{"sim.duration", ">= sim.dt = " + num(dt) + " s (at least one RK4 step)"},
                        {"sim.dt", "<= sim.duration = " + num(T) + " s (at least one RK4 step)"}}};
}

/// A rigid body's principal moments obey the triangle inequality, each at most the sum
/// of the other two (I_xx = integral of y^2 + z^2 dm, and so on).
std::optional<RuleViolation> inertia_rule(const Config& c) {
  const Eigen::SelfAdjointEigenSolver<Mat3<double>> es(c.model.inertia_B(), Eigen::EigenvaluesOnly);
  const Vec3<double> I = es.eigenvalues();  // ascending
  if (I(2) <= (I(0) + I(1)) * (1.0 + 1e-9)) return std::nullopt;
  return RuleViolation{{{"body.inertia", "the inertia of a rigid body, whose largest principal moment is at most "
                                             "the sum of the other two: here " + limit(I(2)) + " > " + limit(I(0)) +
                                             " + " + limit(I(1))}}};
}

/// The four EDFs must make any (f_z, m_x, m_y, m_z): an invertible allocation matrix.
std::optional<RuleViolation> allocation_rule(const Config& c) {
  const Eigen::JacobiSVD<Mat4<double>> svd(c.model.thrusters.allocation_matrix());
  const Vec4<double> sv = svd.singularValues();  // descending
  if (sv(3) > 1e-9 * sv(0)) return std::nullopt;
  const std::string why = "part of an invertible allocation matrix (lift, roll, pitch and yaw per EDF; this one is "
                          "singular, condition " + (sv(3) > 0.0 ? limit(sv(0) / sv(3)) : std::string("inf")) +
                          "): four EDFs must make any lift and torque, so place them at the corners of a rectangle "
                          "around the CoM, with a non-zero torque coefficient and diagonal pairs of opposite spin";
  return RuleViolation{{{"thrusters.positions", why}, {"thrusters.torque_coefficient", why}, {"thrusters.spin", why}}};
}

/// The optimal controllers' bounds and periods.
std::optional<RuleViolation> ocp_rule(const Config& c) {
  const ThrustOcpOptions& o = c.ocp;
  if (!(o.tf_min_ratio <= o.tf_max_ratio))
    return RuleViolation{{{"ocp.tf_min_ratio", "<= ocp.tf_max_ratio = " + num(o.tf_max_ratio)},
                          {"ocp.tf_max_ratio", ">= ocp.tf_min_ratio = " + num(o.tf_min_ratio)}}};
  if (!(o.free_tf_min_ratio <= o.tf_max_ratio))
    return RuleViolation{{{"ocp.free_tf_min_ratio", "<= ocp.tf_max_ratio = " + num(o.tf_max_ratio)},
                          {"ocp.tf_max_ratio", ">= ocp.free_tf_min_ratio = " + num(o.free_tf_min_ratio)}}};
  const double max_force = c.model.thrusters.max_force;
  if (!(2.0 * o.force_margin < max_force))
    return RuleViolation{{{"ocp.force_margin", "< thrusters.max_force / 2 = " + num(0.5 * max_force) + " N"},
                          {"thrusters.max_force", "> 2 ocp.force_margin = " + num(2.0 * o.force_margin) + " N"}}};
  if (!(o.force_budget > 2.0 * o.force_margin))
    return RuleViolation{{{"ocp.force_budget", "> 2 ocp.force_margin = " + num(2.0 * o.force_margin) + " N"},
                          {"ocp.force_margin", "< ocp.force_budget / 2 = " + num(0.5 * o.force_budget) + " N"}}};
  const double control_period = 1.0 / c.sim.control_rate;
  if (c.mpc.period < control_period * (1.0 - 1e-9))
    return RuleViolation{{{"mpc.period", ">= 1 / sim.control_rate = " + limit(control_period) +
                                             " s (a solve starts at a control period)"},
                          {"sim.control_rate", ">= 1 / mpc.period = " + limit(1.0 / c.mpc.period) + " Hz"}}};
  const double periods = c.mpc.period * c.sim.control_rate;
  if (whole(periods) == 0) {
    const double lo = std::floor(periods), hi = std::ceil(periods);
    return RuleViolation{{{"mpc.period", "a whole number of control periods 1/sim.control_rate = " +
                                             limit(control_period) + " s (a solve starts at a control period): " +
                                             num(c.mpc.period) + " s is " + limit(periods) + " of them; the nearest are " +
                                             limit(lo * control_period) + " s and " + limit(hi * control_period) +
                                             " s"}}};
  }
  return std::nullopt;
}

/// A solver that can run the Hessian mode asked for: L-BFGS is Ipopt's alone, and the
/// whole-body plan runs on Ipopt.
std::optional<RuleViolation> solver_rule(const Config& c) {
  const auto lbfgs = [](const std::string& p) -> std::optional<RuleViolation> {
    return RuleViolation{{{p + ".hessian", "exact, gauss_newton or auto with " + p +
                                               ".solver interior_point (limited_memory is Ipopt's L-BFGS)"},
                          {p + ".solver", "ipopt with " + p + ".hessian limited_memory (Ipopt's L-BFGS)"}}};
  };
  if (c.ocp.solver == OcpSolver::interior_point && c.ocp.hessian == OcpHessian::limited_memory) return lbfgs("ocp");
  if (c.mpc.solver == OcpSolver::interior_point && c.mpc.hessian == OcpHessian::limited_memory) return lbfgs("mpc");
  if (c.ocp.solver == OcpSolver::interior_point && c.ocp.legs == OcpLegs::free)
    return RuleViolation{{{"ocp.solver", "ipopt with ocp.legs free (the whole-body plan runs on Ipopt)"},
                          {"ocp.legs", "scripted with ocp.solver interior_point (the whole-body plan runs on Ipopt)"}}};
  return std::nullopt;
}

}  // namespace

std::optional<RuleViolation> check_rules_between_keys(const Config& c) {
  const LegLimits& L = c.model.leg_limits;
  if (!(L.length_min < L.length_max))
    return RuleViolation{{{"legs.length_min", "< legs.length_max = " + num(L.length_max)},
                          {"legs.length_max", "> legs.length_min = " + num(L.length_min)}}};
  const double l0 = c.model.nominal_leg_length;
  const std::string interval = "in [legs.length_min, legs.length_max] = [" + num(L.length_min) + ", " +
                               num(L.length_max) + "]";
  if (l0 < L.length_min)
    return RuleViolation{{{"legs.nominal_length", interval},
                          {"legs.length_min", "<= legs.nominal_length = " + num(l0)}}};
  if (l0 > L.length_max)
    return RuleViolation{{{"legs.nominal_length", interval},
                          {"legs.length_max", ">= legs.nominal_length = " + num(l0)}}};

  const Ground& g = c.model.ground;
  if (g.mu_static < g.mu_coulomb)
    return RuleViolation{{{"ground.mu_static", ">= ground.mu_coulomb = " + num(g.mu_coulomb)},
                          {"ground.mu_coulomb", "<= ground.mu_static = " + num(g.mu_static)}}};

  if (auto v = step_rule(c)) return v;
  if (auto v = joint_gain_rule(c)) return v;
  if (auto v = duration_rule(c)) return v;
  if (auto v = rate_rule("sim.control_rate", c.sim.control_rate, c.sim.dt, "the controller runs")) return v;
  if (auto v = rate_rule("sim.output_rate", c.sim.output_rate, c.sim.dt, "a row is written")) return v;
  if (auto v = whole_steps_rule("sim.control_rate", c.sim.control_rate, c.sim.dt, "the controller runs")) return v;
  if (auto v = whole_steps_rule("sim.output_rate", c.sim.output_rate, c.sim.dt, "a row is written")) return v;
  // The joint references are sampled at the control rate: a swing must span several.
  constexpr double kMinSwingPeriods = 10.0;
  if (c.gait.swing_time * c.sim.control_rate < kMinSwingPeriods * (1.0 - 1e-9))
    return RuleViolation{{{"gait.swing_time", ">= 10 / sim.control_rate = " + limit(kMinSwingPeriods / c.sim.control_rate) +
                                                  " s (the legs follow references sampled at the control rate)"},
                          {"sim.control_rate", ">= 10 / gait.swing_time = " + limit(kMinSwingPeriods / c.gait.swing_time) +
                                                   " Hz"}}};
  if (auto v = inertia_rule(c)) return v;
  if (auto v = allocation_rule(c)) return v;
  // The fans' lag is integrated by the same RK4 step as the body: it must resolve it.
  const Thrusters& th = c.model.thrusters;
  if (th.time_constant > 0.0 && th.time_constant < c.sim.dt)
    return RuleViolation{{{"thrusters.time_constant", "0 (ideal fans) or >= sim.dt = " + limit(c.sim.dt) +
                                                          " s (RK4 resolves the lag)"},
                          {"sim.dt", "<= thrusters.time_constant = " + limit(th.time_constant) + " s"}}};
  if (th.max_rate > 0.0 && th.time_constant == 0.0)
    return RuleViolation{{{"thrusters.max_rate", "0 while thrusters.time_constant is 0 (a rate limit acts on "
                                                 "lagging fans; give a time constant too)"},
                          {"thrusters.time_constant", "> 0 with thrusters.max_rate > 0"}}};
  if (auto v = ocp_rule(c)) return v;
  if (auto v = solver_rule(c)) return v;
  // Only a fan that is off has a bound the controllers can plan with (zero).
  if (c.disturbance.fault.known && c.disturbance.fault.mode != FanFaultMode::off)
    return RuleViolation{{{"disturbance.fault.known", std::string("false with disturbance.fault.mode ") +
                                                          to_string(c.disturbance.fault.mode) +
                                                          " (the controllers are told of an off fan only)"},
                          {"disturbance.fault.mode", "off with disturbance.fault.known true"}}};
  return std::nullopt;
}

const std::vector<std::string>& rules_between_keys() {
  static const std::vector<std::string> rules = {
      "legs.length_min < legs.length_max, and legs.nominal_length in [legs.length_min, legs.length_max]",
      "ground.mu_static >= ground.mu_coulomb",
      "sim.dt <= 0.2 min(sqrt(m/(4k)), m/(4d)) with m = body.mass, k = ground.stiffness, d = ground.damping: "
      "RK4 resolves the feet's contact spring and damper (max_stable_dt)",
      "sim.dt |s| <= 2.5 for the fastest root s of s^2 + joints.kd s + joints.kp: RK4 resolves the joint "
      "tracking (its stability limit is 2.78)",
      "sim.dt <= sim.duration <= 10000 s",
      "sim.control_rate <= 1/sim.dt and sim.output_rate <= 1/sim.dt: at most once per RK4 step",
      "1/(sim.control_rate sim.dt) and 1/(sim.output_rate sim.dt) whole numbers: the controller runs and rows "
      "are written at steps only",
      "gait.swing_time >= 10/sim.control_rate: the legs follow references sampled at the control rate",
      "body.inertia: its largest principal moment at most the sum of the other two (a rigid body's)",
      "thrusters.positions, thrusters.torque_coefficient, thrusters.spin: an invertible allocation matrix (the "
      "EDFs make any lift and torque)",
      "thrusters.time_constant 0 or >= sim.dt, and thrusters.max_rate 0 unless thrusters.time_constant > 0",
      "ocp.tf_min_ratio <= ocp.tf_max_ratio and ocp.free_tf_min_ratio <= ocp.tf_max_ratio",
      "2 ocp.force_margin < thrusters.max_force and 2 ocp.force_margin < ocp.force_budget",
      "mpc.period a whole multiple of 1/sim.control_rate (at least one): a solve starts at a control period",
      "ocp.hessian and mpc.hessian limited_memory only with their solver ipopt (Ipopt's L-BFGS), and "
      "ocp.legs free only with ocp.solver ipopt (the whole-body plan runs on Ipopt)",
      "disturbance.fault.known true only with disturbance.fault.mode off",
  };
  return rules;
}

}  // namespace io_detail
}  // namespace hrom
