#pragma once
/// Helpers for end-to-end tests: run a command through the shell, capture its
/// output and exit code; read files; parse a flat one-line JSON object.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace hrom::test {

struct CommandResult {
  int exit_code = -1;
  std::string out;  ///< stdout (stderr too when the command redirects it)
};

/// Run `cmd` with /bin/sh, capturing stdout.
inline CommandResult run_command(const std::string& cmd) {
  CommandResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("popen failed: " + cmd);
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline bool file_exists(const std::string& path) { return std::ifstream(path).good(); }

/// A flat JSON object {"k": number | "string" | true | false | null, ...} as strings
/// (strings unquoted, without unescaping beyond \" and \\). Enough for the summary line.
inline std::map<std::string, std::string> parse_flat_json(const std::string& text) {
  std::map<std::string, std::string> m;
  size_t i = text.find('{');
  if (i == std::string::npos) throw std::runtime_error("no JSON object in: " + text);
  auto skip = [&] { while (i < text.size() && (text[i] == ' ' || text[i] == ',' || text[i] == '\n')) ++i; };
  auto read_string = [&] {
    std::string s;
    ++i;  // opening quote
    while (i < text.size() && text[i] != '"') {
      if (text[i] == '\\' && i + 1 < text.size()) ++i;
      s += text[i++];
    }
    ++i;
    return s;
  };
  ++i;
  for (;;) {
    skip();
    if (i >= text.size() || text[i] == '}') break;
    const std::string key = read_string();
    while (text[i] == ' ' || text[i] == ':') ++i;
    std::string val;
    if (text[i] == '"') val = read_string();
    else
      while (i < text.size() && text[i] != ',' && text[i] != '}') val += text[i++];
    m[key] = val;
  }
  return m;
}

/// CSV with a header: column names and rows of numbers.
struct Csv {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int col(const std::string& name) const {
    for (size_t k = 0; k < columns.size(); ++k)
      if (columns[k] == name) return static_cast<int>(k);
    throw std::runtime_error("no CSV column " + name);
  }
};

inline Csv parse_csv(const std::string& text) {
  Csv c;
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line)) return c;
  std::stringstream hs(line);
  std::string cell;
  while (std::getline(hs, cell, ',')) c.columns.push_back(cell);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream rs(line);
    while (std::getline(rs, cell, ',')) row.push_back(std::stod(cell));
    c.rows.push_back(std::move(row));
  }
  return c;
}

}  // namespace hrom::test
