// libFuzzer target: arbitrary bytes as a config file's text.
// hrom::load_config_from_string must either return a Config or throw hrom::ConfigError;
// any other exception, a crash, a hang or a sanitizer report is a finding.
// Built and run by tests/fuzz/run.sh.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "hrom/io/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const hrom::Config c = hrom::load_config_from_string(text, {}, "<fuzz>");
    // A config that loads must survive the round trip through YAML exactly.
    const std::string yaml = hrom::config_to_yaml(c);
    const hrom::Config again = hrom::load_config_from_string(yaml, {}, "<fuzz round trip>");
    if (hrom::config_to_yaml(again) != yaml) {
      std::fprintf(stderr, "fuzz_config: config_to_yaml round trip differs:\n%s\n", yaml.c_str());
      std::abort();
    }
  } catch (const hrom::ConfigError& e) {
    if (std::string(e.what()).empty()) {
      std::fprintf(stderr, "fuzz_config: ConfigError with an empty message\n");
      std::abort();
    }
  }
  // Anything else propagates: libFuzzer reports an uncaught exception as a crash.
  return 0;
}
