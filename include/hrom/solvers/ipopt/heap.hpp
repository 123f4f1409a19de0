#pragma once
/// The process's allocator for repeated solves.
///
/// MUMPS allocates its factorization workspace (a few MB for the receding-horizon
/// thrust problem) at every solve and frees it afterwards. glibc's malloc serves such
/// blocks by mmap, or returns the freed top of the heap to the OS, so every solve
/// faults its workspace back in page by page: 58 000 page faults in the default MPC
/// walk, a quarter to a third of its wall time (docs/performance.md).
#include <cstddef>

namespace hrom::solvers {

/// Make the process keep the memory it frees for its later allocations: no mmap for
/// large blocks and no trimming of the heap (glibc's mallopt M_MMAP_MAX = 0,
/// M_TRIM_THRESHOLD = -1, the usual set-up of a real-time control process). The
/// resident size then stays at its peak. Process-wide and not undone: call it once at
/// start-up, from the program, not from library code. Returns false (and changes
/// nothing) where the allocator does not support it: another C library, or a
/// sanitizer's malloc.
bool retain_freed_memory();

}  // namespace hrom::solvers
