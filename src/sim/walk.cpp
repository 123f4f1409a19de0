#include "hrom/sim/walk.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <vector>

#include "hrom/control/joint_tracking.hpp"
#include "hrom/control/pd_thrust.hpp"
#include "fast_dynamics.hpp"
#include "hrom/integrators/rk4.hpp"

namespace hrom {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;
/// Pitch where E(Phi) is numerically singular: within 1e-3 rad of +-90 deg (pitch is
/// integrated continuously, so it reaches this band before it could wrap).
constexpr double kSingularPitch = 0.5 * M_PI - 1e-3;

/// Number of RK4 steps in one period of a rate [Hz], at least one.
long steps_per_period(double rate_hz, double dt) {
  return std::max(1L, std::lround(1.0 / (rate_hz * dt)));
}

/// Why the state counts as fallen, or FallReason::none; z_start is the CoM's initial height [m].
FallReason check_fall(const WalkSetup& setup, const State& x, double z_start, std::string& msg) {
  // (x * 0).sum() is 0 exactly when every entry is finite: x.allFinite(), vectorized.
  const bool finite = (x.array() * 0.0).sum() == 0.0;
  if (finite && std::abs(x(4)) < kSingularPitch && x(2) - setup.model.terrain.height >= setup.fall.min_height &&
      std::abs(x(5)) <= setup.fall.max_roll && std::abs(x(4)) <= setup.fall.max_pitch &&
      x(2) - z_start <= setup.fall.max_rise)
    return FallReason::none;  // the common case, without building any message
  std::ostringstream os;
  if (!finite) {
    msg = "the state is not finite (NaN or Inf)";
    return FallReason::not_finite;
  }
  const double pitch = x(4), roll = x(5);
  if (std::abs(pitch) >= kSingularPitch) {
    os << "pitch " << pitch * kRadToDeg << " deg is at the Z-Y-X Euler singularity (+-90 deg)";
    msg = os.str();
    return FallReason::euler_singularity;
  }
  const double height = x(2) - setup.model.terrain.height;
  if (height < setup.fall.min_height) {
    os << "CoM height " << height << " m above the surface is below fall.min_height " << setup.fall.min_height
       << " m";
    msg = os.str();
    return FallReason::height;
  }
  if (std::abs(roll) > setup.fall.max_roll) {
    os << "|roll| " << std::abs(roll) * kRadToDeg << " deg passed fall.max_roll "
       << setup.fall.max_roll * kRadToDeg << " deg";
    msg = os.str();
    return FallReason::roll;
  }
  if (std::abs(pitch) > setup.fall.max_pitch) {
    os << "|pitch| " << std::abs(pitch) * kRadToDeg << " deg passed fall.max_pitch "
       << setup.fall.max_pitch * kRadToDeg << " deg";
    msg = os.str();
    return FallReason::pitch;
  }
  if (x(2) - z_start > setup.fall.max_rise) {
    os << "CoM rose " << x(2) - z_start << " m above its initial height, more than fall.max_rise "
       << setup.fall.max_rise << " m";
    msg = os.str();
    return FallReason::rise;
  }
  return FallReason::none;
}

/// Whether a foot at p_W (four, world [m]) is carried by a top face of the terrain
/// (ContactFace::top).
bool supported(const Model& model, const std::array<Vec3<double>, 4>& p_W) {
  for (const Vec3<double>& p : p_W)
    if (model.terrain.contact_face(p(0), p(1), p(2)) == ContactFace::top) return true;
  return false;
}

}  // namespace

const char* to_string(FallReason r) {
  switch (r) {
    case FallReason::none: return "none";
    case FallReason::height: return "height";
    case FallReason::roll: return "roll";
    case FallReason::pitch: return "pitch";
    case FallReason::unsupported: return "unsupported";
    case FallReason::rise: return "rise";
    case FallReason::not_finite: return "not_finite";
    case FallReason::euler_singularity: return "euler_singularity";
  }
  return "?";
}

TrotGait make_gait(const WalkSetup& setup) {
  return make_gait(setup.model, setup.gait, initial_state(setup), setup.sim.duration);
}

