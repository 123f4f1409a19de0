/// The walk's state at t = 0 (`init.*`): the stance on the terrain, or the configured one.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "hrom/core/kinematics.hpp"
#include "hrom/core/rotations.hpp"
#include "hrom/sim/walk.hpp"

namespace hrom {
namespace {

/// The configured stance: init.* as given.
State configured_state(const InitialState& init) {
  State x = State::Zero();
  pos(x) = init.position_W;
  euler(x) = init.euler;
  vel(x) = init.velocity_W;
  omega(x) = init.omega_B;
  for (int i = 0; i < 4; ++i) leg(x, i) = init.legs[i];
  return x;
}

/// Throws OptionError (key init.legs) when a foot of `x` has no surface under it.
void check_feet_on_surface(const Model& model, const State& x) {
  const Mat3<double> R = rotation_zyx<double>(euler(x));
  for (int i = 0; i < 4; ++i) {
    const Vec3<double> p = foot_position_W(model, x, R, i);
    if (model.terrain.has_surface(p(0), p(1))) continue;
    std::ostringstream os;
    os << "key 'init.legs': with init.stance = configured, foot " << kLegNames[i] << " starts at (x, y) = ("
       << p(0) << ", " << p(1) << ") m, where the " << to_string(model.terrain.type)
       << " terrain (terrain.width " << model.terrain.width
       << " m) has no surface; init.stance = terrain stands the feet on it, init.stance = free starts "
          "there anyway";
    throw OptionError("init.legs", os.str());
  }
}

/// Standing on the terrain: feet on the top face, legs by inverse kinematics, the CoM at
/// the height where the feet sink m g / (4 k) (docs/model.md §4).
State terrain_state(const Model& model, const InitialState& init, double stance_width) {
  State x = configured_state(init);
  const Mat3<double> R = rotation_zyx<double>(init.euler);
  const Terrain& terrain = model.terrain;
  const double k = model.ground.stiffness;
  const double sink = k > 0.0 ? model.mass * -model.gravity_W(2) / (4.0 * k) : 0.0;
  const double h = model.nominal_leg_length;
  // Each foot h below its hip (on average over the hips, for a tilted body).
  std::array<Vec3<double>, 4> hip_W;  // hip from the CoM, world axes
  double hip_z_mean = 0.0;
  for (int i = 0; i < 4; ++i) {
    hip_W[i] = R * model.hip_B[i];
    hip_z_mean += 0.25 * hip_W[i](2);
  }
  x(2) = terrain.height - sink + h - hip_z_mean;
  // On a beam, no foot nearer its edge than the margin (at most half the half width): a
  // foot whose hip is farther out stands where the gait puts it, at +-stance_width / 2.
  double y_max = std::numeric_limits<double>::infinity();
  if (terrain.type == TerrainType::beam) {
    const double half = 0.5 * terrain.width;
    y_max = half - std::min(init.edge_margin, 0.5 * half);
  }
  for (int i = 0; i < 4; ++i) {
    const double y_hip = init.position_W(1) + hip_W[i](1);
    const double y_gait = std::clamp((model.hip_B[i](1) < 0.0 ? -0.5 : 0.5) * stance_width, -y_max, y_max);
    const double y_foot = std::abs(y_hip) <= y_max ? y_hip : y_gait;
    // Foot from the hip, world axes; z written so that a level body gets -h exactly.
    const Vec3<double> d_W(0.0, y_foot - y_hip, hip_z_mean - hip_W[i](2) - h);
    const IkResult ik = leg_inverse_kinematics(R.transpose() * d_W, model.leg_limits);
    if (!ik.reachable()) {
      std::ostringstream os;
      os << "key 'init.stance': standing on the terrain, leg " << kLegNames[i]
         << " would need (phi, gamma, l) = (" << ik.q(0) << ", " << ik.q(1) << ", " << ik.q(2)
         << "): " << to_string(ik.status) << " (legs.* limits; init.euler, init.position)";
      throw OptionError("init.stance", os.str());
    }
    leg(x, i) = ik.q + Vec3<double>::Zero();  // + 0: -0 from atan2 prints as 0
  }
  return x;
}

}  // namespace

State initial_state(const WalkSetup& setup) {
  const InitialState& init = setup.init;
  const bool no_surface = setup.model.terrain.type == TerrainType::none;
  if (init.stance == InitialStance::terrain && !no_surface)
    return terrain_state(setup.model, init, setup.gait.stance_width);
  const State x = configured_state(init);
  if (init.stance == InitialStance::configured) check_feet_on_surface(setup.model, x);
  return x;
}

}  // namespace hrom
