#pragma once
/// An Ipopt option value, without Ipopt's headers (for option structs and configs).
#include <map>
#include <string>
#include <variant>

namespace hrom::solvers {

/// An Ipopt option value: string, integer or number, passed to Ipopt as is.
using IpoptOption = std::variant<std::string, int, double>;

/// Ipopt options by name, applied in name order.
using IpoptOptions = std::map<std::string, IpoptOption>;

}  // namespace hrom::solvers
