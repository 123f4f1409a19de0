#pragma once
/// \file
/// User inputs of the narrow-path trot (the config's `gait` section).
#include <array>

namespace hrom {

/// Seven Bezier weights per axis, each in normalized units (see trot_gait.hpp).
using BezierProfile = std::array<double, 7>;

/// The trot's parameters (the config's `gait` section).
struct GaitOptions {
  double velocity = 0.1;            ///< forward velocity reference [m/s]
  double swing_time = 0.30;         ///< duration of one pair's swing [s]
  double pause_time = 0.075;        ///< all four feet down after each swing [s]
  double step_height = 0.05;        ///< foot lift at mid-swing [m]
  double lateral_clearance = 0.05;  ///< how far the swing foot goes out past the centre line [m]
  double stance_width = 0.0;        ///< lateral distance between left and right feet in stance [m]
  /// Swing shapes: forward is the fraction of the step covered (0 at lift-off, 1 at
  /// touch-down, in ground-fixed terms); lateral the fraction of the clearance out
  /// from the straight line between lift-off and touch-down; vertical the fraction of
  /// step_height. Each row is the 7 control points of a degree-6 Bezier curve.
  ///@{
  BezierProfile swing_forward = {0.0, 0.0, 0.0, 0.5, 1.0, 1.0, 1.0};
  BezierProfile swing_lateral = {0.0, 0.0, 1.7, 1.7, 0.0, 0.0, 0.0};
  BezierProfile swing_vertical = {0.0, 0.0, 1.28, 1.28, 1.28, 0.0, 0.0};
  ///@}
};

}  // namespace hrom
