/// Ipopt's option registry, copied once into plain data: Ipopt's SmartPtr reference
/// counts are not atomic, so configs validated on several threads at once must not share
/// Ipopt objects; after the copy nothing of Ipopt's is touched.
#include "hrom/solvers/ipopt/registry.hpp"

#include <IpIpoptApplication.hpp>
#include <IpRegOptions.hpp>

#include <charconv>
#include <map>
#include <stdexcept>

namespace hrom::solvers {
namespace {

struct OptionInfo {
  IpoptOptionType type = IpoptOptionType::string;
  bool has_lower = false, has_upper = false;
  bool lower_strict = false, upper_strict = false;
  double lower = 0.0, upper = 0.0;  ///< numbers; integers' bounds are inclusive
  int lower_int = 0, upper_int = 0;
  std::vector<std::string> strings;  ///< allowed strings; "*" allows any
};

std::map<std::string, OptionInfo> read_registry() {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  std::map<std::string, OptionInfo> out;
  for (const auto& [name, option] : app->RegOptions()->RegisteredOptionsList()) {
    OptionInfo info;
    switch (option->Type()) {
      case Ipopt::OT_Number:
        info.type = IpoptOptionType::number;
        info.has_lower = option->HasLower();
        info.has_upper = option->HasUpper();
        if (info.has_lower) {
          info.lower = option->LowerNumber();
          info.lower_strict = option->LowerStrict();
        }
        if (info.has_upper) {
          info.upper = option->UpperNumber();
          info.upper_strict = option->UpperStrict();
        }
        break;
      case Ipopt::OT_Integer:
        info.type = IpoptOptionType::integer;
        info.has_lower = option->HasLower();
        info.has_upper = option->HasUpper();
        if (info.has_lower) info.lower_int = option->LowerInteger();
        if (info.has_upper) info.upper_int = option->UpperInteger();
        break;
      case Ipopt::OT_String:
        info.type = IpoptOptionType::string;
        for (const auto& entry : option->GetValidStrings()) info.strings.push_back(entry.value_);
        break;
      default: continue;  // OT_Unknown: nothing a config could set
    }
    out.emplace(name, std::move(info));
  }
  return out;
}

const std::map<std::string, OptionInfo>& registry() {
  static const std::map<std::string, OptionInfo> r = read_registry();
  return r;
}

const OptionInfo& info_of(const std::string& name) {
  auto it = registry().find(name);
  if (it == registry().end()) throw std::invalid_argument("collocation: Ipopt has no option '" + name + "'");
  return it->second;
}

/// Shortest round-trip text, as the config's own numbers are written.
std::string format_double(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string number_range(const OptionInfo& o) {
  if (o.has_lower && o.has_upper)
    return std::string("in ") + (o.lower_strict ? "(" : "[") + format_double(o.lower) + ", " + format_double(o.upper) +
           (o.upper_strict ? ")" : "]");
  if (o.has_lower) return (o.lower_strict ? "> " : ">= ") + format_double(o.lower);
  if (o.has_upper) return (o.upper_strict ? "< " : "<= ") + format_double(o.upper);
  return "";
}

std::string integer_range(const OptionInfo& o) {
  if (o.has_lower && o.has_upper)
    return "in [" + std::to_string(o.lower_int) + ", " + std::to_string(o.upper_int) + "]";
  if (o.has_lower) return ">= " + std::to_string(o.lower_int);
  if (o.has_upper) return "<= " + std::to_string(o.upper_int);
  return "";
}

std::string with_range(const std::string& what, const std::string& range) {
  return range.empty() ? what : what + " " + range;
}

}  // namespace

const std::vector<std::string>& ipopt_option_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& [name, info] : registry()) v.push_back(name);
    return v;
  }();
  return names;
}

std::optional<IpoptOptionType> ipopt_option_type(const std::string& name) {
  auto it = registry().find(name);
  if (it == registry().end()) return std::nullopt;
  return it->second.type;
}

std::vector<std::string> ipopt_option_choices(const std::string& name) {
  const OptionInfo& o = info_of(name);
  return o.type == IpoptOptionType::string ? o.strings : std::vector<std::string>{};
}

std::optional<std::string> ipopt_option_problem(const std::string& name, const IpoptOption& value) {
  const OptionInfo& o = info_of(name);
  if (name == "option_file_name")  // see solve_nlp: Ipopt is given its options, never a file
    return std::string("not set: hrom passes Ipopt no options file (and never reads ./ipopt.opt); "
                       "give each option in this map");
  switch (o.type) {
    case IpoptOptionType::number: {
      const std::string allowed = with_range("a number", number_range(o));
      const auto* v = std::get_if<double>(&value);
      if (v == nullptr) return allowed;
      const bool ok = (!o.has_lower || (o.lower_strict ? *v > o.lower : *v >= o.lower)) &&
                      (!o.has_upper || (o.upper_strict ? *v < o.upper : *v <= o.upper));
      return ok ? std::nullopt : std::optional<std::string>(allowed);
    }
    case IpoptOptionType::integer: {
      const std::string allowed = with_range("an integer", integer_range(o));
      const auto* v = std::get_if<int>(&value);
      if (v == nullptr) return allowed;
      const bool ok = (!o.has_lower || *v >= o.lower_int) && (!o.has_upper || *v <= o.upper_int);
      return ok ? std::nullopt : std::optional<std::string>(allowed);
    }
    case IpoptOptionType::string: {
      std::string allowed = "one of";
      for (std::size_t i = 0; i < o.strings.size(); ++i) allowed += (i ? ", " : " ") + o.strings[i];
      const auto* v = std::get_if<std::string>(&value);
      if (v == nullptr) return allowed;
      for (const std::string& s : o.strings)
        if (s == "*" || s == *v) return std::nullopt;
      return allowed;
    }
  }
  return std::nullopt;
}

}  // namespace hrom::solvers
