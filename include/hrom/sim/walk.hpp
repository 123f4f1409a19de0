#pragma once
/// \file
/// The closed-loop narrow-path walk: RK4 over the HROM dynamics, the trot gait through
/// inverse kinematics into joint tracking, a thrust controller at its own rate,
/// logging, fall detection and metrics.
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>

#include "hrom/control/control_options.hpp"
#include "hrom/control/planned_walk.hpp"
#include "hrom/control/thrust_controller.hpp"
#include "hrom/core/dynamics.hpp"
#include "hrom/core/option_error.hpp"
#include "hrom/gait/trot_gait.hpp"
#include "hrom/sim/disturbance.hpp"
#include "hrom/sim/sim_options.hpp"

namespace hrom {

/// One logged instant of the walk (what a CSV row holds).
struct WalkSample {
  /// Simulated time [s].
  double t = 0.0;
  /// The state x (36) at t.
  State x = State::Zero();
  /// The gait's joint reference q_L_ref (12) at t: (phi [rad], gamma [rad], l [m]) per leg.
  JointVec<double> q_ref = JointVec<double>::Zero();
  DynamicsData data;  ///< feet (position, velocity), ground forces, contacts, thrust wrench
  /// The EDF forces [N] acting at t, FR HR FL HL: the command with ideal fans, the
  /// lagging fans' own forces with thrusters.time_constant > 0.
  Vec4<double> thrust_N = Vec4<double>::Zero();
  /// The controller's EDF force commands [N] held at t, FR HR FL HL.
  Vec4<double> thrust_cmd_N = Vec4<double>::Zero();
  /// The disturbance's wrench on the body held at t (disturbance.push and .wind): force
  /// [N] and torque about the CoM [N m], world axes; zero without one.
  Vec6<double> disturbance_W = Vec6<double>::Zero();
  /// The state (36) the controller was last handed (sensor noise and delay,
  /// disturbance.noise); x itself without them.
  State x_measured = State::Zero();
};

/// Why a walk stopped early: none (it did not), the CoM below fall.min_height above the
/// surface, |roll| or |pitch| past fall.max_roll / fall.max_pitch, no foot carried by a
/// surface for longer than fall.max_unsupported_time or a height fall while none is
/// (unsupported), the CoM more than fall.max_rise above where it started (rise), a
/// state that is not finite, or the pitch at the Z-Y-X Euler angles' singularity
/// (+-90 deg).
enum class FallReason { none, height, roll, pitch, unsupported, rise, not_finite, euler_singularity };
/// The reason's name as the summary writes it: "none", "height", "roll", "pitch",
/// "unsupported", "rise", "not_finite", "euler_singularity".
const char* to_string(FallReason r);

/// What a Walk measured over the whole walk (the summary line's metrics).
struct WalkResult {
  double duration_s = 0.0;       ///< simulated time reached [s]
  double distance_m = 0.0;       ///< forward CoM progress along x [m]
  /// distance_m / duration_s [m/s].
  double avg_speed_mps = 0.0;
  double lateral_drift_m = 0.0;  ///< final |y| of the CoM [m]
  /// Largest |roll| and |pitch| over the walk [deg].
  ///@{
  double max_abs_roll_deg = 0.0, max_abs_pitch_deg = 0.0;
  ///@}
  double rms_attitude_error_deg = 0.0;  ///< rotation angle from the level reference, RMS over control periods
  /// Largest EDF force commanded [N].
  double thrust_max_N = 0.0;
  /// Smallest EDF force commanded [N].
  double thrust_min_N = 0.0;
  /// EDF force commanded, averaged over the four fans and the control periods [N].
  double thrust_mean_N = 0.0;
  double thrust_saturated_fraction = 0.0;  ///< share of control periods whose wish was clipped
  /// How much the EDF forces acting move, sampled at each control period: the largest
  /// of the four fans' total variation sum |T(t_k+1) - T(t_k)| [N], and the 95th
  /// percentile over periods and fans of |T(t_k+1) - T(t_k)| / control period [N/s].
  ///@{
  double thrust_total_variation_N = 0.0, thrust_rate_p95_Nps = 0.0;
  ///@}
  /// Each fan's total variation, FR HR FL HL [N] (thrust_total_variation_N is the largest).
  ThrustVec<double> thrust_variation_per_fan_N = ThrustVec<double>::Zero();
  int feet_off_path = 0;  ///< stance phases in which a foot had no surface under it
  /// Whether the walk stopped at a fall (fall_reason says why).
  bool fell = false;
  /// Time of the fall [s] (0 when it did not fall).
  double fall_time_s = 0.0;
  /// Why it fell, FallReason::none when it did not.
  FallReason fall_reason = FallReason::none;
  /// The fall in words, with the numbers (empty when it did not fall).
  std::string fall_message;
  /// Wall-clock time of run_walk() [s].
  double wall_time_s = 0.0;
  /// Simulated over wall-clock time: above 1 is faster than real time.
  double realtime_factor = 0.0;
  /// RK4 steps taken.
  long steps = 0;
};

/// The state the walk starts from (36; joint rates zero), as `init.stance` says
/// (InitialStance): standing on the terrain by default, else init.* as configured.
/// Throws OptionError naming the key when the terrain stance is out of the legs' reach
/// (init.stance) or a configured foot has no surface under it (init.legs).
State initial_state(const WalkSetup& setup);

/// The trot of setup.gait from initial_state(setup) over setup.sim.duration, every foot
/// reference checked for reach (gait/trot_gait.hpp make_gait(); OptionError, key `gait`).
TrotGait make_gait(const WalkSetup& setup);

/// Where a walk's logged rows go: called at sim.output_rate and at the last instant.
using WalkSink = std::function<void(const WalkSample&)>;

/// One closed-loop walk, stepped by the caller or run to its end: RK4 steps of
/// setup.sim.dt, each followed by the fall checks; at each control period
/// (sim.control_rate) the support check, the gait's joint references, the controller's
/// command and the metrics; a row to the sink at each output period. Deterministic: the same setup gives the same rows bit for
/// bit, stepped or run. Holds a reference to the controller, which must outlive it.
class Walk {
 public:
  /// The walk of `setup` from initial_state(setup) with the trot make_gait(setup) (either
  /// may throw OptionError, naming the key), thrust from `controller`, rows to `on_sample`
  /// (may be empty).
  Walk(const WalkSetup& setup, ThrustController& controller, WalkSink on_sample = {});
  ~Walk();
  Walk(const Walk&) = delete;
  Walk& operator=(const Walk&) = delete;

