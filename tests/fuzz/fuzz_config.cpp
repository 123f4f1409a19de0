// libFuzzer target: arbitrary bytes as a config file's text.
// hrom::load_config_from_string must either return a Config or throw hrom::ConfigError;
// any other exception, a crash, a hang or a sanitizer report is a finding.
// Built and run by tests/fuzz/run.sh.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/parser.h>

#include "hrom/io/config.hpp"

namespace {

/// Ignores every event; only the documents are counted.
struct NoEvents : YAML::EventHandler {
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

/// Known yaml-cpp 0.7 bug (jbeder/yaml-cpp#1040, fixed upstream in 0.8 by PRs #1318 and
/// #1319): on a stray ',' at block level ("," or "{a: 1},") YAML::LoadAll never returns,
/// its parser handing out empty documents forever while memory grows. hrom's loader
/// calls LoadAll, so such text hangs load_config (reported; see docs/robustness.md).
/// Skipped here, by counting documents with a bound, so the fuzzer keeps finding
/// other problems; set HROM_FUZZ_KEEP_KNOWN=1 to fuzz into it anyway.
bool hits_known_yaml_cpp_loop(const std::string& text) {
  static const bool keep = [] {
    const char* k = std::getenv("HROM_FUZZ_KEEP_KNOWN");
    return k && *k == '1';
  }();
  if (keep) return false;
  std::istringstream in(text);
  YAML::Parser parser(in);
  NoEvents events;
  try {
    for (int docs = 0; docs < 1000; ++docs)
      if (!parser.HandleNextDocument(events)) return false;
  } catch (const YAML::Exception&) {
    return false;  // the loader will report it
  }
  return true;  // 1000 documents: the loop
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (hits_known_yaml_cpp_loop(text)) return 0;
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
