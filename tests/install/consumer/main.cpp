// Links hrom::hrom from an install tree: loads the installed config (yaml-cpp, linked
// through the static library), builds the Model, evaluates the dynamics once and
// prints the vertical acceleration. Exit code 0 when the number is the expected one.
#include <cmath>
#include <cstdio>
#include <exception>

#include "hrom/core/dynamics.hpp"
#include "hrom/io/config.hpp"

int main() {
  try {
    const hrom::Config cfg = hrom::load_config(std::string(HROM_CONSUMER_CONFIG_DIR) + "/husky_carbon.yaml");
    const hrom::Model& model = cfg.model;
    // CoM 1 m up, level, legs straight down (0.47 m): no foot touches the ground, so
    // p_ddot_z = -g + (sum of the EDF forces) / m.
    hrom::State x = hrom::State::Zero();
    hrom::pos(x) << 0.0, 0.0, 1.0;
    for (int i = 0; i < hrom::kNumLegs; ++i) hrom::leg(x, i) << 0.0, 0.0, 0.47;
    const hrom::LegInputVec<double> u_L = hrom::LegInputVec<double>::Zero();
    const hrom::ThrustVec<double> T = hrom::ThrustVec<double>::Constant(1.0);  // 1 N per EDF
    hrom::State xdot;
    hrom::dynamics<double>(model, x, u_L, T, xdot);
    const double az = hrom::vel(xdot)(2);
    const double expected = -9.81 + 4.0 / model.mass;
    std::printf("hrom %s consumer: mass %.3f kg, p_ddot_z = %.6f m/s^2 (expected %.6f)\n", HROM_VERSION,
                model.mass, az, expected);
    return std::abs(az - expected) < 1e-9 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hrom consumer: error: %s\n", e.what());
    return 1;
  }
}
