#include "hrom/solvers/ipopt/heap.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace hrom::solvers {

bool retain_freed_memory() {
#if defined(__GLIBC__)
  // mallopt returns 1 on success; a sanitizer's interceptor returns something else.
  return mallopt(M_MMAP_MAX, 0) == 1 && mallopt(M_TRIM_THRESHOLD, -1) == 1;
#else
  return false;
#endif
}

}  // namespace hrom::solvers
