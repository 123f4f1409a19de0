#pragma once
/// \file
/// Loading the walk's parameters: one YAML tree of named values with units, any key
/// overridable by `key=value` strings (dotted keys, YAML values), validated into the
/// typed options each module takes. Errors name the key, the value and what is allowed.
#include <stdexcept>
#include <string>
#include <vector>

#include "hrom/control/control_options.hpp"
#include "hrom/control/ocp_options.hpp"
#include "hrom/core/model.hpp"
#include "hrom/core/option_error.hpp"
#include "hrom/sim/sim_options.hpp"

namespace hrom {

/// Everything a walk needs, as typed values: the simulator's WalkSetup (model, init,
/// gait, joints, sim, fall) and the thrust controllers' options.
struct Config : WalkSetup {
  /// The PD thrust controller (`pd.*`).
  PdThrustOptions pd;
  ThrustOcpOptions ocp;  ///< the optimal controllers' problem (`ocp.*`)
  MpcOptions mpc;        ///< the receding horizon (`mpc.*`)
};

/// A configuration error: the option error of core/option_error.hpp, which the modules
/// throw for their own options, so that one catch serves a loaded and a coded config.
using ConfigError = OptionError;

/// Load the YAML file `path`, apply `overrides` ("key=value", applied in order),
/// and validate. Throws ConfigError on any problem (unreadable file, unknown key,
/// wrong type or length, value out of range).
Config load_config(const std::string& path, const std::vector<std::string>& overrides = {});

/// Same, from YAML text (for tests and programs that build their config in memory).
Config load_config_from_string(const std::string& yaml_text,
                               const std::vector<std::string>& overrides = {});

/// Same, with `source_name` as the name errors give the text (e.g. "<stdin>");
/// the two-argument form calls it "<string>".
Config load_config_from_string(const std::string& yaml_text, const std::vector<std::string>& overrides,
                               const std::string& source_name);

/// Check a Config built in code by the same rules the loader applies (ranges of every
/// key, then the rules between keys). Errors name `source_name` as the source.
/// Throws ConfigError.
void validate_config(const Config& config, const std::string& source_name = "config");

/// The config as YAML text with every key (sections in the order of config_keys()),
/// numbers in shortest round-trip form: load_config_from_string(config_to_yaml(c))
/// gives back c exactly. For writing the effective config next to a run's outputs.
std::string config_to_yaml(const Config& config);

/// The value of one dotted key in `config` as YAML flow text ("8000", "[50, 20, 0.5]",
/// "beam"), for help texts and logs. Throws ConfigError for an unknown key (with the
/// nearest valid key suggested).
std::string config_value_text(const Config& config, const std::string& key);

/// The shipped default config file: $HROM_CONFIG_DIR's husky_carbon.yaml when that
/// variable is set (ConfigError when the folder lacks it), else the husky_carbon.yaml of
/// the first folder of default_config_dirs() that has one (ConfigError naming every
/// file tried when none has).
std::string default_config_path();

/// The folders default_config_path() searches when $HROM_CONFIG_DIR is not set, in
/// order: config_search_order() for the running program (/proc/self/exe) and the
/// folders this library was configured with.
std::vector<std::string> default_config_dirs();

/// The search order for a program at `exe_path` (absolute, links resolved; empty when
/// unknown) and a library built in `build_dir` from the config files in
/// `source_config_dir`, to be installed in `install_config_dir` (any may be empty):
///   1. `<exe's folder>/../share/hrom/config` (an installed program's own prefix);
///   2. for a program inside `build_dir` (hrom's tests and apps): `source_config_dir`;
///   3. `install_config_dir` (the configured install prefix's share/hrom/config);
///   4. for any other program: `source_config_dir`, last.
std::vector<std::string> config_search_order(const std::string& exe_path, const std::string& build_dir,
                                             const std::string& source_config_dir,
                                             const std::string& install_config_dir);

/// Every key the config understands, with its unit and meaning, for help and docs.
struct ConfigKeyInfo {
  /// Dotted key, unit ("-" for dimensionless, "" for a choice) and one-line meaning.
  ///@{
  std::string key, unit, description;
  ///@}
};
/// The keys in the order of the config file and docs/config.md (the loader's schema).
const std::vector<ConfigKeyInfo>& config_keys();

}  // namespace hrom
