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

Eigen::VectorXd Solution::state(double t) const {
  double s = 0.0;
  const int j = locate(t, s);
  const double h = times(j + 1) - times(j);
  const auto x0 = states.col(j), x1 = states.col(j + 1);
  const auto f0 = state_derivatives.col(j), f1 = state_derivatives.col(j + 1);
  const Eigen::VectorXd c2 = -3.0 * x0 - 2.0 * h * f0 + 3.0 * x1 - h * f1;
  const Eigen::VectorXd c3 = 2.0 * x0 + h * f0 - 2.0 * x1 + h * f1;
  return x0 + s * (h * f0 + s * (c2 + s * c3));
}

Eigen::VectorXd Solution::state_rate(double t) const {
  double s = 0.0;
  const int j = locate(t, s);
  const double h = times(j + 1) - times(j);
  const auto x0 = states.col(j), x1 = states.col(j + 1);
  const auto f0 = state_derivatives.col(j), f1 = state_derivatives.col(j + 1);
  const Eigen::VectorXd c2 = -3.0 * x0 - 2.0 * h * f0 + 3.0 * x1 - h * f1;
  const Eigen::VectorXd c3 = 2.0 * x0 + h * f0 - 2.0 * x1 + h * f1;
  return (h * f0 + s * (2.0 * c2 + 3.0 * s * c3)) / h;
}

Eigen::VectorXd Solution::control(double t) const {
  double s = 0.0;
  const int j = locate(t, s);
  return (1.0 - s) * controls.col(j) + s * controls.col(j + 1);
}

}  // namespace hrom::collocation
