#include "hrom/io/controllers.hpp"

#include "hrom/sim/walk.hpp"

namespace hrom {

OptimalThrust make_optimal_thrust(const Config& cfg) {
  return OptimalThrust(planned_walk(cfg), cfg.pd, cfg.ocp, pd_rollout(cfg, cfg.pd));
}

MpcThrust make_mpc_thrust(const Config& cfg) { return MpcThrust(planned_walk(cfg), cfg.pd, cfg.ocp, cfg.mpc); }

}  // namespace hrom
