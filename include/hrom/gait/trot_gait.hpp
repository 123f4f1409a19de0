#pragma once
/// \file
/// The narrow-path trot of the paper (Results section; docs/model.md §8, "two readings of the
/// gait"): diagonal pairs FR+HL and FL+HR in phase, the pairs out of phase, each
/// swing followed by a pause with all four feet down. Every foot's first swing
/// carries it from its neutral spot to the path's centre line; after that the swing
/// foot lifts, goes *outward* around the stance foot and comes back *inward* onto
/// the centre line. The body reference moves forward at a steady `velocity` all the
/// time (also through the pauses), stance feet stay fixed on the ground.
///
/// Timeline, with T_sw = swing_time and T_p = pause_time, cycle T_c = 2 (T_sw + T_p):
///   pair A (FR, HL) swings in [k T_c, k T_c + T_sw]
///   pair B (FL, HR) swings in [k T_c + T_sw + T_p, (k + 1) T_c - T_p]
/// Each stance lasts T_st = T_sw + 2 T_p and is centred under the hip.
///
/// Curves are degree-6 Bezier curves (7 control points), in *body axes relative to
/// the CoM* of a body that follows the reference (level, at its initial height,
/// x advancing at `velocity`). A stance foot is fixed on the ground, so in body axes
/// it moves back along a straight line; a swing foot follows the user's normalized
/// profiles (GaitOptions) between its ground lift-off and touch-down points.
#include <array>
#include <vector>

#include "hrom/core/kinematics.hpp"
#include "hrom/core/model.hpp"
#include "hrom/core/state.hpp"
#include "hrom/gait/bezier.hpp"
#include "hrom/gait/gait_options.hpp"

namespace hrom {

/// One piece of a foot's reference: a swing or a stance over [t_begin, t_end].
struct GaitSegment {
  /// Start and end time of the segment [s].
  ///@{
  double t_begin = 0.0, t_end = 0.0;
  ///@}
  /// Stance (the foot on the ground) or swing.
  bool stance = true;
  Bezier7 curve;  ///< in body axes relative to the CoM [m], parameter s = (t - t_begin) / duration
};

/// Foot reference at one time: body axes relative to the CoM.
struct FootReference {
  Vec3<double> p_B = Vec3<double>::Zero();  ///< [m]
  Vec3<double> v_B = Vec3<double>::Zero();  ///< [m/s]
  Vec3<double> a_B = Vec3<double>::Zero();  ///< [m/s^2]
  /// Whether the foot is in stance at that time.
  bool stance = true;
};

/// Joint reference of one leg: (phi, gamma, l) and its first two time derivatives.
struct JointReference {
  /// (phi [rad], gamma [rad], l [m]).
  Vec3<double> q = Vec3<double>::Zero();
  /// Its rate [rad/s, rad/s, m/s].
  Vec3<double> q_dot = Vec3<double>::Zero();
  /// Its second derivative [rad/s^2, rad/s^2, m/s^2].
  Vec3<double> q_ddot = Vec3<double>::Zero();
  /// ok, or which reach limit the foot reference breaks.
  IkStatus status = IkStatus::ok;
};

/// The narrow-path trot as foot and joint references over time (see the file comment).
class TrotGait {
 public:
  /// Builds the foot curves for [0, horizon] s. `feet0_B` are the feet at t = 0 in
  /// body axes relative to the CoM (from the initial leg joints); the stance feet's
  /// height in body axes is theirs. Throws std::invalid_argument for bad options.
  TrotGait(const GaitOptions& options, const Model& model, const std::array<Vec3<double>, 4>& feet0_B,
           double horizon);

  /// Foot reference of `leg` at time t [s]. Past the built segments the gait goes on:
  /// after its first cycle it repeats every cycle_time() in body axes, and foot()
  /// continues it periodically, so references stay smooth over any horizon.
  FootReference foot(int leg, double t) const;
  /// The time in the built segments whose reference equals t's: t itself before the
  /// segments' end, else t shifted back by whole cycles into the last cycle [s].
  double periodic_time(double t) const;
  /// Joint reference of `leg` at t by the inverse kinematics: q from the foot position,
  /// q_dot = J^-1 v, q_ddot = J^-1 (a - J_dot q_dot).
  JointReference joints(int leg, double t) const;
  /// Whether the legs can reach `leg`'s foot reference at t (the IK alone, no rates).
  IkResult reach(int leg, double t) const;
  /// reach(leg, t).reachable(), without the inverse kinematics' trigonometry where the
  /// foot is clearly within reach (LegReachTest).
  bool reachable(int leg, double t) const;
  /// The swing or stance segment foot(leg, t) evaluates (no curve evaluated).
  const GaitSegment& segment(int leg, double t) const { return segment_at(leg, t); }
  /// Reference body position at t in the frame of the initial body pose [m].
  Vec3<double> body_position(double t) const { return Vec3<double>(options_.velocity * t, 0.0, 0.0); }

  /// `leg`'s swings and stances in time order.
  const std::vector<GaitSegment>& segments(int leg) const { return segments_[leg]; }
  /// The options the gait was built from.
  const GaitOptions& options() const { return options_; }
  /// T_c = 2 (swing_time + pause_time) [s]: both pairs' swings and pauses.
  double cycle_time() const { return 2.0 * (options_.swing_time + options_.pause_time); }
  /// Time of the first touch-down of `leg` on the centre line (end of its first swing).
  double first_touchdown(int leg) const;

 private:
  /// The segment of `leg` holding t; t becomes periodic_time(t) (segment() is this).
  const GaitSegment& segment_at(int leg, double& t) const;
  /// foot(leg, t).p_B from the hip (hip axes [m]), without its derivatives.
  Vec3<double> foot_position_H(int leg, double t) const;

  GaitOptions options_;
  std::array<Vec3<double>, 4> hip_B_;
  LegLimits limits_;
  LegReachTest reach_test_;
  std::array<std::vector<GaitSegment>, 4> segments_;
  double periodic_end_ = 0.0;  ///< where every leg's segments still hold: the earliest last t_end [s]
};

/// The trot of `options` for a walk of `duration` s that starts at state x0 (36; its
/// legs place the feet at t = 0), with every foot reference checked for reach over the
/// whole walk (every millisecond): throws OptionError (key `gait`) naming the leg, time
/// and reason when the legs cannot follow it.
TrotGait make_gait(const Model& model, const GaitOptions& options, const State& x0, double duration);

/// The same steps sigma times as fast: swing and pause times over sigma, the velocity
/// times sigma (a walk of duration T then lasts T / sigma). sigma > 0.
GaitOptions stretch_gait(const GaitOptions& options, double sigma);

/// Is leg i in diagonal pair A (FR, HL), which swings first?
inline bool in_first_pair(int leg) { return leg == FR || leg == HL; }

}  // namespace hrom
