// CsvRowWriter: the rows its thread writes are the bytes of formatting them in the
// caller's thread; errors of the writer thread reach the caller.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <utility>
#include <vector>

#include "hrom/io/csv_writer.hpp"

namespace {

/// `rows` rows of `cols` numbers over many magnitudes, with a NaN and infinities.
std::vector<double> sample_rows(std::size_t rows, std::size_t cols) {
  std::vector<double> v(rows * cols);
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = std::sin(0.37 * static_cast<double>(i)) * std::pow(10.0, static_cast<double>(i % 13) - 6.0);
  if (v.size() > 7) {
    v[3] = std::numeric_limits<double>::quiet_NaN();
    v[5] = std::numeric_limits<double>::infinity();
    v[7] = -std::numeric_limits<double>::infinity();
  }
  return v;
}

std::string in_caller_thread(const std::vector<double>& v, std::size_t cols, const hrom::CsvFormatter& fmt) {
  std::string out, line;
  for (std::size_t i = 0; i < v.size(); i += cols) {
    fmt.row(line, v.data() + i, cols);
    out += line + '\n';
  }
  return out;
}

/// A stream buffer whose device is full after `capacity` characters.
class FullDevice : public std::streambuf {
 public:
  explicit FullDevice(std::size_t capacity) : left_(capacity) {}

 protected:
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    if (left_ == 0) return traits_type::eof();
    --left_;
    return c;
  }
  std::streamsize xsputn(const char*, std::streamsize n) override {
    const std::streamsize k = std::min<std::streamsize>(n, static_cast<std::streamsize>(left_));
    left_ -= static_cast<std::size_t>(k);
    return k;
  }

 private:
  std::size_t left_;
};

}  // namespace

TEST_CASE("CsvRowWriter writes the bytes of formatting each row in the caller's thread", "[io][csv]") {
  const std::size_t cols = 103;
  for (int digits : {9, 0}) {
    const hrom::CsvFormatter fmt(digits);
    for (std::size_t rows : {std::size_t{0}, std::size_t{1}, std::size_t{63}, std::size_t{64}, std::size_t{701}}) {
      const std::vector<double> v = sample_rows(rows, cols);
      const std::string expected = in_caller_thread(v, cols, fmt);
      // Blocks of one row and a queue of one block make the caller wait for the writer.
      for (auto [per_block, queued] : {std::pair<std::size_t, std::size_t>{64, 64}, {1, 1}, {5, 2}}) {
        CAPTURE(digits, rows, per_block, queued);
        std::ostringstream os;
        hrom::CsvRowWriter w(os, fmt, cols, per_block, queued);
        for (std::size_t i = 0; i < rows; ++i) w.push(v.data() + i * cols);
        w.finish();
        CHECK(w.rows() == rows);
        CHECK(os.str() == expected);
        w.finish();  // a second finish does nothing
        CHECK(os.str() == expected);
      }
    }
  }
}

TEST_CASE("CsvRowWriter: the writer thread's error reaches push() or finish()", "[io][csv]") {
  const hrom::CsvFormatter fmt;
  const std::size_t cols = 4;
  const std::vector<double> v = sample_rows(200, cols);
  FullDevice device(100);  // room for about two rows
  std::ostream os(&device);
  os.exceptions(std::ios::badbit);
  hrom::CsvRowWriter w(os, fmt, cols, 2, 1);
  bool thrown = false;
  try {
    for (std::size_t i = 0; i < 200; ++i) w.push(v.data() + i * cols);
    w.finish();
  } catch (const std::ios_base::failure&) {
    thrown = true;
  }
  CHECK(thrown);
}

TEST_CASE("CsvRowWriter: a stream without exceptions fails as a plain stream does", "[io][csv]") {
  // What AtomicFile's stream does: the failure is a bad stream, found when the file is finished.
  const hrom::CsvFormatter fmt;
  FullDevice device(10);
  std::ostream os(&device);
  const std::vector<double> v = sample_rows(10, 3);
  hrom::CsvRowWriter w(os, fmt, 3, 4);
  for (std::size_t i = 0; i < 10; ++i) w.push(v.data() + i * 3);
  w.finish();
  CHECK(os.bad());
}

TEST_CASE("CsvRowWriter refuses empty rows and blocks, and a push after finish", "[io][csv]") {
  const hrom::CsvFormatter fmt;
  std::ostringstream os;
  CHECK_THROWS_WITH(hrom::CsvRowWriter(os, fmt, 0),
                    Catch::Contains("columns (0)") && Catch::Contains("must be at least 1"));
  CHECK_THROWS_WITH(hrom::CsvRowWriter(os, fmt, 3, 0), Catch::Contains("rows_per_block (0)"));
  CHECK_THROWS_WITH(hrom::CsvRowWriter(os, fmt, 3, 4, 0), Catch::Contains("max_blocks_queued (0)"));
  hrom::CsvRowWriter w(os, fmt, 2);
  const double row[2] = {1.0, 2.0};
  w.push(row);
  w.finish();
  CHECK(os.str() == "1,2\n");
  CHECK_THROWS_AS(w.push(row), std::logic_error);
}

TEST_CASE("CsvRowWriter destroyed before finish() stops its thread", "[io][csv]") {
  // An error in the walk ends the run before finish(): the writer must not hang or
  // touch the stream after it is gone (the sanitizer build checks the latter).
  const hrom::CsvFormatter fmt;
  const std::vector<double> v = sample_rows(500, 8);
  for (int k = 0; k < 20; ++k) {
    auto os = std::make_unique<std::ostringstream>();
    {
      hrom::CsvRowWriter w(*os, fmt, 8, 3, 2);
      for (std::size_t i = 0; i < 500; ++i) w.push(v.data() + i * 8);
    }
    os.reset();
  }
  SUCCEED("no hang, no use after free");
}
