/// ParallelFor, the pool behind Transcription::set_threads: every index once, for any
/// split; exceptions reach the caller; the pool survives them and many runs.
#include <catch2/catch.hpp>
#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "hrom/collocation/parallel.hpp"

using hrom::collocation::ParallelFor;

TEST_CASE("ParallelFor visits every index exactly once, on more than one thread", "[collocation][parallel]") {
  for (int threads : {1, 2, 3, 5}) {
    ParallelFor pool(threads);
    CHECK(pool.threads() == threads);
    for (int n : {0, 1, 2, 3, 7, 26, 101}) {
      std::vector<int> hits(static_cast<std::size_t>(n), 0);
      std::vector<std::thread::id> who(static_cast<std::size_t>(n));
      pool.run(n, [&](int i) {
        ++hits[static_cast<std::size_t>(i)];
        who[static_cast<std::size_t>(i)] = std::this_thread::get_id();
      });
      for (int h : hits) REQUIRE(h == 1);
      if (threads > 1 && n >= threads) {
        // Contiguous chunks: the first index on the caller, the last on a helper.
        CHECK(who.front() == std::this_thread::get_id());
        CHECK(who.back() != std::this_thread::get_id());
      }
    }
  }
}

TEST_CASE("ParallelFor rethrows a chunk's exception after every chunk finished", "[collocation][parallel]") {
  ParallelFor pool(2);
  std::atomic<int> done{0};
  // Of 20 indices the caller takes 0..9 and the helper 10..19.
  CHECK_THROWS_WITH(pool.run(20,
                             [&](int i) {
                               if (i == 15) throw std::runtime_error("point 15 failed");
                               ++done;
                             }),
                    "point 15 failed");
  CHECK(done.load() == 10 + 5);  // the caller's ten, the helper's 10..14
  CHECK_THROWS_WITH(pool.run(20, [&](int i) { if (i == 3) throw std::runtime_error("caller's chunk"); }),
                    "caller's chunk");
  // Still usable, many times over.
  long sum = 0;
  std::vector<long> part(64);
  for (int r = 0; r < 2000; ++r) {
    pool.run(64, [&](int i) { part[static_cast<std::size_t>(i)] = i + r; });
    for (long v : part) sum += v;
  }
  CHECK(sum == 2000L * (63 * 64 / 2) + 64L * (1999L * 2000 / 2));
  CHECK_THROWS_WITH(ParallelFor(0), Catch::Contains("n >= 1, got 0"));
}
