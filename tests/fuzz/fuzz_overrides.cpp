// libFuzzer target: arbitrary bytes as `--set` arguments. The input is split at
// newlines into override strings ("key=value" or anything else), applied in order to
// the shipped config/husky_carbon.yaml text. hrom::load_config_from_string must either
// return a Config or throw hrom::ConfigError; any other exception, a crash, a hang or a
// sanitizer report is a finding. Built and run by tests/fuzz/run.sh, which passes the
// config file's path in HROM_FUZZ_CONFIG.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "hrom/io/config.hpp"

namespace {

const std::string& default_config_text() {
  static const std::string text = [] {
    const char* path = std::getenv("HROM_FUZZ_CONFIG");
    if (!path || !*path) {
      std::fprintf(stderr, "fuzz_overrides: set HROM_FUZZ_CONFIG to config/husky_carbon.yaml\n");
      std::abort();
    }
    std::ifstream f(path, std::ios::binary);
    std::ostringstream ss;
    ss << f.rdbuf();
    if (!f || ss.str().empty()) {
      std::fprintf(stderr, "fuzz_overrides: cannot read %s\n", path);
      std::abort();
    }
    // The shipped file must load as it is, or every input would only test that error.
    (void)hrom::load_config_from_string(ss.str());
    return ss.str();
  }();
  return text;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)default_config_text();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> overrides;
  std::string cur;
  for (std::size_t i = 0; i < size; ++i) {
    const char ch = static_cast<char>(data[i]);
    if (ch == '\n') {
      overrides.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (!cur.empty() || overrides.empty()) overrides.push_back(cur);
  if (overrides.size() > 64) overrides.resize(64);  // a command line, not a file
  try {
    const hrom::Config c = hrom::load_config_from_string(default_config_text(), overrides, "<fuzz>");
    (void)hrom::config_value_text(c, "sim.dt");
  } catch (const hrom::ConfigError& e) {
    if (std::string(e.what()).empty()) {
      std::fprintf(stderr, "fuzz_overrides: ConfigError with an empty message\n");
      std::abort();
    }
  }
  return 0;
}
