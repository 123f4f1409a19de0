/// The ground's stable RK4 step (sim_options.hpp, max_stable_dt).
#include <algorithm>
#include <cmath>
#include <limits>

#include "hrom/sim/sim_options.hpp"

namespace hrom {

double max_stable_dt(const Model& model) {
  const double m = model.mass, k = model.ground.stiffness, d = model.ground.damping;
  const double inf = std::numeric_limits<double>::infinity();
  const double spring = k > 0.0 ? std::sqrt(m / (4.0 * k)) : inf;  // 1/omega of the 4-foot stance
  const double damper = d > 0.0 ? m / (4.0 * d) : inf;              // its damping time
  return kStableStepShare * std::min(spring, damper);
}

}  // namespace hrom
