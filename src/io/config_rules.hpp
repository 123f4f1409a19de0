#pragma once
/// Rules between keys (internal): checked after every source has been applied, since
/// either key of a pair may come from the file or from an override.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hrom/io/config.hpp"

namespace hrom::io_detail {

/// A broken rule: the keys that could be changed to mend it, first the rule's main
/// key, each with what it must be given the others (the text after "must be ").
struct RuleViolation {
  std::vector<std::pair<std::string, std::string>> keys;
};

/// The first broken rule between keys, or nothing. Assumes each key's own range holds.
std::optional<RuleViolation> check_rules_between_keys(const Config& config);

/// The rules check_rules_between_keys applies, one sentence each in the order it checks
/// them, for `hrom-walk --list-keys` and docs/config.md. A new rule adds its line here.
const std::vector<std::string>& rules_between_keys();

}  // namespace hrom::io_detail
