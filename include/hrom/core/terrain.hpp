#pragma once
/// \file
/// Walking surfaces. A terrain answers two questions about a point (x, y) in the
/// world: is there surface under it, and at what height. `flat` is an infinite
/// plane, `beam` a narrow path of width `width` along the world x axis centred on
/// y = 0, a solid whose sides reach `depth` below its top (docs/model.md §4), `none`
/// has no surface at all (free flight).
///
/// A foot inside the solid is pushed out by the face it is nearest to: the top face
/// pushes it up when its depth below the top is at most its distance to the nearest
/// side, else that side pushes it sideways. So a foot that comes down from above is
/// carried by the top, and a foot below the top that swings into the beam's footprint
/// meets the side (with the same compliant law), never a normal force of its whole
/// depth. The underside is not modelled: below `depth` there is nothing.
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "hrom/math/autodiff.hpp"

namespace hrom {

/// flat: an infinite plane; beam: a path of Terrain::width along x, centred on y = 0;
/// none: no surface (free flight).
enum class TerrainType { flat, beam, none };

/// Every terrain type with the name `terrain.type` gives it, in the enum's order. The
/// names, the config's choices and the tests that check every type (e.g. the simulator's
/// fast path against the reference dynamics) all read this list: a type added here is
/// nameable, loadable and tested at once.
inline constexpr std::pair<TerrainType, const char*> kTerrainTypes[] = {
    {TerrainType::flat, "flat"}, {TerrainType::beam, "beam"}, {TerrainType::none, "none"}};

/// The type's name as `terrain.type` writes it: "flat", "beam", "none".
inline const char* to_string(TerrainType t) {
  for (const auto& [type, name] : kTerrainTypes)
    if (type == t) return name;
  return "?";
}
/// The names of every type, joined by ", " ("flat, beam, none").
inline std::string terrain_type_names() {
  std::string out;
  for (const auto& [type, name] : kTerrainTypes) out += (out.empty() ? "" : ", ") + std::string(name);
  return out;
}
/// The type named `s` (one of terrain_type_names()); throws std::invalid_argument for any other.
inline TerrainType terrain_type_from_string(const std::string& s) {
  for (const auto& [type, name] : kTerrainTypes)
    if (s == name) return type;
  throw std::invalid_argument("terrain.type: '" + s + "' is not one of " + terrain_type_names());
}

/// Which face of the terrain pushes a foot: none, the top (up, along world z) or a
/// side of the beam (sideways, along world y, away from the beam's centre line).
enum class ContactFace { none, top, side };

/// Terrain parameters: kind, beam width and depth [m] and surface height [m] in the world.
struct Terrain {
  /// What kind of surface.
  TerrainType type = TerrainType::beam;
  /// Beam width [m] (checked for every type, used by beam).
  double width = 0.10;
  /// Height of the surface in the world [m].
  double height = 0.0;
  /// Beam: how far below the top its sides reach [m] (used by beam only).
  double depth = 0.15;

  /// True when there is walking surface under (x, y). Decided on plain values, so
  /// it is a branch and never carries derivatives.
  template <class S> bool has_surface(const S& /*x*/, const S& y) const {
    switch (type) {
      case TerrainType::flat: return true;
      case TerrainType::beam: return std::abs(value(y)) <= 0.5 * width;
      case TerrainType::none: return false;
    }
    return false;
  }
  /// Height of the surface under (x, y) [m]; only meaningful where has_surface().
  template <class S> S surface_height(const S& /*x*/, const S& /*y*/) const { return S(height); }

  /// For a foot at y [m] pushed by a beam's side (ContactFace::side): the side's outward
  /// normal sign s (+1 for y >= 0, along world y) and, returned, the foot's depth
  /// width / 2 - s y [m] inside that side.
  template <class S> S side_depth(const S& y, double& s) const {
    s = value(y) >= 0.0 ? 1.0 : -1.0;
    return S(0.5 * width) - s * y;
  }

  /// The face that pushes a foot at (x, y, z) [m, world], ContactFace::none when the
  /// foot is not inside the terrain. Decided on plain values (a branch, no derivatives).
  /// For a beam, the foot is inside when |y| <= width / 2 (as has_surface) and
  /// 0 < height - z <= depth; then the top pushes when height - z <= width / 2 - |y|.
  template <class S> ContactFace contact_face(const S& x, const S& y, const S& z) const {
    const double below = height - value(z);  // depth under the top [m]
    if (!(below > 0.0)) return ContactFace::none;
    switch (type) {
      case TerrainType::flat: return ContactFace::top;
      case TerrainType::beam: {
        if (!has_surface(x, y) || below > depth) return ContactFace::none;
        return below <= 0.5 * width - std::abs(value(y)) ? ContactFace::top : ContactFace::side;
      }
      case TerrainType::none: return ContactFace::none;
    }
    return ContactFace::none;
  }
};

}  // namespace hrom
