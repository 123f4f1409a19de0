#pragma once
/// \file
/// ParallelFor: the fork-join pool behind Transcription::set_threads. run(n, body)
/// calls body(i) for every i in [0, n), split into contiguous chunks over the calling
/// thread and threads - 1 helpers, and returns when all chunks are done. A waiting
/// thread polls for 50 us and then sleeps on a condition variable, so between loops the
/// helpers take no CPU from other processes (a sweep's runs on the same cores). The
/// loops it runs write disjoint entries only, so their results are the same bits for
/// any thread count.
#include <atomic>
#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace hrom::collocation {

/// A fixed set of helper threads that run the iterations of a loop with the caller
/// (fork-join): run(n, body) returns when body(0 .. n-1) have all run.
class ParallelFor {
 public:
  /// threads >= 1 (std::invalid_argument otherwise); 1 = every loop on the caller.
  explicit ParallelFor(int threads = 1);
  ~ParallelFor();
  ParallelFor(const ParallelFor&) = delete;
  ParallelFor& operator=(const ParallelFor&) = delete;

  /// Threads a run uses: the helpers and the caller.
  int threads() const { return static_cast<int>(helpers_.size()) + 1; }
  /// body(i) for i in [0, n). The first exception a chunk throws is rethrown here, after
  /// every chunk has finished. Not reentrant: one run at a time per pool.
  void run(int n, const std::function<void(int)>& body);

 private:
  void chunk(int k, int n, const std::function<void(int)>& body) const;
  void helper(int k);

  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(int)>* body_ = nullptr;
  int n_ = 0;
  std::atomic<int> pending_{0};               ///< helpers still on the current loop
  std::atomic<unsigned long> generation_{0};  ///< loops posted so far
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace hrom::collocation
