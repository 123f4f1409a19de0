#include "hrom/collocation/solution.hpp"

#include <algorithm>
#include <charconv>

namespace hrom::collocation {
namespace {
/// v to three significant digits; std::to_chars reads no locale, unlike printf.
std::string number(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 3);
  return std::string(buf, r.ptr);
}
}  // namespace

std::string Solution::accuracy_warning() const {
  if (accurate()) return "";
  return "collocation: worst interval error " + number(max_interval_error) + " (interval " +
         std::to_string(worst_interval) + " of " + std::to_string(num_intervals()) + ", state " +
         std::to_string(worst_state) + ") is above the limit " + number(interval_error_limit) +
         " (SolveOptions::max_interval_error): the grid is too coarse there or the solution is a spurious "
         "local optimum; see interval_errors()";
}

int Solution::locate(double t, double& s) const {
  const int N = num_intervals();
  t = std::clamp(t, times(0), times(N));
  const int j =
      std::clamp(static_cast<int>(std::upper_bound(times.data(), times.data() + N + 1, t) - times.data()) - 1, 0,
                 N - 1);
  s = (t - times(j)) / (times(j + 1) - times(j));
  return j;
}

namespace {
/// Interval j's cubic Hermite interpolant at local s in [0, 1]: x = x0 + s (h f0 + s (c2 + s c3)).
struct HermiteCubic {
  Eigen::VectorXd x0, f0, c2, c3;
  double s = 0.0, h = 0.0;
};
HermiteCubic hermite_at(const Solution& sol, double t) {
  HermiteCubic c;
  const int j = sol.locate(t, c.s);
  c.h = sol.times(j + 1) - sol.times(j);
  const auto x1 = sol.states.col(j + 1);
  const auto f1 = sol.state_derivatives.col(j + 1);
  c.x0 = sol.states.col(j);
  c.f0 = sol.state_derivatives.col(j);
  c.c2 = -3.0 * c.x0 - 2.0 * c.h * c.f0 + 3.0 * x1 - c.h * f1;
  c.c3 = 2.0 * c.x0 + c.h * c.f0 - 2.0 * x1 + c.h * f1;
  return c;
}
}  // namespace

Eigen::VectorXd Solution::state(double t) const {
  const HermiteCubic c = hermite_at(*this, t);
  return c.x0 + c.s * (c.h * c.f0 + c.s * (c.c2 + c.s * c.c3));
}

Eigen::VectorXd Solution::state_rate(double t) const {
  const HermiteCubic c = hermite_at(*this, t);
  return (c.h * c.f0 + c.s * (2.0 * c.c2 + 3.0 * c.s * c.c3)) / c.h;
}

Eigen::VectorXd Solution::control(double t) const {
  double s = 0.0;
  const int j = locate(t, s);
  return (1.0 - s) * controls.col(j) + s * controls.col(j + 1);
}

}  // namespace hrom::collocation
