#include "hrom/io/walk_output.hpp"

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
}

JsonLine walk_summary(const WalkResult& r, const std::string& controller) {
  JsonLine j;
  j.add("controller", controller)
      .add("duration_s", r.duration_s)
      .add("distance_m", r.distance_m)
      .add("avg_speed_mps", r.avg_speed_mps)
      .add("lateral_drift_m", r.lateral_drift_m)
      .add("max_abs_roll_deg", r.max_abs_roll_deg)
      .add("max_abs_pitch_deg", r.max_abs_pitch_deg)
      .add("rms_attitude_error_deg", r.rms_attitude_error_deg)
      .add("thrust_max_N", r.thrust_max_N)
      .add("thrust_min_N", r.thrust_min_N)
      .add("thrust_saturated_fraction", r.thrust_saturated_fraction)
      .add("feet_off_path", r.feet_off_path)
      .add("fell", r.fell);
  if (r.fell) {
    j.add("fall_time_s", r.fall_time_s).add("fall_reason", std::string(to_string(r.fall_reason)));
  } else {
    j.add_null("fall_time_s").add_null("fall_reason");
  }
  j.add("wall_time_s", r.wall_time_s).add("realtime_factor", r.realtime_factor).add("steps", r.steps);
  return j;
}

}  // namespace hrom
