#pragma once
/// \file
/// Options of the closed-loop walk (the config's `sim`, `init` and `fall` sections).
#include <array>

#include "hrom/math/types.hpp"

namespace hrom {

/// Step, length and rates of the simulation (the config's `sim` section).
struct SimOptions {
  double dt = 1e-4;             ///< RK4 step [s]
  double duration = 3.5;        ///< walk length [s]
  double control_rate = 1000.0; ///< thrust controller rate [Hz]; its command is held in between
  double output_rate = 200.0;   ///< CSV rows per second [Hz]
};

/// Initial state: body pose and velocities, and the leg joints (phi, gamma, l) per leg.
struct InitialState {
  Vec3<double> position_W = Vec3<double>(0.0, 0.0, 0.46865);  ///< CoM [m]
  Vec3<double> euler = Vec3<double>::Zero();                   ///< yaw, pitch, roll [rad]
  Vec3<double> velocity_W = Vec3<double>::Zero();              ///< [m/s]
  Vec3<double> omega_B = Vec3<double>::Zero();                 ///< [rad/s]
  /// (phi [rad], gamma [rad], l [m]) for FR, HR, FL, HL; joint rates start at zero.
  std::array<Vec3<double>, 4> legs = {Vec3<double>(0, 0, 0.47), Vec3<double>(0, 0, 0.47),
                                      Vec3<double>(0, 0, 0.47), Vec3<double>(0, 0, 0.47)};
};

/// When the walk counts as fallen and stops.
struct FallLimits {
  double min_height = 0.25;  ///< CoM above the terrain surface [m]
  double max_roll = 0.7854;  ///< |roll| [rad] (45 degrees)
  double max_pitch = 0.7854; ///< |pitch| [rad] (45 degrees)
};

}  // namespace hrom
