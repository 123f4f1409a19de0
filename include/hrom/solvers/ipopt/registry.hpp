#pragma once
/// \file
/// What Ipopt's own option registry says about an option: whether the name exists, its
/// type, and which values it allows. For checking options given in a config before any
/// solve (a typo or a bad value is then an error that names the key, not a failed solve).
#include <optional>
#include <string>
#include <vector>

#include "hrom/solvers/ipopt/option.hpp"

namespace hrom::solvers {

/// The value type Ipopt registers for an option: a double, an int or a string.
enum class IpoptOptionType { number, integer, string };

/// Every option name Ipopt registers, sorted.
const std::vector<std::string>& ipopt_option_names();

/// The registered type of option `name`; nothing when Ipopt has no such option.
std::optional<IpoptOptionType> ipopt_option_type(const std::string& name);

/// The values Ipopt registers for the string option `name` ("*" means any); empty for
/// a number or integer option. Throws std::invalid_argument for an unknown name.
std::vector<std::string> ipopt_option_choices(const std::string& name);

/// Why `value` is not a valid setting of the registered option `name`, as what Ipopt
/// allows ("a number > 0", "an integer in [0, 12]", "one of yes, no"); nothing when it
/// is valid. A value of the wrong type (an integer for a number option) is not valid.
/// Precondition: ipopt_option_type(name) has a value.
std::optional<std::string> ipopt_option_problem(const std::string& name, const IpoptOption& value);

/// The option of `options` that this Ipopt build registers but cannot use, found by a
/// trial solve of a one-variable problem with them (about a millisecond each; e.g.
/// linear_solver ma57 without the HSL library ends every solve Invalid_Option);
/// nothing when the trial succeeds. Options that print or write files are not tried.
/// When only a combination fails, the first of its names is returned. Thread-safe
/// (takes the solver lock).
std::optional<std::string> ipopt_option_refused_in_use(const IpoptOptions& options);

}  // namespace hrom::solvers