  /// One RK4 step (with the control and output work due at its start). Returns false
  /// once the walk is over, at sim.duration or at a fall: then the last row has gone to
  /// the sink and result() is complete. Does nothing after that.
  bool step();
  /// Steps to the end; returns result().
  WalkResult run();

  /// Whether the walk is over.
  bool done() const;
  /// Simulated time [s] (steps() dt).
  double time() const;
  /// The state (36) at time().
  const State& state() const;
  /// RK4 steps taken.
  long steps() const;
  /// RK4 steps per control period (the controller runs at the steps that are multiples
  /// of it): round(1 / (sim.control_rate sim.dt)), at least 1.
  long steps_per_control_period() const;
  /// The trot the legs follow.
  const TrotGait& gait() const;
  /// The metrics: complete once done(); before, the running extremes and counts only.
  /// Its wall time runs from the construction to the end.
  const WalkResult& result() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Walk(setup, controller, on_sample).run(): the walk with `controller` for
/// setup.sim.duration, a row to `on_sample` at setup.sim.output_rate (and the last
/// instant, also at a fall).
WalkResult run_walk(const WalkSetup& setup, ThrustController& controller, const WalkSink& on_sample = {});

/// The walk as the thrust planners see it: setup's model and gait, initial_state(setup)
/// and setup.sim.duration.
PlannedWalk planned_walk(const WalkSetup& setup);

/// The walk of `setup` under PD thrust with `pd`'s gains, sampled every millisecond as
/// the optimizer's body states and the EDF wrench acting: the optimal plan's first guess.
/// Undisturbed, but with dead_fan in 0..3 (FR HR FL HL) that fan is off from
/// dead_from_s [s] on and PD knows it: the guess of a plan for that fault, whose
/// wrenches three fans can give.
BodyTrajectory pd_rollout(const WalkSetup& setup, const PdThrustOptions& pd, int dead_fan = -1,
                          double dead_from_s = 0.0);

/// `setup` (a WalkSetup, or anything built on one such as a Config) with its gait
/// stretched so that the walk lasts t_f [s] instead of sim.duration: the same steps,
/// sigma = sim.duration / t_f times as fast (stretch_gait()). An optimal plan with a free
/// t_f is simulated on it.
template <class Setup>
Setup stretch_walk(Setup setup, double t_f) {
  static_assert(std::is_base_of<WalkSetup, Setup>::value, "stretch_walk needs a WalkSetup");
  setup.gait = stretch_gait(setup.gait, setup.sim.duration / t_f);
  setup.sim.duration = t_f;
  return setup;
}

}  // namespace hrom
