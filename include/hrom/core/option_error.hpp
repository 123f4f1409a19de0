#pragma once
/// \file
/// The error every module throws when one of its options cannot work, whoever set it
/// (a config file, `--set`, or code): it names the option by its dotted config key.
#include <stdexcept>
#include <string>

namespace hrom {

/// A bad option: `key` (dotted, as the config writes it) and a message saying what is
/// wrong and what is allowed. io's loader throws it as ConfigError (the same type).
class OptionError : public std::runtime_error {
 public:
  /// An error about `key` (dotted, "" when it concerns no single key) with the full message.
  OptionError(std::string key, const std::string& message) : std::runtime_error(message), key_(std::move(key)) {}
  /// The dotted key the error is about, e.g. "terrain.width" ("" for none).
  const std::string& key() const { return key_; }

 private:
  std::string key_;
};

}  // namespace hrom
