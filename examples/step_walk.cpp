/// step_walk: the walk built in code, without a config file, and stepped by the caller.
/// A WalkSetup holds each module's options (their defaults are the shipped config's), a
/// PD thrust controller is built from the model and its own options, and the loop reads
/// the state between RK4 steps and stops the walk once the body has gone 0.2 m.
///
///   step_walk [BEAM_WIDTH_M]          e.g. step_walk 0.06 (default 0.08)
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "hrom/control/pd_thrust.hpp"
#include "hrom/sim/walk.hpp"

int main(int argc, char** argv) {
  try {
    hrom::WalkSetup setup;  // model, init, gait, joints, sim, fall: the paper's walk
    setup.model.terrain.width = argc > 1 ? std::atof(argv[1]) : 0.08;  // [m]
    hrom::PdThrust pd(setup.model, hrom::PdThrustOptions{});

    /// The walk stands the robot on the beam; a foot it cannot place there is an
    /// hrom::OptionError naming the key (here init.stance).
    hrom::Walk walk(setup, pd);
    const double x_start_m = hrom::pos(walk.state()).x();
    double next_report_s = 0.0;
    while (walk.step()) {
      const hrom::State& x = walk.state();
      if (walk.time() >= next_report_s) {
        std::printf("t = %.2f s: %.3f m along, pitch %+.3f deg\n", walk.time(), hrom::pos(x).x() - x_start_m,
                    hrom::euler(x)(1) * 57.29577951308232);
        next_report_s += 0.5;
      }
      if (hrom::pos(x).x() - x_start_m >= 0.2) break;  // the caller decides when to stop
    }
    const bool fell = walk.result().fell;
    std::printf("stopped at t = %.3f s after %ld steps, %.3f m along the %.3f m beam, fell: %s\n", walk.time(),
                walk.steps(), hrom::pos(walk.state()).x() - x_start_m, setup.model.terrain.width,
                fell ? walk.result().fall_message.c_str() : "no");
    return fell ? 3 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "step_walk: %s\n", e.what());
    return 2;
  }
}
