#pragma once
/// Values of config keys (internal): YAML node -> Value by the key's Kind, range
/// checks on a Value, and the texts error messages and the YAML dump use.
#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "config_schema.hpp"

namespace hrom::io_detail {

/// The one message format of every value error:
///   "<source>: key '<key>': <value> is not allowed: must be <allowed> [<unit>]"
ConfigError value_error(const std::string& source, const std::string& key, const std::string& value,
                        const std::string& allowed, const std::string& unit);

/// The node's value shaped as `spec` says (numbers finite, lengths right, choice
/// known); throws value_error naming `source` otherwise. No range checks.
Value parse_value(const KeySpec& spec, const YAML::Node& node, const std::string& source);

/// One entry `name: node` of the Kind::ipopt_options key `spec`: the name must be an
/// option Ipopt registers and not one another key sets, the node a scalar of the
/// option's type within what Ipopt allows. Throws a ConfigError naming
/// "<spec.key>.<name>" otherwise.
solvers::IpoptOption parse_ipopt_entry(const KeySpec& spec, const std::string& name, const YAML::Node& node,
                                           const std::string& source);

/// What is wrong with a value: which part (e.g. "-5" or "[1] = -1") and what is allowed.
struct Problem {
  std::string value;
  std::string allowed;
};
/// The first problem of `value` under `spec`'s rules (finite numbers, range, +-1 spins,
/// symmetric positive definite inertia), or nothing when it is fine.
std::optional<Problem> check_value(const KeySpec& spec, const Value& value);

/// How a value of `spec` is shaped, as error messages and the docs say it: "a number",
/// "a list of 3 numbers", "one of flat, beam, none" ...
std::string shape_phrase(const KeySpec& spec);

/// `value` as YAML flow text: "8000", "[0, 0, 0.47]", "beam" ...
std::string format_value(const KeySpec& spec, const Value& value);

/// A YAML node for a message: numbers as typed, other scalars quoted, lists in flow
/// style (shortened when long), "a map", "an empty value".
std::string describe_node(const YAML::Node& node);

/// `text` as a message shows it: control bytes escaped (\t, \n, \r, \xHH) and at most
/// 64 bytes of it, the rest counted ("... (5000 bytes)"), so that a message stays one
/// readable line whatever the input.
std::string shown(const std::string& text);

}  // namespace hrom::io_detail
