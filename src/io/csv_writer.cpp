/// CsvRowWriter: the rows' text made and written on a thread of its own (see csv_writer.hpp).
#include "hrom/io/csv_writer.hpp"

#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>

namespace hrom {

CsvRowWriter::CsvRowWriter(std::ostream& os, const CsvFormatter& fmt, std::size_t columns,
                           std::size_t rows_per_block, std::size_t max_blocks_queued)
    : os_(os), fmt_(fmt), columns_(columns), block_values_(columns * rows_per_block), max_queued_(max_blocks_queued) {
  if (columns == 0 || rows_per_block == 0 || max_blocks_queued == 0)
    throw std::invalid_argument("CsvRowWriter: columns (" + std::to_string(columns) + "), rows_per_block (" +
                                std::to_string(rows_per_block) + ") and max_blocks_queued (" +
                                std::to_string(max_blocks_queued) + ") must be at least 1");
  current_.reserve(block_values_);
  writer_ = std::thread([this] { run(); });
}

CsvRowWriter::~CsvRowWriter() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
    full_.clear();  // unfinished: what is still queued is not written
  }
  wake_writer_.notify_one();
  if (writer_.joinable()) writer_.join();
}

void CsvRowWriter::push(const double* values) {
  if (finished_) throw std::logic_error("CsvRowWriter: push() after finish()");
  current_.insert(current_.end(), values, values + columns_);
  ++rows_;
  if (current_.size() >= block_values_) hand_over();
}

void CsvRowWriter::hand_over() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_caller_.wait(lock, [this] { return error_ || full_.size() < max_queued_; });
    if (error_) std::rethrow_exception(error_);
    full_.push_back(std::move(current_));
    current_ = {};
    if (!empty_.empty()) {
      current_ = std::move(empty_.back());
      empty_.pop_back();
    }
  }
  wake_writer_.notify_one();
  current_.reserve(block_values_);
}

void CsvRowWriter::finish() {
  if (finished_) return;
  finished_ = true;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!current_.empty() && !error_) full_.push_back(std::move(current_));
    stop_ = true;
  }
  wake_writer_.notify_one();
  writer_.join();
  if (error_) std::rethrow_exception(error_);
}

void CsvRowWriter::run() {
  std::string text, line;
  for (;;) {
    std::vector<double> block;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_writer_.wait(lock, [this] { return stop_ || !full_.empty(); });
      if (full_.empty()) return;  // stopped, and every block written
      block = std::move(full_.front());
      full_.pop_front();
    }
    wake_caller_.notify_one();
    try {
      text.clear();
      for (std::size_t i = 0; i < block.size(); i += columns_) {
        fmt_.row(line, block.data() + i, columns_);
        text += line;
        text += '\n';
      }
      os_.write(text.data(), static_cast<std::streamsize>(text.size()));
    } catch (...) {
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        error_ = std::current_exception();
        full_.clear();
      }
      wake_caller_.notify_one();
      return;
    }
    block.clear();
    const std::lock_guard<std::mutex> lock(mutex_);
    empty_.push_back(std::move(block));
  }
}

}  // namespace hrom
