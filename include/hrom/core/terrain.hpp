#pragma once
/// \file
/// Walking surfaces. A terrain answers two questions about a point (x, y) in the
/// world: is there surface under it, and at what height. `flat` is an infinite
/// plane, `beam` a narrow path of width `width` along the world x axis centred on
/// y = 0 (a foot that misses it falls past: no side walls are modelled), `none`
/// has no surface at all (free flight).
#include <cmath>
#include <stdexcept>
#include <string>

#include "hrom/math/autodiff.hpp"

namespace hrom {

/// flat: an infinite plane; beam: a path of Terrain::width along x, centred on y = 0;
/// none: no surface (free flight).
enum class TerrainType { flat, beam, none };

/// The type's name as `terrain.type` writes it: "flat", "beam", "none".
inline const char* to_string(TerrainType t) {
  switch (t) {
    case TerrainType::flat: return "flat";
    case TerrainType::beam: return "beam";
    case TerrainType::none: return "none";
  }
  return "?";
}
/// The type named "flat", "beam" or "none"; throws std::invalid_argument for any other.
inline TerrainType terrain_type_from_string(const std::string& s) {
  if (s == "flat") return TerrainType::flat;
  if (s == "beam") return TerrainType::beam;
  if (s == "none") return TerrainType::none;
  throw std::invalid_argument("terrain.type: '" + s + "' is not one of flat, beam, none");
}

/// Terrain parameters: kind, beam width [m] and surface height [m] in the world.
struct Terrain {
  /// What kind of surface.
  TerrainType type = TerrainType::beam;
  /// Beam width [m] (checked for every type, used by beam).
  double width = 0.10;
  /// Height of the surface in the world [m].
  double height = 0.0;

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
};

}  // namespace hrom
