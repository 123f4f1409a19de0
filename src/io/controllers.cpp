#include "hrom/io/controllers.hpp"

#include <stdexcept>

#include "hrom/control/pd_thrust.hpp"
#include "hrom/sim/disturbance.hpp"
#include "hrom/sim/walk.hpp"

namespace hrom {

OptimalThrust make_optimal_thrust(const Config& cfg) {
  FanOutage outage;
  if (cfg.disturbance.fault.known) outage = {cfg.disturbance.fault.fan, cfg.disturbance.fault.start};
  return OptimalThrust(planned_walk(cfg), cfg.pd, cfg.ocp, pd_rollout(cfg, cfg.pd, outage.fan, outage.from_s),
                       outage);
}

MpcThrust make_mpc_thrust(const Config& cfg) { return MpcThrust(planned_walk(cfg), cfg.pd, cfg.ocp, cfg.mpc); }

const std::vector<std::string>& controller_names() {
  static const std::vector<std::string> names = {"none", "pd", "optimal", "mpc"};
  return names;
}

NamedController make_named_controller(const std::string& name, const Config& robot_cfg) {
  // The controllers are built with the model they believe (disturbance.mismatch); the
  // walk simulates robot_cfg.
  const Config cfg = controllers_setup(robot_cfg);
  NamedController c;
  if (name == "none") {
    c.controller = std::make_unique<NoThrust>();
  } else if (name == "pd") {
    c.controller = std::make_unique<PdThrust>(cfg.model, cfg.pd);
  } else if (name == "optimal") {
    auto opt = std::make_unique<OptimalThrust>(make_optimal_thrust(cfg));
    c.optimal = opt.get();
    c.controller = std::move(opt);
  } else if (name == "mpc") {
    auto mpc = std::make_unique<MpcThrust>(make_mpc_thrust(cfg));
    c.mpc = mpc.get();
    c.controller = std::move(mpc);
  } else {
    std::string known;
    for (const std::string& n : controller_names()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("'" + name + "' is not one of " + known);
  }
  if (cfg.disturbance.fault.known) c.controller->set_fan_outage(cfg.disturbance.fault.fan, cfg.disturbance.fault.start);
  return c;
}

}  // namespace hrom
