/// Schema rows of the optimal thrust controllers: `ocp.*` (the problem and the offline
/// plan) and `mpc.*` (the receding horizon).
#include "config_schema.hpp"

#include <cmath>

namespace hrom::io_detail {
namespace {

Range count(double hi) { return Range{1.0, hi, false, false, {}, true}; }

/// A symmetric positive-definite N x N weight (3 diagonal values or a full list).
template <int N, class Field>
KeySpec weight_key(std::string key, std::string unit, std::string desc, Field field) {
  KeySpec s{std::move(key), std::move(unit), std::move(desc), N == 3 ? Kind::inertia : Kind::spd4, Range{}, {}, {}, {}};
  s.set = [field](Config& c, const Value& v) {
    auto& M = field(c);
    for (int r = 0; r < N; ++r)
      for (int k = 0; k < N; ++k) M(r, k) = v.numbers.at(static_cast<std::size_t>(N * r + k));
  };
  s.get = [field](const Config& c) {
    const auto& M = field(c);
    Value v;
    for (int r = 0; r < N; ++r)
      for (int k = 0; k < N; ++k) v.numbers.push_back(M(r, k));
    return v;
  };
  return s;
}

/// An integer count stored as int.
template <class Field>
KeySpec count_key(std::string key, std::string desc, double hi, Field field) {
  KeySpec s{std::move(key), "-", std::move(desc), Kind::scalar, count(hi), {}, {}, {}};
  s.set = [field](Config& c, const Value& v) { field(c) = static_cast<int>(v.numbers.at(0)); };
  s.get = [field](const Config& c) { return number_value(static_cast<double>(field(c))); };
  return s;
}

OcpHessian hessian_from_string(const std::string& s) {
  if (s == "exact") return OcpHessian::exact;
  if (s == "gauss_newton") return OcpHessian::gauss_newton;
  if (s == "auto") return OcpHessian::automatic;
  return OcpHessian::limited_memory;
}

template <class Field>
KeySpec hessian_key(std::string key, Field field) {
  KeySpec s{std::move(key), "",
            "Hessian of the Lagrangian the solver gets: exact (second-order AD through the dynamics), gauss_newton "
            "(the cost's curvature only), limited_memory (Ipopt's L-BFGS; ipopt only), auto (exact when t_f is free, "
            "gauss_newton when it is fixed)",
            Kind::choice, Range{}, {"exact", "gauss_newton", "limited_memory", "auto"}, {}, {}};
  s.set = [field](Config& c, const Value& v) { field(c) = hessian_from_string(v.text); };
  s.get = [field](const Config& c) { return Value{{}, to_string(field(c))}; };
  return s;
}

template <class Field>
KeySpec solver_key(std::string key, std::string what, Field field) {
  KeySpec s{std::move(key), "",
            "NLP solver of " + what + ": ipopt (Ipopt with MUMPS) or interior_point (hrom's own, on a supernodal sparse "
            "LDL^T, its ordering kept across solves; Ipopt's algorithm, a failed line search handed to Ipopt)",
            Kind::choice, Range{}, {"ipopt", "interior_point"}, {}, {}};
  s.set = [field](Config& c, const Value& v) {
    field(c) = v.text == "interior_point" ? OcpSolver::interior_point : OcpSolver::ipopt;
  };
  s.get = [field](const Config& c) { return Value{{}, to_string(field(c))}; };
  return s;
}

KeySpec plan_start_key() {
  KeySpec s{"mpc.plan_start", "",
            "where each plan after the first starts its wrench: joined (at the feedforward in force, so the command "
            "has no jump at a re-solve) or free (wherever the solve puts it)",
            Kind::choice, Range{}, {"joined", "free"}, {}, {}};
  s.set = [](Config& c, const Value& v) { c.mpc.plan_start = v.text == "free" ? PlanStart::free : PlanStart::joined; };
  s.get = [](const Config& c) { return Value{{}, to_string(c.mpc.plan_start)}; };
  return s;
}

KeySpec latency_key() {
  KeySpec s{"mpc.latency", "s",
            "when each solve's plan takes over: none (at the instant its state was read), measured (after the "
            "wall time of the solve and of its prediction) or a fixed number of seconds; the solve starts from "
            "the state predicted for then",
            Kind::choice_or_scalar, non_negative(), {"none", "measured"}, {}, {}};
  s.set = [](Config& c, const Value& v) {
    c.mpc.latency = v.text == "measured" ? MpcLatency::measured
                    : v.text == "none" || (v.text.empty() && v.numbers.at(0) == 0.0) ? MpcLatency::none
                                                                                       : MpcLatency::fixed;
    c.mpc.latency_s = c.mpc.latency == MpcLatency::fixed ? v.numbers.at(0) : 0.0;
  };
  s.get = [](const Config& c) {
    if (c.mpc.latency == MpcLatency::fixed) return Value{{c.mpc.latency_s}, ""};
    return Value{{}, c.mpc.latency == MpcLatency::measured ? "measured" : "none"};
  };
  return s;
}

KeySpec legs_key() {
  KeySpec s{"ocp.legs", "",
            "what moves the legs in the offline plan: scripted (the gait's joint table, stretched with t_f; the plan "
            "chooses the EDF wrench) or free (the whole-body plan: joint accelerations and EDF forces, the trot's "
            "contact schedule kept; docs/whole_body.md)",
            Kind::choice, Range{}, {"scripted", "free"}, {}, {}};
  s.set = [](Config& c, const Value& v) { c.ocp.legs = v.text == "free" ? OcpLegs::free : OcpLegs::scripted; };
  s.get = [](const Config& c) { return Value{{}, to_string(c.ocp.legs)}; };
  return s;
}

KeySpec objective_key() {
  KeySpec s{"ocp.objective", "",
            "what the offline plan optimizes: tracking (the paper's cost, t_f = sim.duration), time_weighted (the "
            "paper's cost + ocp.time_weight t_f, t_f free), min_time (t_f + ocp.min_time_tracking_weight x the "
            "paper's running cost, t_f free, EDF forces up to max_force - force_margin, |roll|, |pitch| bounded)",
            Kind::choice, Range{}, {"tracking", "time_weighted", "min_time"}, {}, {}};
  s.set = [](Config& c, const Value& v) {
    c.ocp.objective = v.text == "min_time"        ? OcpObjective::min_time
                      : v.text == "time_weighted" ? OcpObjective::time_weighted
                                                  : OcpObjective::tracking;
  };
  s.get = [](const Config& c) { return Value{{}, to_string(c.ocp.objective)}; };
  return s;
}

}  // namespace

void append_ocp_keys(std::vector<KeySpec>& out) {
  out.push_back(weight_key<3>("ocp.Q_attitude", "1/rad^2",
                              "weight Q on the attitude error (roll, pitch, yaw about body x, y, z): 3 diagonal "
                              "values or a 3x3 list, symmetric positive definite",
                              [](auto& c) -> auto& { return c.ocp.Q_attitude; }));
  out.push_back(weight_key<3>("ocp.Q_rate", "s^2/rad^2", "weight on the body rates omega_B: 3 diagonal values or 3x3",
                              [](auto& c) -> auto& { return c.ocp.Q_rate; }));
  out.push_back(weight_key<4>("ocp.R_wrench", "1/N^2, 1/(N m)^2",
                              "weight R on the EDF wrench (f_z, m_x, m_y, m_z): 4 diagonal values or a 4x4 list",
                              [](auto& c) -> auto& { return c.ocp.R_wrench; }));
  out.push_back(list_key(Kind::vec4, "ocp.R_rate", "s^2/N^2, s^2/(N m)^2",
                         "weight on the wrench's rate of change (f_z, m_x, m_y, m_z), 4 diagonal values: the "
                         "integral of u_dot^T diag(R_rate) u_dot over the plan; 0: none",
                         non_negative(), [](auto& c) -> auto& { return c.ocp.R_rate; }));
  out.push_back(scalar_key("ocp.speed_weight", "s^2/m^2",
                           "weight on (average forward speed - gait.velocity)^2 over the horizon", non_negative(),
                           [](auto& c) -> auto& { return c.ocp.speed_weight; }));
  out.push_back(scalar_key("ocp.force_margin", "N",
                           "headroom the plan leaves below max_force and above 0 on each EDF, for the feedback",
                           non_negative(), [](auto& c) -> auto& { return c.ocp.force_margin; }));
  out.push_back(scalar_key("ocp.force_budget", "N",
                           "thrust budget of optimal/mpc: each EDF force at most this, plan and feedback (the plan stays force_margin below)",
                           positive(), [](auto& c) -> auto& { return c.ocp.force_budget; }));
  out.push_back(count_key("ocp.intervals", "collocation intervals of the offline plan over the whole walk", 5000,
                          [](auto& c) -> auto& { return c.ocp.intervals; }));
  out.push_back(objective_key());
  out.push_back(legs_key());
  out.push_back(scalar_key("ocp.edge_margin", "m", "free legs: a stance foot stays this far inside the beam's edges, and sinks this much "
                           "less than its distance to the nearer side",
                           non_negative(), [](auto& c) -> auto& { return c.ocp.edge_margin; }));
  out.push_back(scalar_key("ocp.swing_clearance", "m",
                           "free legs: a swing foot's least height above the top face over the middle half of its "
                           "swing",
                           non_negative(), [](auto& c) -> auto& { return c.ocp.swing_clearance; }));
  out.push_back(scalar_key("ocp.max_height_change", "m",
                           "free legs: the body's height stays within this of its start at every knot", positive(),
                           [](auto& c) -> auto& { return c.ocp.max_height_change; }));
  out.push_back(scalar_key("ocp.max_slip_speed", "m/s", "free legs: largest world x and y speed of a stance foot",
                           positive(), [](auto& c) -> auto& { return c.ocp.max_slip_speed; }));
  out.push_back(scalar_key("ocp.stance_lift", "m", "free legs: a stance foot is at most this far above the top face",
                           non_negative(), [](auto& c) -> auto& { return c.ocp.stance_lift; }));
  out.push_back(scalar_key("ocp.max_sink", "m", "free legs: any foot is at most this far below the top face",
                           positive(), [](auto& c) -> auto& { return c.ocp.max_sink; }));
  out.push_back(scalar_key("ocp.joint_acceleration_weight", "s^4/rad^2, s^4/m^2",
                           "free legs: weight on the joint accelerations u_L in the running cost, per knot",
                           non_negative(), [](auto& c) -> auto& { return c.ocp.joint_acceleration_weight; }));
  out.push_back(scalar_key("ocp.time_weight", "1/s", "time_weighted: price on the walk's duration, per second",
                           non_negative(), [](auto& c) -> auto& { return c.ocp.time_weight; }));
  out.push_back(scalar_key("ocp.min_time_tracking_weight", "1/s",
                           "min_time: weight of the paper's running (tracking) cost beside t_f", positive(),
                           [](auto& c) -> auto& { return c.ocp.min_time_tracking_weight; }));
  out.push_back(scalar_key("ocp.max_roll", "rad", "min_time: |roll| bound at every knot of the plan",
                           below_right_angle(), [](auto& c) -> auto& { return c.ocp.max_roll; }));
  out.push_back(scalar_key("ocp.max_pitch", "rad", "min_time: |pitch| bound at every knot of the plan",
                           below_right_angle(), [](auto& c) -> auto& { return c.ocp.max_pitch; }));
  out.push_back(scalar_key("ocp.tf_min_ratio", "-",
                           "time_weighted, min_time: shortest walk the plan may pick, as a multiple of sim.duration",
                           positive(), [](auto& c) -> auto& { return c.ocp.tf_min_ratio; }));
  out.push_back(scalar_key("ocp.free_tf_min_ratio", "-",
                           "free legs, time_weighted and min_time: shortest walk the plan may pick, as a multiple of "
                           "sim.duration (ocp.tf_min_ratio is the scripted legs')",
                           positive(), [](auto& c) -> auto& { return c.ocp.free_tf_min_ratio; }));
  out.push_back(scalar_key("ocp.tf_max_ratio", "-",
                           "time_weighted, min_time: longest walk the plan may pick, as a multiple of sim.duration",
                           positive(), [](auto& c) -> auto& { return c.ocp.tf_max_ratio; }));
  out.push_back(scalar_key("ocp.min_time_step", "-",
                           "min_time: largest step of the lower bound on t_f per solve, as a multiple of sim.duration "
                           "(the bound goes down from sim.duration to ocp.tf_min_ratio, each solve from the last; "
                           "at most 100 solves)",
                           Range{0.01, 1.0, false, false, {}}, [](auto& c) -> auto& { return c.ocp.min_time_step; }));
  out.push_back(scalar_key("ocp.smoothing.penetration", "m", "optimizer's ground: softplus width of the penetration",
                           positive(), [](auto& c) -> auto& { return c.ocp.smoothing.penetration; }));
  out.push_back(scalar_key("ocp.smoothing.force", "N", "optimizer's ground: softplus width of max(0, normal force)",
                           positive(), [](auto& c) -> auto& { return c.ocp.smoothing.force; }));
  out.push_back(scalar_key("ocp.smoothing.edge", "m", "optimizer's ground: sigmoid width of the beam's edge",
                           positive(), [](auto& c) -> auto& { return c.ocp.smoothing.edge; }));
  out.push_back(scalar_key("ocp.smoothing.friction", "m/s", "optimizer's ground: eps of the friction's tanh(v/eps)",
                           positive(), [](auto& c) -> auto& { return c.ocp.smoothing.friction; }));
  out.push_back(solver_key("ocp.solver", "the offline plan's solves", [](auto& c) -> auto& { return c.ocp.solver; }));
  out.push_back(hessian_key("ocp.hessian", [](auto& c) -> auto& { return c.ocp.hessian; }));
  out.push_back(count_key("ocp.max_iterations",
                          "iteration limit of each of the plan's solves, on either solver (a solve handed to Ipopt "
                          "counts anew)",
                          1e6, [](auto& c) -> auto& { return c.ocp.max_iterations; }));
  out.push_back(count_key("ocp.free_max_iterations",
                          "free legs: iteration limit of each whole-body solve (the scripted-legs start keeps "
                          "ocp.max_iterations)",
                          1e6, [](auto& c) -> auto& { return c.ocp.free_max_iterations; }));
  out.push_back(scalar_key("ocp.tolerance", "-",
                           "Ipopt's tol for the plan's solves, on either solver (acceptable_tol is 10x)", positive(),
                           [](auto& c) -> auto& { return c.ocp.tolerance; }));
  out.push_back(count_key("ocp.threads", "threads for the plan's derivatives (1: the calling thread only)", 256,
                          [](auto& c) -> auto& { return c.ocp.threads; }));
  out.push_back(ipopt_options_key(
      "ocp.ipopt", "more Ipopt options for the plan's Ipopt solves (and each interior-point solve handed to Ipopt), "
      "name: value (checked against Ipopt's own list), applied last",
      {{"tol", "ocp.tolerance"}, {"max_iter", "ocp.max_iterations"}, {"hessian_approximation", "ocp.hessian"}},
      [](auto& c) -> auto& { return c.ocp.ipopt; }));

  out.push_back(weight_key<3>("mpc.Q_attitude", "1/rad^2",
                              "the receding horizon's ocp.Q_attitude (3 diagonal values or a 3x3 list)",
                              [](auto& c) -> auto& { return c.mpc.Q_attitude; }));
  out.push_back(weight_key<3>("mpc.Q_rate", "s^2/rad^2", "the receding horizon's ocp.Q_rate",
                              [](auto& c) -> auto& { return c.mpc.Q_rate; }));
  out.push_back(weight_key<4>("mpc.R_wrench", "1/N^2, 1/(N m)^2", "the receding horizon's ocp.R_wrench",
                              [](auto& c) -> auto& { return c.mpc.R_wrench; }));
  out.push_back(list_key(Kind::vec4, "mpc.R_rate", "s^2/N^2, s^2/(N m)^2",
                         "the receding horizon's ocp.R_rate (diagonal); 0: none", non_negative(),
                         [](auto& c) -> auto& { return c.mpc.R_rate; }));
  out.push_back(scalar_key("mpc.horizon", "s", "receding horizon length", positive(),
                           [](auto& c) -> auto& { return c.mpc.horizon; }));
  out.push_back(count_key("mpc.intervals", "collocation intervals over the horizon", 5000,
                          [](auto& c) -> auto& { return c.mpc.intervals; }));
  out.push_back(scalar_key("mpc.period", "s", "re-solve period, at least 1/sim.control_rate", positive(),
                           [](auto& c) -> auto& { return c.mpc.period; }));
  out.push_back(plan_start_key());
  out.push_back(scalar_key("mpc.feedback_scale", "-",
                           "PD feedback on the deviation from the plan between solves, as a multiple of pd.kp and "
                           "pd.kd (0: the plan's wrench alone)",
                           non_negative(), [](auto& c) -> auto& { return c.mpc.feedback_scale; }));
  out.push_back(scalar_key("mpc.full_range_tilt", "rad",
                           "|roll| or |pitch| of a solve's start state above which its EDF bounds are the whole budget "
                           "[0, ocp.force_budget], not ocp.force_margin inside it; 0: never",
                           Range{0.0, M_PI / 2, false, true, "pi/2"},
                           [](auto& c) -> auto& { return c.mpc.full_range_tilt; }));
  out.push_back(solver_key("mpc.solver", "every solve", [](auto& c) -> auto& { return c.mpc.solver; }));
  out.push_back(hessian_key("mpc.hessian", [](auto& c) -> auto& { return c.mpc.hessian; }));
  out.push_back(count_key("mpc.max_iterations",
                          "iteration limit per solve, on either solver (a solve handed to Ipopt counts anew)", 1e6,
                          [](auto& c) -> auto& { return c.mpc.max_iterations; }));
  out.push_back(scalar_key("mpc.tolerance", "-", "Ipopt's tol per solve, on either solver (acceptable_tol is 10x)",
                           positive(), [](auto& c) -> auto& { return c.mpc.tolerance; }));
  out.push_back(scalar_key("mpc.max_solve_time", "s", "time limit per solve: wall time on interior_point, the process's CPU time (all threads) on ipopt "
                           "(Ipopt's max_cpu_time); a slower solve falls back to PD",
                           positive(), [](auto& c) -> auto& { return c.mpc.max_solve_time; }));
  out.push_back(latency_key());
  out.push_back(scalar_key("mpc.deadline", "s",
                           "wall-clock limit of each solve with its prediction: a solve that reaches it is "
                           "stopped, counted in "
                           "deadline_misses, and the plan in force goes on; 0: none (the walk then does not "
                           "depend on the machine's speed)",
                           non_negative(), [](auto& c) -> auto& { return c.mpc.deadline; }));
  out.push_back(count_key("mpc.threads", "threads for each solve's derivatives (1: the calling thread only)", 256,
                          [](auto& c) -> auto& { return c.mpc.threads; }));
  out.push_back(ipopt_options_key(
      "mpc.ipopt", "more Ipopt options for every Ipopt solve (and each interior-point solve handed to Ipopt), "
      "name: value (checked against Ipopt's own list), applied last",
      {{"tol", "mpc.tolerance"},
       {"max_iter", "mpc.max_iterations"},
       {"hessian_approximation", "mpc.hessian"},
       {"max_cpu_time", "mpc.max_solve_time"}},
      [](auto& c) -> auto& { return c.mpc.ipopt; }));
}

}  // namespace hrom::io_detail
