#pragma once
// A global C++ locale with a decimal comma, for tests that output and input text
// never depend on the locale.
#include <locale>
#include <string>

namespace hrom_test {

/// Numbers as de_DE writes them: decimal comma, '.' between thousands.
struct CommaDecimal : std::numpunct<char> {
  char do_decimal_point() const override { return ','; }
  char do_thousands_sep() const override { return '.'; }
  std::string do_grouping() const override { return "\3"; }
};

/// Installs CommaDecimal as the global locale for one scope (restored on exit).
struct CommaLocaleScope {
  std::locale old;
  CommaLocaleScope() : old(std::locale::global(std::locale(std::locale::classic(), new CommaDecimal))) {}
  ~CommaLocaleScope() { std::locale::global(old); }
};

}  // namespace hrom_test