PlannedWalk planned_walk(const WalkSetup& setup) {
  PlannedWalk w;
  w.model = setup.model;
  w.gait = setup.gait;
  w.x0 = initial_state(setup);
  w.duration = setup.sim.duration;
  return w;
}

BodyTrajectory pd_rollout(const WalkSetup& setup, const PdThrustOptions& pd_options, int dead_fan,
                          double dead_from_s) {
  WalkSetup s = setup;
  s.sim.output_rate = 1000.0;
  s.disturbance = DisturbanceOptions{};  // the planner's guess: its own model, undisturbed
  PdThrust pd(setup.model, pd_options);
  if (dead_fan >= 0) {
    s.disturbance.fault.mode = FanFaultMode::off;
    s.disturbance.fault.fan = dead_fan;
    s.disturbance.fault.start = dead_from_s;
    s.disturbance.fault.known = true;
    pd.set_fan_outage(dead_fan, dead_from_s);
  }
  const Mat4<double> A = setup.model.thrusters.allocation_matrix();
  std::vector<double> ts;
  std::vector<ThrustOcpState> xs;
  std::vector<Vec4<double>> us;
  (void)run_walk(s, pd, [&](const WalkSample& sample) {
    if (!ts.empty() && sample.t <= ts.back()) return;  // the last instant can repeat a row's
    ts.push_back(sample.t);
    xs.push_back(ocp_state(sample.x));
    us.push_back(A * sample.thrust_N);
  });
  const Eigen::Index K = static_cast<Eigen::Index>(ts.size());
  BodyTrajectory r;
  r.times.resize(K);
  r.states.resize(13, K);
  r.wrenches.resize(4, K);
  for (Eigen::Index k = 0; k < K; ++k) {
    r.times(k) = ts[static_cast<std::size_t>(k)];
    r.states.col(k) = xs[static_cast<std::size_t>(k)];
    r.wrenches.col(k) = us[static_cast<std::size_t>(k)];
  }
  return r;
}

/// The walk's state between steps: what run_walk() held in locals, so that step() can
/// return after each RK4 step.
struct Walk::Impl {
  using LaggedState = Eigen::Matrix<double, StateLayout::nx + StateLayout::n_thrusters, 1>;

  Impl(const WalkSetup& s, ThrustController& c, WalkSink sink)
      : wall_start(std::chrono::steady_clock::now()),
        setup(s),
        model(setup.model),
        controller(c),
        on_sample(std::move(sink)),
        x(initial_state(setup)),
        gait(make_gait(model, setup.gait, x, setup.sim.duration)),
        dt(setup.sim.dt),
        n_steps(std::lround(setup.sim.duration / dt)),
        control_every(steps_per_period(setup.sim.control_rate, dt)),
        output_every(steps_per_period(setup.sim.output_rate, dt)),
        x_start(x(0)),
        z_start(x(2)),
        check_support(model.terrain.type != TerrainType::none),
        fast(model),
        thrust_load(fast.thrust(cmd.forces_N)),
        fan_lag(model.thrusters.has_lag()),
        dist(setup.disturbance, model, setup.sim.control_rate, setup.sim.seed),
        external_force(setup.disturbance.external_force()),
        noisy(setup.disturbance.noise.on()),
        remap_fans(setup.disturbance.fault.on() || setup.disturbance.mismatch.edf_gain_scale != 1.0),
        fault_pending(setup.disturbance.fault.on()) {
    fan_rates.reserve(static_cast<std::size_t>(4 * (n_steps / control_every + 1)));
    res.thrust_min_N = std::numeric_limits<double>::infinity();
  }

  /// The joint references of the control period as flat 12-vectors (from refs), so that
  /// the joint inputs are one vectorized expression.
  void set_refs() {
    for (int i = 0; i < 4; ++i) {
      r_q.segment<3>(3 * i) = refs.ref[i].q;
      r_qd.segment<3>(3 * i) = refs.ref[i].q_dot;
      r_qdd.segment<3>(3 * i) = refs.ref[i].q_ddot;
    }
  }
  /// joint_accelerations(setup.joints, s, refs.at(t)), with the references' Taylor
  /// polynomial (JointReferenceWindow::at) as an expression: the same numbers, no
  /// 12-vector temporaries.
  LegInputVec<double> joint_inputs(double t, const State& s) const {
    const double ds = t - refs.t0, hs2 = 0.5 * ds * ds;
    return joint_accelerations(setup.joints, s, r_q + ds * r_qd + hs2 * r_qdd, r_qd + ds * r_qdd, r_qdd);
  }

