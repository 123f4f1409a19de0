#include "hrom/collocation/parallel.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

namespace hrom::collocation {

namespace {
/// How long a waiting thread polls before it sleeps. The transcription's two loops run
/// back to back and each takes a few hundred microseconds, while a sleeping thread takes
/// tens of microseconds to wake; between evaluations (Ipopt's own work, about a
/// millisecond) the helper sleeps after this and takes no CPU.
constexpr auto kSpin = std::chrono::microseconds(50);

template <class Done>
bool spin_until(const Done& done) {
  const auto until = std::chrono::steady_clock::now() + kSpin;
  while (!done())
    if (std::chrono::steady_clock::now() > until) return false;
  return true;
}
}  // namespace

ParallelFor::ParallelFor(int threads) {
  if (threads < 1) throw std::invalid_argument("collocation: set_threads needs n >= 1, got " + std::to_string(threads));
  for (int k = 1; k < threads; ++k) helpers_.emplace_back([this, k] { helper(k); });
}

ParallelFor::~ParallelFor() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (std::thread& t : helpers_) t.join();
}

void ParallelFor::chunk(int k, int n, const std::function<void(int)>& body) const {
  const long t = threads();
  const int begin = static_cast<int>(k * static_cast<long>(n) / t);
  const int end = static_cast<int>((k + 1) * static_cast<long>(n) / t);
  for (int i = begin; i < end; ++i) body(i);
}

void ParallelFor::run(int n, const std::function<void(int)>& body) {
  if (helpers_.empty() || n < 2) {
    for (int i = 0; i < n; ++i) body(i);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    body_ = &body;
    n_ = n;
    error_ = nullptr;
    pending_.store(static_cast<int>(helpers_.size()));
    generation_.fetch_add(1);
  }
  start_.notify_all();
  std::exception_ptr mine;
  try {
    chunk(0, n, body);
  } catch (...) {
    mine = std::current_exception();
  }
  if (!spin_until([this] { return pending_.load() == 0; })) {
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return pending_.load() == 0; });
  }
  std::lock_guard<std::mutex> lock(mutex_);
  body_ = nullptr;
  if (mine) std::rethrow_exception(mine);
  if (error_) std::rethrow_exception(error_);
}

void ParallelFor::helper(int k) {
  unsigned long seen = 0;
  for (;;) {
    const auto posted = [&] { return stop_ || generation_.load() != seen; };
    spin_until([&] { return generation_.load() != seen; });
    std::unique_lock<std::mutex> lock(mutex_);
    start_.wait(lock, posted);
    if (stop_) return;
    seen = generation_.load();
    const std::function<void(int)>& body = *body_;
    const int n = n_;
    lock.unlock();
    std::exception_ptr failed;
    try {
      chunk(k, n, body);
    } catch (...) {
      failed = std::current_exception();
    }
    lock.lock();
    if (failed && !error_) error_ = failed;
    if (pending_.fetch_sub(1) == 1) done_.notify_one();
  }
}

}  // namespace hrom::collocation
