/// simulate_walk: the default 3.5 s trot along the 0.10 m beam under the paper's PD
/// thrust controller, then the walk's distance and attitude error.
///
///   simulate_walk [KEY=VALUE ...]     e.g. simulate_walk terrain.width=0.2
///
/// Each KEY=VALUE overrides one config key, as `hrom-walk --set` does (docs/config.md).
#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "hrom/control/pd_thrust.hpp"
#include "hrom/io/config.hpp"
#include "hrom/sim/walk.hpp"

int main(int argc, char** argv) {
  try {
    /// The shipped parameters: $HROM_CONFIG_DIR/husky_carbon.yaml, else the installed
    /// share/hrom/config/husky_carbon.yaml. Every value is checked when it loads.
    const std::vector<std::string> overrides(argv + 1, argv + argc);
    const hrom::Config cfg = hrom::load_config(hrom::default_config_path(), overrides);

    /// The EDF thrust: a PD law on the attitude error plus a share of the weight.
    hrom::PdThrust controller(cfg.model, cfg.pd);

    /// The walk calls back at cfg.sim.output_rate; here it tracks the lowest CoM.
    double min_height_W_m = hrom::pos(hrom::initial_state(cfg)).z();
    const hrom::WalkResult walk = hrom::run_walk(cfg, controller, [&](const hrom::WalkSample& sample) {
      min_height_W_m = std::min(min_height_W_m, hrom::pos(sample.x).z());
    });

    std::printf("walked %.3f m in %.2f s on a %.3f m beam, fell: %s\n", walk.distance_m, walk.duration_s,
                cfg.model.terrain.width, walk.fell ? walk.fall_message.c_str() : "no");
    std::printf("RMS attitude error %.3f deg, max |roll| %.3f deg, lowest CoM %.3f m, peak EDF force %.2f N\n",
                walk.rms_attitude_error_deg, walk.max_abs_roll_deg, min_height_W_m, walk.thrust_max_N);
    return walk.fell ? 3 : 0;
  } catch (const std::exception& e) {  // hrom::ConfigError names the key and what is allowed
    std::fprintf(stderr, "simulate_walk: %s\n", e.what());
    return 2;
  }
}
