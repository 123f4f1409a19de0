/// Locale-independent number text, JSON lines and CSV rows (see output.hpp).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "hrom/io/output.hpp"

namespace hrom {
namespace {

/// 10^0 .. 10^22, every one exact in a double.
constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                               1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

/// "00" "01" .. "99".
constexpr char kDigitPairs[201] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

/// Writes finite v with P <= 9 significant digits exactly as std::to_chars(general, P)
/// does and returns the end, or returns nullptr where this shortcut cannot be sure of
/// the same digits: then the caller asks std::to_chars.
///
/// Why it is faster and still exact: the P digits are the integer nearest to
/// |v| 10^(P-1-X) (X the decimal exponent), and that product in double arithmetic is
/// off by at most half an ulp, below 10^P 2^-53 (1.1e-7 for P = 9). So where the
/// product's fraction is farther than 10^P 1e-15 from one half, it rounds to the same
/// integer as the exact value; a (near) tie, an exponent that does not settle, or a
/// power of ten outside 10^+-22 takes the exact path. The CSV rows are such numbers,
/// 100 to a row (docs/performance.md).
template <int P>
char* general_digits_fast(char* out, double v) {
  if (v == 0.0) {
    if (std::signbit(v)) *out++ = '-';
    *out++ = '0';
    return out;
  }
  const double a = std::fabs(v), lo = kPow10[P - 1], hi = kPow10[P];
  // The binary exponent from the bits (frexp and floor are library calls here): a in
  // [2^e, 2^(e+1)); a subnormal takes the exact path.
  std::uint64_t bits = 0;
  std::memcpy(&bits, &a, sizeof bits);
  const int biased = static_cast<int>(bits >> 52);
  if (biased == 0) return nullptr;
  const int e = biased - 1023;
  // floor(e log10(2)) to within one (78913 / 2^18 is log10(2) to 8e-7), on non-negative
  // integers: log10(a) to within two, which the loop below corrects.
  int X = (e * 78913 + (1 << 30)) / (1 << 18) - (1 << 12);
  double p = 0.0;
  bool settled = false;
  for (int attempt = 0; attempt < 4 && !settled; ++attempt) {
    const int k = P - 1 - X;
    if (k > 22 || k < -22) return nullptr;
    p = k >= 0 ? a * kPow10[k] : a / kPow10[-k];
    if (p >= hi)
      ++X;
    else if (p < lo)
      --X;
    else
      settled = true;
  }
  if (!settled) return nullptr;
  double m = static_cast<double>(static_cast<std::int64_t>(p));  // floor: 0 < p < 2^30
  const double frac = p - m;                                      // exact
  if (std::fabs(frac - 0.5) <= hi * 1e-15) return nullptr;
  if (frac > 0.5) m += 1.0;
  if (m >= hi) {  // rounded up to 10^P: one digit, the next exponent
    m = lo;
    ++X;
  }
  // The P digits, two at a time from the right (a division by 100 per pair, not by 10
  // per digit).
  char digits[10];
  auto n = static_cast<std::uint32_t>(m);
  int end = P;
  for (; end >= 2; end -= 2, n /= 100) std::memcpy(digits + end - 2, kDigitPairs + 2 * (n % 100), 2);
  if (end == 1) digits[0] = static_cast<char>('0' + n);
  int nd = P;
  while (nd > 1 && digits[nd - 1] == '0') --nd;  // %g drops trailing zeros
  if (v < 0) *out++ = '-';
  if (X < -4 || X >= P) {  // scientific: d[.ddd]e+XX
    *out++ = digits[0];
    if (nd > 1) {
      *out++ = '.';
      for (int i = 1; i < nd; ++i) *out++ = digits[i];
    }
    *out++ = 'e';
    *out++ = X < 0 ? '-' : '+';
    const int ax = X < 0 ? -X : X;
    if (ax >= 100) *out++ = static_cast<char>('0' + ax / 100);
    *out++ = static_cast<char>('0' + ax / 10 % 10);
    *out++ = static_cast<char>('0' + ax % 10);
  } else if (X >= 0) {  // ddd[.ddd]
    for (int i = 0; i <= X; ++i) *out++ = i < nd ? digits[i] : '0';
    if (nd > X + 1) {
      *out++ = '.';
      for (int i = X + 1; i < nd; ++i) *out++ = digits[i];
    }
  } else {  // 0.000ddd
    *out++ = '0';
    *out++ = '.';
    for (int i = 0; i < -X - 1; ++i) *out++ = '0';
    for (int i = 0; i < nd; ++i) *out++ = digits[i];
  }
  return out;
}

/// Writes v with P >= 1 significant digits (std::to_chars's general form) into buf
/// (`size` chars, at least 32: the longest such text is 24) and returns the end: by
/// general_digits_fast where it is sure.
char* general_digits(char* buf, std::size_t size, double v, int P) {
  char* end = nullptr;
  switch (P) {  // P a constant inside: the digit loops unroll
    case 1: end = general_digits_fast<1>(buf, v); break;
    case 2: end = general_digits_fast<2>(buf, v); break;
    case 3: end = general_digits_fast<3>(buf, v); break;
    case 4: end = general_digits_fast<4>(buf, v); break;
    case 5: end = general_digits_fast<5>(buf, v); break;
    case 6: end = general_digits_fast<6>(buf, v); break;
    case 7: end = general_digits_fast<7>(buf, v); break;
    case 8: end = general_digits_fast<8>(buf, v); break;
    case 9: end = general_digits_fast<9>(buf, v); break;
    default: break;
  }
  if (end) return end;
  const std::to_chars_result r = std::to_chars(buf, buf + size, v, std::chars_format::general, P);
  if (r.ec != std::errc()) throw std::logic_error("format_double: buffer too small");
  return r.ptr;
}

}  // namespace

std::string format_double(double v, int significant_digits) {
  if (significant_digits < 0 || significant_digits > 17)
    throw std::invalid_argument("format_double: significant_digits must be in 0..17, got " +
                                std::to_string(significant_digits));
  if (std::isnan(v)) return "nan";  // to_chars may say "-nan"; the sign of a NaN means nothing
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // std::to_chars never consults a locale, unlike printf, strtod and iostreams.
  char buf[512];  // the longest fixed form of a double below 1e16 or a 17-digit scientific one
  if (significant_digits > 0) return std::string(buf, general_digits(buf, sizeof buf, v, significant_digits));
  // Shortest round-trip digits; written out in fixed notation when the decimal
  // exponent is in [-4, 16) (as Python's repr: 0.0001, 8000, 1000000000) and in
  // scientific notation otherwise (1e-05, 1e+16).
  std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific);
  const std::string sci(buf, r.ptr);
  const int exponent = std::stoi(sci.substr(sci.find('e') + 1));
  if (exponent < -4 || exponent >= 16) return sci;
  r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed);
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
  if (digits_ == 0) {
    for (std::size_t i = 0; i < count; ++i) {
      if (i > 0) line += ',';
      line += format_double(values[i], 0);
    }
    return;
  }
  // format_double's text written in place: at most kWidth chars a number and its comma.
  constexpr std::size_t kWidth = 33;
  line.resize(count * kWidth);
  char* out = line.data();
  for (std::size_t i = 0; i < count; ++i) {
    if (i > 0) *out++ = ',';
    const double v = values[i];
    if (std::isfinite(v)) {
      out = general_digits(out, kWidth - 1, v, digits_);
    } else {
      const std::string text = format_double(v, digits_);
      out = std::copy(text.begin(), text.end(), out);
    }
  }
  line.resize(static_cast<std::size_t>(out - line.data()));
}

std::string CsvFormatter::row(const std::vector<double>& values) const {
  std::string line;
  row(line, values.data(), values.size());
  return line;
}

}  // namespace hrom
