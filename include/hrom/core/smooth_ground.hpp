#pragma once
/// \file
/// A smooth (C-infinity) version of the compliant ground, for optimizers that need
/// derivatives across contact (docs/model.md §10: the smoothing is named, never hidden). Each
/// hard switch of ground.hpp is replaced by a named smooth one:
///   penetration  max(0, -z)            -> w_z softplus(-z / w_z)
///   damping on   z < 0                 -> sigmoid(-z / w_z)
///   no pulling   max(0, u)             -> w_F softplus(u / w_F)
///   beam edge    |y| <= width / 2      -> sigmoid(((width/2)^2 - y^2) / (width w_e))
/// and friction uses its own smooth-sign width. As every width goes to zero the
/// force tends to ground_force() (tested).
#include <cmath>

#include "hrom/core/ground.hpp"
#include "hrom/core/terrain.hpp"

namespace hrom {

/// The widths of the smooth ground's switches (the `ocp.smoothing` keys): smaller is
/// closer to the simulator's ground and harder for the optimizer.
struct GroundSmoothing {
  double penetration = 5e-4;  ///< w_z [m]
  double force = 0.5;         ///< w_F [N]
  double edge = 2e-3;         ///< w_e [m]
  double friction = 0.05;     ///< eps of tanh(v / eps) in the optimizer [m/s]
};

/// log(1 + e^a), without overflow for large a.
template <class S> S softplus(const S& a) {
  using std::exp; using std::log;  // (no log1p for Eigen's AutoDiffScalar; 1 + e is exact enough here)
  if (value(a) > 0.0) return S(a + log(S(1) + exp(-a)));
  return S(log(S(1) + exp(a)));
}
/// 1 / (1 + e^-a).
template <class S> S sigmoid(const S& a) {
  using std::exp;
  if (value(a) >= 0.0) return S(S(1) / (S(1) + exp(-a)));
  const S e = exp(a);
  return S(e / (S(1) + e));
}

/// Smooth ground force [N, world] on a foot at p_W moving with v_W.
template <class S>
Vec3<S> smooth_ground_force(const GroundTpl<S>& g, const GroundSmoothing& sm, const Terrain& terrain,
                            const Vec3<S>& p_W, const Vec3<S>& v_W) {
  Vec3<S> f = Vec3<S>::Zero();
  if (terrain.type == TerrainType::none) return f;
  S on_surface(1.0);
  if (terrain.type == TerrainType::beam) {
    const double half = 0.5 * terrain.width;
    on_surface = sigmoid<S>((S(half * half) - p_W(1) * p_W(1)) / S(terrain.width * sm.edge));
  }
  const S z = p_W(2) - terrain.surface_height(p_W(0), p_W(1));
  const S a = -z / S(sm.penetration);
  const S depth = S(sm.penetration) * softplus<S>(a);
  const S active = sigmoid<S>(a);  // smooth "z < 0": damping and viscous friction act in contact only
  const S u_raw = g.stiffness * depth - g.damping * v_W(2) * active;
  const S u_z = S(sm.force) * softplus<S>(u_raw / S(sm.force));
  using std::tanh;
  for (int k = 0; k < 2; ++k)
    f(k) = -stribeck_coefficient(g, v_W(k)) * u_z * tanh(v_W(k) / S(sm.friction)) -
           g.mu_viscous * v_W(k) * active;
  f(2) = u_z;
  return f * on_surface;
}

}  // namespace hrom