  /// Stance feet (at p_W, world [m]) with no surface under them, once per stance phase;
  /// checked at every control period, so that the count does not depend on the CSV's rate.
  void count_feet_off_path(double t, const std::array<Vec3<double>, 4>& p_W) {
    for (int i = 0; i < 4; ++i) {
      const GaitSegment* seg = &gait.segment(i, t);
      if (!seg->stance) continue;
      if (seg != seg_seen[i]) { seg_seen[i] = seg; seg_flagged[i] = false; }
      const Vec3<double>& p = p_W[static_cast<std::size_t>(i)];
      if (!seg_flagged[i] && !model.terrain.has_surface(p(0), p(1))) {
        seg_flagged[i] = true;
        ++res.feet_off_path;
      }
    }
  }

  /// The logged row at t: the reference dynamics with every output filled in (nothing
  /// without a sink to take it).
  void emit(double t) {
    if (!on_sample) return;
    WalkSample s;
    s.t = t;
    s.x = x;
    JointVec<double> qd, qdd;
    refs.at(t, s.q_ref, qd, qdd);
    State xd;
    const LegInputVec<double> u_L = joint_accelerations(setup.joints, x, s.q_ref, qd, qdd);
    dynamics(model, x, u_L, T_fans, xd, &s.data);
    s.thrust_N = T_fans;
    s.thrust_cmd_N = cmd.forces_N;
    if (external_force) {
      s.disturbance_W.head<3>() = dist.force_W();
      s.disturbance_W.tail<3>() = dist.torque_about_com_W(s.data.R_WB);
    }
    s.x_measured = noisy ? dist.measured() : x;
    on_sample(s);
  }

  /// The control period's work at t: support, feet off the path, the joint references,
  /// the fans' variation and the controller's new command. False at an unsupported fall.
  bool control(double t) {
    const Mat3<double> R = rotation_zyx<double>(euler(x));
    if (check_support) {
      std::array<Vec3<double>, 4> feet_W;
      for (int i = 0; i < 4; ++i) feet_W[static_cast<std::size_t>(i)] = foot_position_W(model, x, R, i);
      supported_now = supported(model, feet_W);
      if (supported_now) {
        t_supported = t;
      } else if (t - t_supported > setup.fall.max_unsupported_time) {
        std::ostringstream os;
        os << "no foot on a surface for " << t - t_supported << " s, more than fall.max_unsupported_time "
           << setup.fall.max_unsupported_time << " s";
        res.fell = true;
        res.fall_reason = FallReason::unsupported;
        res.fall_time_s = t;
        res.fall_message = os.str();
        return false;
      }
      count_feet_off_path(t, feet_W);
    }
    refs.update(gait, t);
    JointVec<double> q, qd, qdd;
    if (controller.joint_references(t, q, qd, qdd)) {
      // The controller plans the legs: its references, held as the window's expansion.
      for (int i = 0; i < 4; ++i) {
        refs.ref[i].q = q.segment<3>(3 * i);
        refs.ref[i].q_dot = qd.segment<3>(3 * i);
        refs.ref[i].q_ddot = qdd.segment<3>(3 * i);
      }
    }
    set_refs();
    if (n_control > 0) {
      const ThrustVec<double> step = (T_fans - T_last_control).cwiseAbs();
      fan_variation += step;
      for (int i = 0; i < 4; ++i) fan_rates.push_back(step(i) * setup.sim.control_rate);
    }
    T_last_control = T_fans;
    cmd = controller.compute(noisy ? dist.measure(x) : x, t);
    fan_target = remap_fans ? dist.fan_targets(cmd.forces_N, t) : cmd.forces_N;
    if (!fan_lag) {
      T_fans = fan_target;
      thrust_load = fast.thrust(fan_target);
    } else if (k == 0) {
      T_fans = fan_target;
      x_fans << x, T_fans;
    }
    ++n_control;
    if (cmd.saturated) ++n_saturated;
    res.thrust_max_N = std::max(res.thrust_max_N, cmd.forces_N.maxCoeff());
    res.thrust_min_N = std::min(res.thrust_min_N, cmd.forces_N.minCoeff());
    thrust_sum_N += cmd.forces_N.sum();
    const double c = std::clamp(0.5 * (R.trace() - 1.0), -1.0, 1.0);
    const double angle = std::acos(c);
    sum_err2 += angle * angle;
    return true;
  }

