#pragma once
/// Inputs of known, reported bugs that the fuzz targets skip, so that a run goes on
/// finding new problems instead of the same one every time. Each is listed in
/// docs/robustness.md with its reproducer; HROM_FUZZ_KEEP_KNOWN=1 turns the skipping
/// off (to check a fix: the seeds named after the bugs then fail at once).
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/parser.h>
#include <yaml-cpp/yaml.h>

namespace hrom_fuzz {

inline bool keep_known() {
  static const bool keep = [] {
    const char* k = std::getenv("HROM_FUZZ_KEEP_KNOWN");
    return k && *k == '1';
  }();
  return keep;
}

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

/// Known bug 1 (yaml-cpp 0.7, jbeder/yaml-cpp#1040, fixed upstream in 0.8 by #1318 and
/// #1319): on a stray ',' at block level ("," or "{a: 1},") YAML::LoadAll never returns,
/// handing out empty documents forever while memory grows; hrom's loader calls LoadAll.
/// Detected by counting documents with a bound.
inline bool yaml_cpp_loadall_loops(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  NoEvents events;
  try {
    for (int docs = 0; docs < 1000; ++docs)
      if (!parser.HandleNextDocument(events)) return false;
  } catch (const YAML::Exception&) {
    return false;  // the loader reports it
  }
  return true;
}

/// True when `node` reaches one of its ancestors (an alias inside its own anchor).
inline bool cyclic(const YAML::Node& node, std::vector<YAML::Node>& path, long& budget) {
  if (--budget < 0 || !(node.IsMap() || node.IsSequence())) return false;
  for (const YAML::Node& a : path)
    if (a.is(node)) return true;
  path.push_back(node);
  bool found = false;
  for (auto it = node.begin(); it != node.end() && !found; ++it) {
    if (node.IsMap())
      found = cyclic(it->first, path, budget) || cyclic(it->second, path, budget);
    else
      found = cyclic(*it, path, budget);
  }
  path.pop_back();
  return found;
}

/// Known bug 2 (hrom, src/io, reported): a YAML alias inside its own anchor makes a
/// cyclic node graph, and the loader recurses along it until the stack overflows
/// (Loader::apply_node in config.cpp for a map, `body: &a {x: *a}`; describe_node in
/// config_value.cpp for a list, `init: {euler: &a [1, *a, 2]}`).
inline bool has_cyclic_alias(const std::vector<YAML::Node>& docs) {
  long budget = 200000;  // nodes visited at most (aliases can make a DAG exponential)
  for (const YAML::Node& d : docs) {
    std::vector<YAML::Node> path;
    if (cyclic(d, path, budget)) return true;
  }
  return false;
}

/// Config text that hits a known bug.
inline bool known_config_bug(const std::string& text) {
  if (keep_known()) return false;
  if (yaml_cpp_loadall_loops(text)) return true;
  try {
    return has_cyclic_alias(YAML::LoadAll(text));
  } catch (const YAML::Exception&) {
    return false;
  }
}

/// A "key=value" override whose value hits a known bug (values are read with YAML::Load).
inline bool known_override_bug(const std::string& arg) {
  if (keep_known()) return false;
  const std::size_t eq = arg.find('=');
  if (eq == std::string::npos) return false;
  try {
    return has_cyclic_alias({YAML::Load(arg.substr(eq + 1))});
  } catch (const YAML::Exception&) {
    return false;
  }
}

}  // namespace hrom_fuzz
