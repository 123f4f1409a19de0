/// Locale-independent number text, JSON lines and CSV rows (see output.hpp).
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "hrom/io/output.hpp"

namespace hrom {

std::string format_double(double v, int significant_digits) {
  if (significant_digits < 0 || significant_digits > 17)
    throw std::invalid_argument("format_double: significant_digits must be in 0..17, got " +
                                std::to_string(significant_digits));
  if (std::isnan(v)) return "nan";  // to_chars may say "-nan"; the sign of a NaN means nothing
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // std::to_chars never consults a locale, unlike printf, strtod and iostreams.
  char buf[512];  // the longest fixed form of a double below 1e16 or a 17-digit scientific one
  std::to_chars_result r;
  if (significant_digits > 0) {
    r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, significant_digits);
  } else {
    // Shortest round-trip digits; written out in fixed notation when the decimal
    // exponent is in [-4, 16) (as Python's repr: 0.0001, 8000, 1000000000) and in
    // scientific notation otherwise (1e-05, 1e+16).
    r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
    const std::string sci(buf, r.ptr);
    const int exponent = std::stoi(sci.substr(sci.find('e') + 1));
    if (exponent < -4 || exponent >= 16) return sci;
    r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
  }
  if (r.ec != std::errc()) throw std::logic_error("format_double: buffer too small");
  return std::string(buf, r.ptr);
}

namespace {

/// Length of the valid UTF-8 sequence starting at s[i], or 0 when it is not valid
/// (stray continuation byte, overlong form, surrogate, above U+10FFFF, truncated).
std::size_t utf8_sequence_length(const std::string& s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char b0 = byte(i);
  std::size_t n;
  unsigned long cp;
  if (b0 < 0x80) return 1;
  if (b0 >= 0xC2 && b0 <= 0xDF) { n = 2; cp = b0 & 0x1Fu; }
  else if (b0 >= 0xE0 && b0 <= 0xEF) { n = 3; cp = b0 & 0x0Fu; }
  else if (b0 >= 0xF0 && b0 <= 0xF4) { n = 4; cp = b0 & 0x07u; }
  else return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((byte(i + k) & 0xC0u) != 0x80u) return 0;
    cp = (cp << 6) | (byte(i + k) & 0x3Fu);
  }
  if ((n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000)) return 0;  // overlong
  if (cp >= 0xD800 && cp <= 0xDFFF) return 0;                       // surrogate
  if (cp > 0x10FFFF) return 0;
  return n;
}

}  // namespace

std::string json_quote(const std::string& s) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(s.size() + 2);
  out += '"';
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    if (c >= 0x80) {
      const std::size_t n = utf8_sequence_length(s, i);
      if (n == 0) {
        out += "\\ufffd";  // JSON text must be UTF-8: replace what is not
        ++i;
      } else {
        out.append(s, i, n);
        i += n;
      }
      continue;
    }
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20 || c == 0x7F) {
          out += "\\u00";
          out += kHex[c >> 4];
          out += kHex[c & 0xF];
        } else {
          out += static_cast<char>(c);
        }
    }
    ++i;
  }
  out += '"';
  return out;
}

JsonLine& JsonLine::add_raw(const std::string& key, std::string json_value) {
  for (const auto& f : fields_)
    if (f.first == key) throw std::invalid_argument("JsonLine: key '" + key + "' added twice");
  fields_.emplace_back(key, std::move(json_value));
  return *this;
}

JsonLine& JsonLine::add(const std::string& key, const std::string& value) { return add_raw(key, json_quote(value)); }
JsonLine& JsonLine::add(const std::string& key, const char* value) {
  return value ? add_raw(key, json_quote(value)) : add_null(key);
}
JsonLine& JsonLine::add(const std::string& key, double value) {
  return std::isfinite(value) ? add_raw(key, format_double(value)) : add_null(key);
}
JsonLine& JsonLine::add(const std::string& key, bool value) { return add_raw(key, value ? "true" : "false"); }
JsonLine& JsonLine::add_null(const std::string& key) { return add_raw(key, "null"); }

std::string JsonLine::str() const {
  std::string out = "{";
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    if (i > 0) out += ',';
    out += json_quote(fields_[i].first);
    out += ':';
    out += fields_[i].second;
  }
  out += '}';
  return out;
}

CsvFormatter::CsvFormatter(int significant_digits) : digits_(significant_digits) {
  format_double(0.0, digits_);  // reject a bad digit count now, not at the first row
}

std::string CsvFormatter::header(const std::vector<std::string>& names) const {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += ',';
    const std::string& n = names[i];
    if (n.find_first_of(",\"\r\n") == std::string::npos) {
      out += n;
    } else {
      out += '"';
      for (char c : n) {
        if (c == '"') out += '"';  // RFC 4180: a quote inside quotes is doubled
        out += c;
      }
      out += '"';
    }
  }
  return out;
}

void CsvFormatter::row(std::string& line, const double* values, std::size_t count) const {
  line.clear();
  for (std::size_t i = 0; i < count; ++i) {
    if (i > 0) line += ',';
    line += format_double(values[i], digits_);
  }
}

std::string CsvFormatter::row(const std::vector<double>& values) const {
  std::string line;
  row(line, values.data(), values.size());
  return line;
}

}  // namespace hrom