  /// Step k from t = k dt to (k + 1) dt. False when the walk stopped (a fall).
  bool advance() {
    const double t = k * dt;
    if (to_control-- == 0) {
      to_control = control_every - 1;
      if (!control(t)) return false;
    }
    if (fault_pending && dist.fault_active(t)) {
      // The fault starts at the first step from its time on, between control periods too.
      fault_pending = false;
      fan_target = dist.fan_targets(cmd.forces_N, t);
      if (!fan_lag) {
        T_fans = fan_target;
        thrust_load = fast.thrust(fan_target);
      }
    }
    if (external_force) dist.begin_step(t, dt);
    if (to_output-- == 0) {
      to_output = output_every - 1;
      emit(t);
    }
    res.max_abs_roll_deg = std::max(res.max_abs_roll_deg, std::abs(x(5)) * kRadToDeg);
    res.max_abs_pitch_deg = std::max(res.max_abs_pitch_deg, std::abs(x(4)) * kRadToDeg);

    trig.new_step();
    if (fan_lag) {
      // The fans' forces are four more states, integrated by the same RK4 step as the
      // body (docs/model.md §5); they started at the first command, as fans already
      // spinning at it.
      auto f_fans = [this](const LaggedState& xa, double tau, LaggedState& xad) {
        const State s = xa.head<StateLayout::nx>();
        const ThrustVec<double> T = xa.tail<StateLayout::n_thrusters>();
        State sd;
        fast(s, joint_inputs(tau, s), fast.thrust(T), sd, trig.get(s));
        if (external_force) dist.add_accelerations(s, sd);
        xad.head<StateLayout::nx>() = sd;
        xad.tail<StateLayout::n_thrusters>() = fan_force_rates(model.thrusters, T, fan_target);
      };
      rk4_step(f_fans, t, dt, x_fans);
      x = x_fans.head<StateLayout::nx>();
      T_fans = x_fans.tail<StateLayout::n_thrusters>();
    } else if (external_force) {
      auto f = [this](const State& s, double tau, State& sd) {
        fast(s, joint_inputs(tau, s), thrust_load, sd, trig.get(s));
        dist.add_accelerations(s, sd);
      };
      rk4_step(f, t, dt, x);
    } else {
      auto f = [this](const State& s, double tau, State& sd) {
        fast(s, joint_inputs(tau, s), thrust_load, sd, trig.get(s));
      };
      rk4_step(f, t, dt, x);
    }
    ++k;

    std::string msg;
    FallReason why = check_fall(setup, x, z_start, msg);
    if (why == FallReason::height && check_support && !supported_now) {
      // Dropped with no foot on a surface (e.g. off the beam): that is the cause to name.
      std::ostringstream os;
      os << "no foot on a surface for " << k * dt - t_supported << " s, then " << msg;
      msg = os.str();
      why = FallReason::unsupported;
    }
    if (why != FallReason::none) {
      res.fell = true;
      res.fall_reason = why;
      res.fall_time_s = k * dt;
      res.fall_message = msg;
      return false;
    }
    return true;
  }

