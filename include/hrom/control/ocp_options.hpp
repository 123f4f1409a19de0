#pragma once
/// \file
/// Options of the optimal thrust controllers (the config's `ocp` and `mpc` sections).
#include <cmath>
#include <limits>
#include <string>

#include "hrom/solvers/ipopt/option.hpp"
#include "hrom/core/smooth_ground.hpp"
#include "hrom/math/types.hpp"

namespace hrom {

/// How Ipopt gets the Hessian of the Lagrangian.
enum class OcpHessian {
  exact,          ///< exact, forward-over-forward AD through the dynamics
  gauss_newton,   ///< the cost's curvature only (solvers::HessianMode::gauss_newton)
  limited_memory,  ///< Ipopt's L-BFGS
  /// exact when t_f is free (the Gauss-Newton model lacks the defects' curvature in t_f,
  /// and Ipopt cycles on it), gauss_newton when t_f is fixed
  automatic
};
/// The mode's name as the config writes it: "exact", "gauss_newton", "limited_memory",
/// "auto".
inline const char* to_string(OcpHessian h) {
  switch (h) {
    case OcpHessian::exact: return "exact";
    case OcpHessian::gauss_newton: return "gauss_newton";
    case OcpHessian::limited_memory: return "limited_memory";
    case OcpHessian::automatic: return "auto";
  }
  return "?";
}

/// Which NLP solver runs the solves (`ocp.solver`, `mpc.solver`).
enum class OcpSolver {
  ipopt,          ///< Ipopt 3.11 with MUMPS (solvers::solve_nlp)
  /// hrom's interior point (solvers::InteriorPoint): Ipopt's algorithm without its
  /// restoration phase, on a supernodal sparse LDL^T, its symbolic analysis kept across solves
  interior_point
};
/// The solver's name as the config writes it: "ipopt", "interior_point".
inline const char* to_string(OcpSolver s) { return s == OcpSolver::ipopt ? "ipopt" : "interior_point"; }

/// What the offline plan optimizes (`ocp.objective`).
enum class OcpObjective {
  /// The paper's cost J below, with t_f fixed at sim.duration.
  tracking,
  /// J + time_weight t_f, with t_f free in [tf_min_ratio, tf_max_ratio] sim.duration.
  time_weighted,
  /// t_f + min_time_tracking_weight times J's running sum (no speed term), t_f free as
  /// above: the gait's steps in the least time, each EDF force within [force_margin,
  /// max_force - force_margin] (not the budget) and |roll|, |pitch| within max_roll,
  /// max_pitch at every knot.
  min_time
};
/// The objective's name as `ocp.objective` writes it: "tracking", "time_weighted",
/// "min_time".
inline const char* to_string(OcpObjective o) {
  switch (o) {
    case OcpObjective::tracking: return "tracking";
    case OcpObjective::time_weighted: return "time_weighted";
    case OcpObjective::min_time: return "min_time";
  }
  return "?";
}

/// What moves the legs in the offline plan (`ocp.legs`, docs/whole_body.md).
enum class OcpLegs {
  /// The gait's joint table, stretched with t_f: the plan chooses the EDF wrench only.
  scripted,
  /// The whole-body plan: joint accelerations and EDF forces at every knot, the trot's
  /// contact schedule kept as bounds on the feet.
  free
};
/// The name as `ocp.legs` writes it: "scripted", "free".
inline const char* to_string(OcpLegs l) { return l == OcpLegs::scripted ? "scripted" : "free"; }

/// The thrust problem (docs/model.md §11) and the offline plan of the whole walk.
///   J = sum_knots [ e^T Q e + w^T Q_rate w + u^T R u ] + w_v ((x_N - x_0) / t_f - v_ref)^2
/// with e the attitude error from the rotation matrix (rotations.hpp: attitude_error,
/// against the level reference), w the body rates, u = (f_z, m_x, m_y, m_z) and v_ref
/// the gait's velocity reference.
struct ThrustOcpOptions {
  Mat3<double> Q_attitude = Mat3<double>(Vec3<double>(3e4, 6e4, 6e4).asDiagonal());  ///< [1/rad^2]
  Mat3<double> Q_rate = Mat3<double>(Vec3<double>(20.0, 20.0, 2.0).asDiagonal());   ///< [s^2/rad^2]
  Mat4<double> R_wrench =
      Mat4<double>(Vec4<double>(1e-3, 0.1, 0.1, 0.1).asDiagonal());  ///< [1/N^2, 1/(N m)^2]
  /// Diagonal weight of the wrench's rate of change (f_z, m_x, m_y, m_z): the cost
  /// integral of u_dot^T diag(R_rate) u_dot (collocation::ProblemData::control_rate_weight)
  /// [s^2/N^2, s^2/(N m)^2]; all zero: no such cost.
  Vec4<double> R_rate = Vec4<double>::Zero();
  double speed_weight = 100.0;  ///< w_v [s^2/m^2]
  /// Headroom the plan leaves at both ends of each EDF's range [N]: the plan keeps
  /// every force in [margin, max_force - margin], so the tracking feedback on top of it
  /// is not clipped by the EDF bounds.
  double force_margin = 0.3;
  /// Thrust budget of the optimal controllers: each EDF force at most this [N], plan and
  /// feedback together (the plan keeps force_margin below it, and below max_force). The
  /// default is the PD walk's peak (3.96 N), so the comparison is at equal peak thrust.
  double force_budget = 3.9;
  /// Intervals of the offline plan over the whole walk.
  int intervals = 175;
  /// What the offline plan optimizes.
  OcpObjective objective = OcpObjective::tracking;
  /// Price on the walk's duration under time_weighted [cost per s]. The default puts the
  /// optimum near sim.duration on the default walk, where the tracking cost falls by about
  /// 10 per second of t_f.
  double time_weight = 10.0;
  /// Weight of the tracking cost J under min_time (the time itself has weight 1 per s).
  double min_time_tracking_weight = 0.01;
  /// Attitude bounds of min_time at every knot [rad].
  ///@{
  double max_roll = 5.0 * M_PI / 180.0, max_pitch = 5.0 * M_PI / 180.0;
  ///@}
  /// Bounds on the walk's duration t_f as multiples of sim.duration under time_weighted
  /// and min_time: the gait stretches with t_f (its steps stay, its swing and pause times
  /// scale), so the optimizer picks the walking speed. From the PD guess the default walk
  /// converges within 0.9..1.1 and not within 0.5..1.5 (docs/controllers.md).
  ///@{
  double tf_min_ratio = 0.9, tf_max_ratio = 1.1;
  ///@}
  /// The lower bound of t_f / sim.duration for the free legs (ocp.legs = free), in place
  /// of tf_min_ratio: their min_time is held by the robot's limits (docs/whole_body.md),
  /// so the bound lies below where those limits hold it.
  double free_tf_min_ratio = 0.15;
  /// min_time: the largest step of the lower bound on t_f per solve, as a multiple of
  /// sim.duration; the bound goes down from sim.duration to tf_min_ratio in
  /// min_time_steps() solves, each started from the last (optimal_thrust.hpp).
  double min_time_step = 0.1;
  GroundSmoothing smoothing;  ///< the optimizer's contact model (the simulator keeps its own)
  /// What moves the legs (docs/whole_body.md).
  OcpLegs legs = OcpLegs::scripted;
  /// Free legs: the limits on the feet (docs/whole_body.md, "Limits").
  ///@{
  /// A stance foot stays this far inside the beam's edges [m].
  double edge_margin = 0.002;
  /// A swing foot is at least this high above the top face over the middle half of its swing [m].
  double swing_clearance = 0.01;
  /// The body's height stays within this of its start [m].
  double max_height_change = 0.05;
  /// A stance foot's world x and y speeds are at most this [m/s].
  double max_slip_speed = 0.01;
  /// A stance foot is at most this far above the top face [m] ...
  double stance_lift = 0.001;
  /// ... and any foot at most this far below it [m].
  double max_sink = 0.01;
  ///@}
  /// Free legs: weight on the joint accelerations u_L in the running cost
  /// [s^4/rad^2 and s^4/m^2 per knot].
  double joint_acceleration_weight = 1e-5;
  /// auto by default: Gauss-Newton for a fixed t_f (from the PD guess the exact Hessian is
  /// indefinite far from the optimum and Ipopt stalls, docs/controllers.md), exact for a
  /// free one.
  OcpHessian hessian = OcpHessian::automatic;
  /// The NLP solver of the plan's solves (docs/controllers.md, "The solver").
  OcpSolver solver = OcpSolver::ipopt;
  /// Ipopt's iteration limit for the plan.
  int max_iterations = 300;
  /// Ipopt's iteration limit for each of the whole-body plan's solves (ocp.legs = free):
  /// ten times the scripted plan's size; the default walk's whole-body solves each take
  /// a few hundred.
  int free_max_iterations = 1000;
  double tolerance = 1e-6;  ///< Ipopt tol
  /// Threads for the transcription's per-point derivatives (Transcription::set_threads).
  int threads = 2;
  /// More Ipopt options for the plan's solve (`ocp.ipopt`), applied last. Not those that
  /// have keys above (tol, max_iter, hessian_approximation).
  solvers::IpoptOptions ipopt;
};

/// Where each receding-horizon plan starts its wrench (`mpc.plan_start`).
enum class PlanStart {
  /// At the feedforward wrench in force when the solve starts (the previous plan's at
  /// that instant): consecutive plans join without a jump in the command.
  joined,
  /// Wherever the solve puts it (the first solve, and after a fallback to PD, always).
  free
};
/// The name as `mpc.plan_start` writes it: "joined", "free".
inline const char* to_string(PlanStart p) { return p == PlanStart::joined ? "joined" : "free"; }

/// When a receding-horizon solve's plan takes over (`mpc.latency`).
enum class MpcLatency {
  /// At the instant its state was read: the solve takes no time in the walk.
  none,
  /// MpcOptions::latency_s after it; the solve starts from the state predicted then.
  fixed,
  /// After the wall time of the solve and of its prediction, or later: it starts from
  /// the state predicted one previous such time ahead, rounded up to whole knot
  /// intervals, and takes over there (or when it ends, if later).
  measured
};

/// The receding-horizon controller: the problem of ThrustOcpOptions with its own
/// weights, re-solved every period (docs/controllers.md, "mpc" and "Tuning").
struct MpcOptions {
  Mat3<double> Q_attitude = Mat3<double>(Vec3<double>(3e4, 5e4, 5e4).asDiagonal());  ///< [1/rad^2]
  Mat3<double> Q_rate = Mat3<double>(Vec3<double>(20.0, 20.0, 2.0).asDiagonal());   ///< [s^2/rad^2]
  Mat4<double> R_wrench =
      Mat4<double>(Vec4<double>(1e-3, 0.1, 0.1, 0.1).asDiagonal());  ///< [1/N^2, 1/(N m)^2]
  /// The receding horizon's ThrustOcpOptions::R_rate [s^2/N^2, s^2/(N m)^2]: with the
  /// joined plans and the light feedback below, it keeps the fans' travel within twice
  /// PD's (docs/controllers.md, "How busy the fans are").
  Vec4<double> R_rate = Vec4<double>(1e-3, 1e-2, 1e-2, 1e-2);
  /// [s]: with `intervals` 25 the knots are 10 ms apart, so that a period of 10 or 20 ms
  /// keeps every warm start an exact shift (docs/controllers.md, "Real time").
  double horizon = 0.25;
  /// Collocation intervals over the horizon.
  int intervals = 25;
  double period = 0.02;  ///< re-solve every period [s]; the plan is tracked in between
  /// Where each plan after the first starts its wrench.
  PlanStart plan_start = PlanStart::joined;
  /// Scale of the PD feedback on the deviation from the plan between solves, times
  /// pd.kp and pd.kd (0: the plan's wrench alone, the solves being the feedback) [-].
  double feedback_scale = 0.25;
  /// Tilt (|roll| or |pitch| of the state a solve starts from) above which that solve
  /// bounds each EDF force to the whole budget [0, min(max_force, ocp.force_budget)]
  /// instead of ocp.force_margin inside it: past it the plan needs the fans' whole range
  /// to bring the body back, more than the tracking feedback needs headroom
  /// (docs/disturbances.md, "After a push") [rad]; 0: never. The default lies above the
  /// default walk's largest tilt (0.23 deg), so that walk keeps the margin throughout.
  double full_range_tilt = 0.3 * M_PI / 180.0;
  /// The NLP solver of every solve: hrom's interior point, which analyses the KKT
  /// matrix once for the whole walk (docs/controllers.md, "The solver").
  OcpSolver solver = OcpSolver::interior_point;
  /// How Ipopt gets the Hessian of each solve.
  OcpHessian hessian = OcpHessian::gauss_newton;
  /// The iteration limit per solve. A warm solve takes a few; the limit is for the rare
  /// hard solve of a stiffer model (docs/controllers.md, "The solver").
  int max_iterations = 150;
  double tolerance = 0.1;  ///< Ipopt tol (acceptable_tol is 10x)
  /// The time limit per solve [s]: wall time on the interior point, the process's CPU
  /// time (all threads) on Ipopt (its max_cpu_time); a solve that needs longer falls
  /// back to PD.
  double max_solve_time = 0.5;
  /// When each plan takes over from the one before (docs/controllers.md, "Real time").
  MpcLatency latency = MpcLatency::none;
  /// The latency under MpcLatency::fixed [s].
  double latency_s = 0.0;
  /// Wall-clock limit of each solve with its prediction [s]: a solve that reaches it is
  /// stopped and counted late, and the previous plan stays in force (not PD). 0: none. A
  /// deadline makes the walk depend on the machine's speed.
  double deadline = 0.0;
  /// Threads for the per-point derivatives of each solve (Transcription::set_threads).
  int threads = 2;
  /// More Ipopt options for every Ipopt solve (`mpc.ipopt`; the interior point does not
  /// read them), applied after the measured ones of mpc_ipopt_options(). Not those that have keys above (tol, max_iter,
  /// hessian_approximation, max_cpu_time).
  solvers::IpoptOptions ipopt;
};

/// The receding horizon's problem: `ocp` with the weights of `mpc`.
inline ThrustOcpOptions receding_problem_options(ThrustOcpOptions ocp, const MpcOptions& mpc) {
  ocp.objective = OcpObjective::tracking;  // ocp.objective is the offline plan's: a horizon's t_f is fixed
  ocp.Q_attitude = mpc.Q_attitude;
  ocp.Q_rate = mpc.Q_rate;
  ocp.R_wrench = mpc.R_wrench;
  ocp.R_rate = mpc.R_rate;
  return ocp;
}

}  // namespace hrom
