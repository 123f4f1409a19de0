#pragma once
/// The closed-loop narrow-path walk: RK4 over the HROM dynamics, the trot gait through
/// inverse kinematics into joint tracking, a thrust controller at its own rate,
/// logging, fall detection and metrics.
#include <array>
#include <functional>
#include <string>

#include "hrom/control/thrust_controller.hpp"
#include "hrom/core/dynamics.hpp"
#include "hrom/gait/trot_gait.hpp"
#include "hrom/io/config.hpp"

namespace hrom {

/// One logged instant of the walk (what a CSV row holds).
struct WalkSample {
  double t = 0.0;
  State x = State::Zero();
  JointVec<double> q_ref = JointVec<double>::Zero();
  DynamicsData data;  ///< feet (position, velocity), ground forces, contacts, thrust wrench
  Vec4<double> thrust_N = Vec4<double>::Zero();
};

enum class FallReason { none, height, roll, pitch, not_finite, euler_singularity };
const char* to_string(FallReason r);

struct WalkResult {
  double duration_s = 0.0;       ///< simulated time reached [s]
  double distance_m = 0.0;       ///< forward CoM progress along x [m]
  double avg_speed_mps = 0.0;
  double lateral_drift_m = 0.0;  ///< final |y| of the CoM [m]
  double max_abs_roll_deg = 0.0, max_abs_pitch_deg = 0.0;
  double rms_attitude_error_deg = 0.0;  ///< rotation angle from the level reference, RMS over control periods
  double thrust_max_N = 0.0;
  double thrust_min_N = 0.0;
  double thrust_saturated_fraction = 0.0;  ///< share of control periods whose wish was clipped
  int feet_off_path = 0;  ///< stance phases in which a foot had no surface under it
  bool fell = false;
  double fall_time_s = 0.0;
  FallReason fall_reason = FallReason::none;
  std::string fall_message;
  double wall_time_s = 0.0;
  double realtime_factor = 0.0;
  long steps = 0;
};

/// The state the config's `init.*` describes (joint rates zero).
State initial_state(const Config& cfg);

/// The trot for this config, with every foot reference checked for reach over the
/// whole walk: throws ConfigError (key `gait`) naming the leg, time and reason when
/// the legs cannot follow it.
TrotGait make_gait(const Config& cfg);

/// Run the walk with `controller` for cfg.sim.duration; `on_sample` receives a row at
/// cfg.sim.output_rate (and the last instant, also at a fall). Deterministic: the same
/// config gives the same samples bit for bit.
WalkResult run_walk(const Config& cfg, ThrustController& controller,
                    const std::function<void(const WalkSample&)>& on_sample = {});

}  // namespace hrom
