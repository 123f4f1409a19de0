#pragma once
/// \file
/// The optimal thrust controllers of a loaded config: each module's part of the Config
/// handed to the controller that takes it (control/optimal_thrust.hpp, sim/walk.hpp).
#include <memory>
#include <string>
#include <vector>

#include "hrom/control/optimal_thrust.hpp"
#include "hrom/control/thrust_controller.hpp"
#include "hrom/io/config.hpp"

namespace hrom {

/// `optimal` for cfg: the whole walk of planned_walk(cfg) planned with cfg.ocp from the
/// PD walk's rollout (pd_rollout(cfg, cfg.pd)), tracked with cfg.pd's gains. Simulate it
/// on stretch_walk(cfg, final_time()). A fan known dead (disturbance.fault.known) is
/// bounded to zero in the plan from disturbance.fault.start on (FanOutage), from the PD
/// rollout with that fan dead and known. Throws
/// std::runtime_error when the plan does not converge.
OptimalThrust make_optimal_thrust(const Config& cfg);

/// `mpc` for cfg: the receding horizon of cfg.mpc on the problem of cfg.ocp for
/// planned_walk(cfg), with cfg.pd's PD for cold starts and failed solves.
MpcThrust make_mpc_thrust(const Config& cfg);

/// The thrust controllers a name chooses (`--controller`, Python's hrom.walk()): none,
/// pd, optimal, mpc, in that order.
const std::vector<std::string>& controller_names();

/// A controller chosen by name, with a view of it as the optimal or MPC controller it
/// may be (for its plan, solves and report).
struct NamedController {
  /// The controller; never null.
  std::unique_ptr<ThrustController> controller;
  OptimalThrust* optimal = nullptr;  ///< the controller when it is `optimal`, else null
  MpcThrust* mpc = nullptr;          ///< the controller when it is `mpc`, else null
};

/// The controller `name` (one of controller_names()) for cfg: NoThrust, PdThrust with
/// cfg.pd, make_optimal_thrust(cfg) (its plan is solved here: PlanNotConverged when it
/// does not converge) or make_mpc_thrust(cfg), each built on the model the controllers
/// believe (controllers_setup(cfg), disturbance.mismatch) and told of a known dead fan
/// (disturbance.fault.known). Throws std::invalid_argument for any
/// other name ("'<name>' is not one of none, pd, optimal, mpc").
NamedController make_named_controller(const std::string& name, const Config& cfg);

}  // namespace hrom
