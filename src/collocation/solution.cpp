#include "hrom/collocation/solution.hpp"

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

}  // namespace hrom::collocation
