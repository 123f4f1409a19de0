/// retain_freed_memory: after it, a large block that is freed and allocated again comes
/// back without page faults (what it is for: MUMPS's workspace at every solve).
#include <catch2/catch.hpp>
#include <sys/resource.h>

#include <cstdlib>

#include "hrom/collocation/heap.hpp"

namespace {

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

}  // namespace

TEST_CASE("retain_freed_memory keeps a freed workspace resident", "[collocation][heap]") {
  const bool retained = hrom::collocation::retain_freed_memory();
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  REQUIRE(retained);
  constexpr std::size_t kBytes = 16u << 20;  // 4096 pages of 4 KiB
  const long first = faults_of_a_workspace(kBytes);
  const long second = faults_of_a_workspace(kBytes);
  INFO("page faults: first " << first << ", second " << second);
  // The first touch faults every page in; the second reuses them.
  CHECK(first >= 1000);
  CHECK(second < 100);
#else
  // A sanitizer's malloc (or another C library) ignores the settings; it must say so.
  CHECK_FALSE(retained);
#endif
}
