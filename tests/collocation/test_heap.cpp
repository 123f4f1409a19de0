/// retain_freed_memory: after it, a large block that is freed and allocated again comes
/// back without page faults (what it is for: MUMPS's workspace at every solve).
#include <catch2/catch.hpp>
#include <sys/resource.h>

#include <cstdlib>

#include "hrom/solvers/ipopt/heap.hpp"

// GCC says which sanitizer is on by __SANITIZE_*__, Clang (before 17) by __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define HROM_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HROM_TEST_ASAN 1
#endif
#endif
#if defined(__SANITIZE_THREAD__)
#define HROM_TEST_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define HROM_TEST_TSAN 1
#endif
#endif

#if defined(__GLIBC__) && !defined(HROM_TEST_ASAN) && !defined(HROM_TEST_TSAN)
#define HROM_TEST_RETAINS 1  // retain_freed_memory works here
#endif

namespace {

#ifdef HROM_TEST_RETAINS
long minor_page_faults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt;
}

/// Page faults of allocating, touching and freeing `bytes`.
long faults_of_a_workspace(std::size_t bytes) {
  const long before = minor_page_faults();
  void* block = std::malloc(bytes);
  REQUIRE(block != nullptr);
  // Through a volatile pointer: the compiler may not drop the writes, nor with them the
  // allocation.
  volatile char* p = static_cast<char*>(block);
  for (std::size_t i = 0; i < bytes; i += 4096) p[i] = 1;
  std::free(block);
  return minor_page_faults() - before;
}
#endif

}  // namespace

TEST_CASE("retain_freed_memory keeps a freed workspace resident", "[collocation][heap]") {
  const bool retained = hrom::solvers::retain_freed_memory();
#ifdef HROM_TEST_RETAINS
  REQUIRE(retained);
  constexpr std::size_t kBytes = 16u << 20;  // 4096 pages of 4 KiB
  const long first = faults_of_a_workspace(kBytes);
  const long second = faults_of_a_workspace(kBytes);
  INFO("page faults: first " << first << ", second " << second);
  // The first touch faults every page in; the second reuses them (glibc's defaults
  // fault both: the block is mmapped and unmapped each time).
  CHECK(first >= 1000);
  CHECK(second < 100);
#elif defined(HROM_TEST_ASAN)
  // AddressSanitizer's malloc ignores the settings; the call must say so.
  CHECK_FALSE(retained);
#else
  // ThreadSanitizer's malloc or another C library: what mallopt reports says nothing
  // about the allocator in use, so there is nothing to assert.
  WARN("retain_freed_memory not checked with this allocator (it returned " << retained << ")");
#endif
}