  /// The last row and the whole walk's metrics.
  void finish() {
    done = true;
    const double t_end = k * dt;
    if (x.allFinite()) emit(t_end);
    res.steps = k;
    res.duration_s = t_end;
    res.distance_m = x(0) - x_start;
    res.avg_speed_mps = t_end > 0 ? res.distance_m / t_end : 0.0;
    res.lateral_drift_m = std::abs(x(1));
    res.max_abs_roll_deg = std::max(res.max_abs_roll_deg, std::abs(x(5)) * kRadToDeg);
    res.max_abs_pitch_deg = std::max(res.max_abs_pitch_deg, std::abs(x(4)) * kRadToDeg);
    res.rms_attitude_error_deg = n_control ? std::sqrt(sum_err2 / n_control) * kRadToDeg : 0.0;
    res.thrust_saturated_fraction = n_control ? double(n_saturated) / n_control : 0.0;
    res.thrust_mean_N = n_control ? thrust_sum_N / (4.0 * n_control) : 0.0;
    res.thrust_total_variation_N = fan_variation.maxCoeff();
    res.thrust_variation_per_fan_N = fan_variation;
    if (!fan_rates.empty()) {
      // The sample's 95th percentile as the ceil(0.95 n)-th smallest value.
      const double n = static_cast<double>(fan_rates.size());
      const std::size_t i = std::min(fan_rates.size() - 1, static_cast<std::size_t>(std::ceil(0.95 * n)) - 1);
      std::nth_element(fan_rates.begin(), fan_rates.begin() + static_cast<std::ptrdiff_t>(i), fan_rates.end());
      res.thrust_rate_p95_Nps = fan_rates[i];
    }
    if (!std::isfinite(res.thrust_min_N)) res.thrust_min_N = 0.0;
    res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    res.realtime_factor = res.wall_time_s > 0 ? t_end / res.wall_time_s : 0.0;
  }

  std::chrono::steady_clock::time_point wall_start;
  WalkSetup setup;
  const Model& model;
  ThrustController& controller;
  WalkSink on_sample;
  State x;  // the state at k dt; the gait starts from it
  TrotGait gait;
  double dt;
  long n_steps, control_every, output_every;

  double x_start, z_start;
  bool check_support;                  // support is checked at each control period, where there is a surface
  double t_supported = 0.0;            // last control instant with a foot on a top face
  bool supported_now = true;           // at the last control instant
  JointReferenceWindow refs;
  ThrustCommand cmd;
  StageTrigCache trig;
  FastDynamics fast;
  FastDynamics::ThrustLoad thrust_load;
  JointVec<double> r_q, r_qd, r_qdd;
  bool fan_lag;
  LaggedState x_fans;
  ThrustVec<double> T_fans = ThrustVec<double>::Zero();  // the fans' forces, lag or not [N]
  Disturbance dist;
  bool external_force, noisy, remap_fans;  // which disturbances act (none: the plain path)
  bool fault_pending;                      // a fault set that has not started yet
  ThrustVec<double> fan_target = ThrustVec<double>::Zero();  // what the fans are driven to [N]

  WalkResult res;
  // The fans' forces at the control instants: their total variation and rates.
  ThrustVec<double> T_last_control = ThrustVec<double>::Zero(), fan_variation = ThrustVec<double>::Zero();
  std::vector<double> fan_rates;
  double sum_err2 = 0.0, thrust_sum_N = 0.0;
  long n_control = 0, n_saturated = 0;
  // Per leg: the reference segment last seen, and whether it was flagged off the path.
  std::array<const GaitSegment*, 4> seg_seen{};
  std::array<bool, 4> seg_flagged{};

  long k = 0;                          // steps taken
  long to_control = 0, to_output = 0;  // steps left to the next control / output sample (no k % n per step)
  bool done = false;
};

Walk::Walk(const WalkSetup& setup, ThrustController& controller, WalkSink on_sample)
    : impl_(std::make_unique<Impl>(setup, controller, std::move(on_sample))) {
  if (impl_->n_steps == 0) impl_->finish();
}

Walk::~Walk() = default;

bool Walk::step() {
  Impl& w = *impl_;
  if (w.done) return false;
  if (!w.advance() || w.k >= w.n_steps) {
    w.finish();
    return false;
  }
  return true;
}

WalkResult Walk::run() {
  while (step()) {
  }
  return impl_->res;
}

bool Walk::done() const { return impl_->done; }
double Walk::time() const { return impl_->k * impl_->dt; }
const State& Walk::state() const { return impl_->x; }
long Walk::steps() const { return impl_->k; }
long Walk::steps_per_control_period() const { return impl_->control_every; }
const TrotGait& Walk::gait() const { return impl_->gait; }
const WalkResult& Walk::result() const { return impl_->res; }

WalkResult run_walk(const WalkSetup& setup, ThrustController& controller, const WalkSink& on_sample) {
  return Walk(setup, controller, on_sample).run();
}

}  // namespace hrom
