#pragma once
/// \file
/// The reference of every config key, generated from the schema the loader checks
/// values against: `hrom-walk --list-keys` prints it, docs/config.md is its Markdown.
#include <string>

#include "hrom/io/config.hpp"

namespace hrom {

/// Every key as a Markdown page, grouped by section: one table per section with the
/// key, its unit, its value in `defaults`, what the loader allows and what it means,
/// then the rules between keys. `defaults_name` says in the page where `defaults` came
/// from (e.g. "config/husky_carbon.yaml"). Deterministic: same schema and values, same
/// bytes.
std::string config_reference_markdown(const Config& defaults, const std::string& defaults_name);

/// The same as plain text for a terminal: per key one line `key [unit] = value` and an
/// indented line with what is allowed and what it means; then the rules between keys.
std::string config_reference_text(const Config& defaults);

}  // namespace hrom
