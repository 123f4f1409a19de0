#include "hrom/io/walk_output.hpp"

#include <stdexcept>

namespace hrom {

const std::vector<std::string>& walk_csv_columns() {
  static const std::vector<std::string> cols = [] {
    std::vector<std::string> c = {"t",       "base_x",  "base_y",  "base_z",  "yaw",     "pitch",  "roll",
                                  "base_vx", "base_vy", "base_vz", "omega_x", "omega_y", "omega_z"};
    for (const char* leg : kLegNames)
      for (const char* q : {"phi", "gamma", "l", "phi_dot", "gamma_dot", "l_dot", "phi_ref", "gamma_ref", "l_ref",
                            "foot_x", "foot_y", "foot_z", "foot_vx", "foot_vy", "foot_vz", "grf_x", "grf_y",
                            "grf_z", "contact"})
        c.push_back(std::string(leg) + "_" + q);
    for (const char* leg : kLegNames) c.push_back(std::string("thrust_") + leg);
    for (const char* w : {"wrench_fx", "wrench_fy", "wrench_fz", "wrench_mx", "wrench_my", "wrench_mz"})
      c.push_back(w);
    for (const char* leg : kLegNames) c.push_back(std::string("thrust_cmd_") + leg);
    return c;
  }();
  return cols;
}

void walk_csv_values(const WalkSample& s, std::vector<double>& out) {
  out.clear();
  out.push_back(s.t);
  for (int i = 0; i < 3; ++i) out.push_back(s.x(StateLayout::p_W + i));
  for (int i = 0; i < 3; ++i) out.push_back(s.x(StateLayout::euler + i));
  for (int i = 0; i < 3; ++i) out.push_back(s.x(StateLayout::v_W + i));
  for (int i = 0; i < 3; ++i) out.push_back(s.x(StateLayout::w_B + i));
  for (int leg_i = 0; leg_i < kNumLegs; ++leg_i) {
    for (int j = 0; j < 3; ++j) out.push_back(leg(s.x, leg_i)(j));
    for (int j = 0; j < 3; ++j) out.push_back(leg_dot(s.x, leg_i)(j));
    for (int j = 0; j < 3; ++j) out.push_back(s.q_ref(3 * leg_i + j));
    for (int j = 0; j < 3; ++j) out.push_back(s.data.feet[leg_i].p_W(j));
    for (int j = 0; j < 3; ++j) out.push_back(s.data.feet[leg_i].v_W(j));
    for (int j = 0; j < 3; ++j) out.push_back(s.data.contacts[leg_i].force_W(j));
    out.push_back(s.data.contacts[leg_i].in_contact ? 1.0 : 0.0);
  }
  for (int i = 0; i < 4; ++i) out.push_back(s.thrust_N(i));
  for (int i = 0; i < 6; ++i) out.push_back(s.data.thrust_wrench_B(i));
  for (int i = 0; i < 4; ++i) out.push_back(s.thrust_cmd_N(i));
}

std::vector<std::string> walk_csv_columns(const DisturbanceOptions& d) {
  std::vector<std::string> c = walk_csv_columns();
  if (d.external_force())
    for (const char* n : {"dist_fx", "dist_fy", "dist_fz", "dist_mx", "dist_my", "dist_mz"}) c.push_back(n);
  if (d.noise.on())
    for (std::size_t i = 1; i < 13; ++i) c.push_back("meas_" + walk_csv_columns()[i]);
  return c;
}

void walk_csv_values(const WalkSample& s, const DisturbanceOptions& d, std::vector<double>& out) {
  walk_csv_values(s, out);
  if (d.external_force())
    for (int i = 0; i < 6; ++i) out.push_back(s.disturbance_W(i));
  if (d.noise.on())
    for (const int at : {StateLayout::p_W, StateLayout::euler, StateLayout::v_W, StateLayout::w_B})
      for (int i = 0; i < 3; ++i) out.push_back(s.x_measured(at + i));
}

namespace {
/// The summary's keys; those of the walk are null when `r` is null (a run stopped
/// before it walked), those of the optimizer when `opt` is.
JsonLine summary_line(const WalkResult* r, const std::string& controller, const OptimizerReport* opt,
                      const std::string& disturbances) {
  JsonLine j;
  j.add("controller", controller);
  const auto put = [&](const char* key, auto value_of) {
    if (r)
      j.add(key, value_of(*r));
    else
      j.add_null(key);
  };
  using W = WalkResult;
  put("duration_s", [](const W& w) { return w.duration_s; });
  put("distance_m", [](const W& w) { return w.distance_m; });
  put("avg_speed_mps", [](const W& w) { return w.avg_speed_mps; });
  put("lateral_drift_m", [](const W& w) { return w.lateral_drift_m; });
  put("max_abs_roll_deg", [](const W& w) { return w.max_abs_roll_deg; });
  put("max_abs_pitch_deg", [](const W& w) { return w.max_abs_pitch_deg; });
  put("rms_attitude_error_deg", [](const W& w) { return w.rms_attitude_error_deg; });
  put("thrust_max_N", [](const W& w) { return w.thrust_max_N; });
  put("thrust_min_N", [](const W& w) { return w.thrust_min_N; });
  put("thrust_mean_N", [](const W& w) { return w.thrust_mean_N; });
  put("thrust_saturated_fraction", [](const W& w) { return w.thrust_saturated_fraction; });
  put("thrust_total_variation_N", [](const W& w) { return w.thrust_total_variation_N; });
  put("thrust_total_variation_FR_N", [](const W& w) { return w.thrust_variation_per_fan_N(0); });
  put("thrust_total_variation_HR_N", [](const W& w) { return w.thrust_variation_per_fan_N(1); });
  put("thrust_total_variation_FL_N", [](const W& w) { return w.thrust_variation_per_fan_N(2); });
  put("thrust_total_variation_HL_N", [](const W& w) { return w.thrust_variation_per_fan_N(3); });
  put("thrust_rate_p95_Nps", [](const W& w) { return w.thrust_rate_p95_Nps; });
  put("feet_off_path", [](const W& w) { return w.feet_off_path; });
  put("fell", [](const W& w) { return w.fell; });
  if (r && r->fell) {
    j.add("fall_time_s", r->fall_time_s).add("fall_reason", std::string(to_string(r->fall_reason)));
  } else {
    j.add_null("fall_time_s").add_null("fall_reason");
  }
  put("wall_time_s", [](const W& w) { return w.wall_time_s; });
  put("realtime_factor", [](const W& w) { return w.realtime_factor; });
  put("steps", [](const W& w) { return w.steps; });
  if (opt) {
    j.add("solve_status", opt->solve_status)
        .add("solve_iterations", opt->solve_iterations)
        .add("t_f", opt->t_f)
        .add("solve_count", opt->solve_count)
        .add("solve_ms_median", opt->solve_ms_median)
        .add("solve_ms_p95", opt->solve_ms_p95)
        .add("solve_ms_max", opt->solve_ms_max)
        .add("fallback_count", opt->fallback_count);
    // Plan-to-walk deviation needs a walk; plan figures need a plan (the receding
    // horizon has no single one).
    if (r) {
      j.add("plan_tracking_error_deg", opt->plan_tracking_error_deg)
          .add("plan_tracking_rms_deg", opt->plan_tracking_rms_deg);
    } else {
      j.add_null("plan_tracking_error_deg").add_null("plan_tracking_rms_deg");
    }
    j.add("objective", opt->objective);
    if (!r || opt->active_constraints.empty()) {
      j.add_null("plan_distance_m").add_null("active_constraints");
    } else {
      j.add("plan_distance_m", opt->plan_distance_m).add("active_constraints", opt->active_constraints);
    }
    j.add("solve_ms_p99", opt->solve_ms_p99).add("deadline_misses", opt->deadline_misses);
  } else {
    for (const char* k : {"solve_status", "solve_iterations", "t_f", "solve_count", "solve_ms_median", "solve_ms_p95",
                          "solve_ms_max", "fallback_count", "plan_tracking_error_deg", "plan_tracking_rms_deg",
                          "objective", "plan_distance_m", "active_constraints", "solve_ms_p99", "deadline_misses"})
      j.add_null(k);
  }
  j.add("disturbances", disturbances);
  return j;
}
}  // namespace

JsonLine walk_summary(const WalkResult& r, const std::string& controller, const OptimizerReport* opt,
                      const std::string& disturbances) {
  return summary_line(&r, controller, opt, disturbances);
}

JsonLine plan_failure_summary(const std::string& controller, const OptimizerReport& failed,
                              const std::string& disturbances) {
  return summary_line(nullptr, controller, &failed, disturbances);
}

const std::vector<std::string>& plan_csv_columns(bool joints) {
  static const std::vector<std::string> body = {
      "solve",   "knot",    "t",       "base_x",    "base_y",    "base_z",    "yaw",       "pitch",
      "roll",    "base_vx", "base_vy", "base_vz",   "omega_x",   "omega_y",   "omega_z",   "sigma",
      "wrench_fz", "wrench_mx", "wrench_my", "wrench_mz", "thrust_FR", "thrust_HR", "thrust_FL", "thrust_HL",
      "t_f"};
  static const std::vector<std::string> with_joints = [] {
    std::vector<std::string> c = body;
    for (const char* leg : kLegNames)
      for (const char* q : {"phi", "gamma", "l"})
        for (const char* d : {"", "_dot", "_ddot"}) c.push_back(std::string(leg) + "_" + q + d);
    return c;
  }();
  return joints ? with_joints : body;
}

void plan_csv_values(int solve, const collocation::Solution& plan, const Eigen::MatrixXd& forces,
                     std::vector<double>& out, const collocation::Solution* joints) {
  if (joints && joints->states.cols() != plan.states.cols())
    throw std::invalid_argument("plan_csv_values: the joints' plan has " + std::to_string(joints->states.cols()) +
                                " knots, the plan " + std::to_string(plan.states.cols()));
  for (int j = 0; j <= plan.num_intervals(); ++j) {
    out.push_back(solve);
    out.push_back(j);
    out.push_back(plan.times(j));
    for (int i = 0; i < 13; ++i) out.push_back(plan.states(i, j));
    for (int i = 0; i < 4; ++i) out.push_back(plan.controls(i, j));
    for (int i = 0; i < 4; ++i) out.push_back(forces(i, j));
    out.push_back(plan.final_time);
    if (!joints) continue;
    for (int k = 0; k < 12; ++k) {
      out.push_back(joints->states(StateLayout::q_L + k, j));
      out.push_back(joints->states(StateLayout::qd_L + k, j));
      out.push_back(joints->controls(k, j));
    }
  }
}

void write_plan_rows(std::ostream& os, const CsvFormatter& fmt, int solve, const collocation::Solution& plan,
                     const Eigen::MatrixXd& forces, const collocation::Solution* joints) {
  std::vector<double> v;
  plan_csv_values(solve, plan, forces, v, joints);
  const std::size_t n = plan_csv_columns(joints != nullptr).size();
  std::string line;
  for (std::size_t row = 0; row < v.size() / n; ++row) {
    fmt.row(line, v.data() + row * n, n);
    os << line << '\n';
  }
}

const std::vector<std::string>& solves_csv_columns() {
  static const std::vector<std::string> cols = {"t",    "status",  "iterations", "wall_ms", "function_ms", "derivative_ms",
                                                "cost", "success", "read_t",     "applied_t", "late",       "predict_ms"};
  return cols;
}

void write_solve_rows(std::ostream& os, const CsvFormatter& fmt, const std::vector<SolveRecord>& solves) {
  std::string line;
  for (const SolveRecord& s : solves) {
    const double head[1] = {s.t};
    fmt.row(line, head, 1);
    os << line << ',' << s.status << ',' << s.iterations << ',';
    const double tail[4] = {s.wall_ms, s.function_ms, s.derivative_ms, s.cost};
    fmt.row(line, tail, 4);
    os << line << ',' << (s.success ? 1 : 0) << ',';
    const double times[2] = {s.read_t, s.applied_t};
    fmt.row(line, times, 2);
    os << line << ',' << (s.late ? 1 : 0) << ',';
    fmt.row(line, &s.predict_ms, 1);
    os << line << '\n';
  }
}

}  // namespace hrom
