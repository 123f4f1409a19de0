#pragma once
/// \file
/// Compliant ground with Stribeck friction (paper eq. ground-model, docs/model.md §4).
///
/// With z the foot's height above the surface under it (z < 0: penetration):
///   u_z = max(0, -k z - d z_dot)                       when z < 0, else 0
///   u_t = -s(v_t) u_z sgn_eps(v_t) - mu_v v_t           for t = x and y separately
///   s(v) = mu_c - (mu_c - mu_s) exp(-v^2 / v_s^2),      s(0) = mu_s, s(inf) = mu_c
/// sgn_eps(v) = tanh(v / eps) is the smooth sign; eps (`ground.smoothing`) is a named
/// parameter, not a hidden constant. A beam's side face (terrain.hpp) pushes by the same
/// law along its outward normal +-y, with depth width/2 - |y|, and friction along x and z.
#include <cmath>

#include "hrom/core/terrain.hpp"
#include "hrom/math/types.hpp"

namespace hrom {

/// The compliant ground's constants (`ground.*`) for scalar S (double or an AD scalar).
template <class S> struct GroundTpl {
  S stiffness = S(8000.0);         ///< k [N/m], paper
  S damping = S(250.0);            ///< d [N s/m], paper
  S mu_coulomb = S(0.5);           ///< mu_c [-], paper
  S mu_static = S(0.6);            ///< mu_s [-], paper
  S mu_viscous = S(0.8);           ///< mu_v [N s/m], paper
  S stribeck_velocity = S(0.01);   ///< v_s [m/s], paper
  S smoothing = S(0.01);           ///< eps of tanh(v/eps) [m/s]

  /// The same constants in scalar type T.
  template <class T> GroundTpl<T> cast() const {
    GroundTpl<T> g;
    g.stiffness = T(stiffness); g.damping = T(damping);
    g.mu_coulomb = T(mu_coulomb); g.mu_static = T(mu_static); g.mu_viscous = T(mu_viscous);
    g.stribeck_velocity = T(stribeck_velocity); g.smoothing = T(smoothing);
    return g;
  }
};
/// The ground in doubles, as Model holds it.
using Ground = GroundTpl<double>;

/// Stribeck coefficient s(v) [-] at sliding speed v [m/s].
template <class S> S stribeck_coefficient(const GroundTpl<S>& g, const S& v) {
  using std::exp;
  const S r = v / g.stribeck_velocity;
  return g.mu_coulomb - (g.mu_coulomb - g.mu_static) * exp(-r * r);
}

/// Friction force [N] along one horizontal axis for sliding velocity v [m/s] and
/// normal force u_z [N] >= 0.
template <class S> S friction_force(const GroundTpl<S>& g, const S& v, const S& u_z) {
  using std::tanh;
  return -stribeck_coefficient(g, v) * u_z * tanh(v / g.smoothing) - g.mu_viscous * v;
}

/// Ground reaction on one foot: world force [N] and whether it touches the surface.
template <class S> struct FootContact {
  /// Force on the foot [N], world axes: friction along x and y, normal along z.
  Vec3<S> force_W = Vec3<S>::Zero();
  /// Whether the foot is inside the terrain, touching one of its faces (force_W may
  /// still be zero when the foot is leaving fast).
  bool in_contact = false;
  /// The face that pushes it (ContactFace::none when not in contact).
  ContactFace face = ContactFace::none;
};

/// Force [N, world axes] on a foot at p_W [m] moving with v_W [m/s]: zero where the
/// foot is not inside the terrain, else from the face that pushes it
/// (Terrain::contact_face).
template <class S>
FootContact<S> ground_force(const GroundTpl<S>& g, const Terrain& terrain, const Vec3<S>& p_W,
                            const Vec3<S>& v_W) {
  FootContact<S> c;
  c.face = terrain.contact_face(p_W(0), p_W(1), p_W(2));
  if (c.face == ContactFace::none) return c;
  c.in_contact = true;
  if (c.face == ContactFace::top) {
    const S z = p_W(2) - terrain.surface_height(p_W(0), p_W(1));
    S u_z = -g.stiffness * z - g.damping * v_W(2);
    if (value(u_z) < 0.0) u_z = S(0.0);  // the surface pushes, never pulls
    c.force_W(0) = friction_force(g, v_W(0), u_z);
    c.force_W(1) = friction_force(g, v_W(1), u_z);
    c.force_W(2) = u_z;
    return c;
  }
  // A side: outward normal n = s e_y, depth width/2 - s y, its rate -s y_dot.
  double s = 1.0;
  const S depth = terrain.side_depth(p_W(1), s);
  S u_n = g.stiffness * depth - g.damping * (s * v_W(1));
  if (value(u_n) < 0.0) u_n = S(0.0);
  c.force_W(0) = friction_force(g, v_W(0), u_n);
  c.force_W(1) = s * u_n;
  c.force_W(2) = friction_force(g, v_W(2), u_n);
  return c;
}

}  // namespace hrom
