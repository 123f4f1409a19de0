#pragma once
/// \file
/// CSV rows formatted and written by a thread of their own, so that a loop producing
/// them (the walk: 200 rows a second of 103 numbers) does not wait for the text.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <iosfwd>
#include <mutex>
#include <thread>
#include <vector>

#include "hrom/io/output.hpp"

namespace hrom {

/// Rows of `columns` numbers to `os`, each as CsvFormatter::row writes it followed by
/// '\n', in the order pushed: the same bytes as formatting and writing each row in the
/// caller's thread. push() copies the numbers into a block of `rows_per_block` rows;
/// a full block goes to the writer thread, which formats and writes it while the caller
/// goes on. When `max_blocks_queued` blocks wait (a writer slower than the rows: a slow
/// disk), push() waits for the writer, so the memory held stays bounded. Nothing but
/// the writer thread touches `os` between construction and finish(). Not thread-safe:
/// one thread pushes.
class CsvRowWriter {
 public:
  /// Starts the writer thread. `os` and `fmt` must outlive this object. Throws
  /// std::invalid_argument when `columns`, `rows_per_block` or `max_blocks_queued` is 0.
  CsvRowWriter(std::ostream& os, const CsvFormatter& fmt, std::size_t columns, std::size_t rows_per_block = 64,
               std::size_t max_blocks_queued = 64);
  /// Stops the writer thread; rows not yet written when finish() was not called are
  /// dropped (the output is then incomplete, as after any error: discard it).
  ~CsvRowWriter();
  CsvRowWriter(const CsvRowWriter&) = delete;
  CsvRowWriter& operator=(const CsvRowWriter&) = delete;

  /// Queue one row: `values` points at `columns` numbers, copied before return.
  /// Rethrows an exception the writer thread met (e.g. a stream that throws on failure).
  void push(const double* values);
  /// Write every row pushed, end the writer thread and return once `os` has all of them.
  /// Rethrows an exception the writer thread met. Calling push() afterwards is an error
  /// (std::logic_error); calling finish() again does nothing.
  void finish();
  /// Rows pushed so far.
  std::size_t rows() const { return rows_; }

 private:
  void run();        // the writer thread
  void hand_over();  // queue the current block and take an empty one

  std::ostream& os_;
  const CsvFormatter& fmt_;
  std::size_t columns_, block_values_, max_queued_;
  std::vector<double> current_;                  // the block being filled (caller's thread)
  std::size_t rows_ = 0;
  std::mutex mutex_;
  std::condition_variable wake_writer_, wake_caller_;
  std::deque<std::vector<double>> full_;         // blocks waiting to be written, oldest first
  std::vector<std::vector<double>> empty_;       // written blocks, for reuse
  std::exception_ptr error_;
  bool stop_ = false;                            // no more blocks will come
  bool finished_ = false;
  std::thread writer_;
};

}  // namespace hrom
