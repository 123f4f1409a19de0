// The double instantiations of the HROM core, compiled once here so programs that
// link hrom::hrom do not each instantiate them.
#include "hrom/core/dynamics.hpp"

namespace hrom {
template void dynamics<double>(const Model&, const StateVec<double>&, const LegInputVec<double>&,
                               const ThrustVec<double>&, StateVec<double>&, DynamicsData*);
template void dynamics<double>(const Model&, const StateVec<double>&, const LegInputVec<double>&,
                               const ThrustVec<double>&, StateVec<double>&, DynamicsData*, const StateTrig&);
template FootContact<double> ground_force<double>(const Ground&, const Terrain&, const Vec3<double>&,
                                                  const Vec3<double>&);
template struct ModelTpl<double>;
}  // namespace hrom
