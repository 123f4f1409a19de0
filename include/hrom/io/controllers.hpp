#pragma once
/// \file
/// The optimal thrust controllers of a loaded config: each module's part of the Config
/// handed to the controller that takes it (control/optimal_thrust.hpp, sim/walk.hpp).
#include "hrom/control/optimal_thrust.hpp"
#include "hrom/io/config.hpp"

namespace hrom {

/// `optimal` for cfg: the whole walk of planned_walk(cfg) planned with cfg.ocp from the
/// PD walk's rollout (pd_rollout(cfg, cfg.pd)), tracked with cfg.pd's gains. Simulate it
/// on stretch_walk(cfg, final_time()). Throws std::runtime_error when the plan does not
/// converge.
OptimalThrust make_optimal_thrust(const Config& cfg);

/// `mpc` for cfg: the receding horizon of cfg.mpc on the problem of cfg.ocp for
/// planned_walk(cfg), with cfg.pd's PD for cold starts and failed solves.
MpcThrust make_mpc_thrust(const Config& cfg);

}  // namespace hrom
