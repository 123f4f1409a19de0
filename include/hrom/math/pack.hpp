#pragma once
/// \file
/// Four doubles written to memory as whole vector registers, for the simulator's inner
/// loop. Eigen reads a fixed-size vector by packets (two doubles with SSE2, four with
/// AVX). A packet load that covers several scalar stores still in flight cannot take
/// its value from them: the CPU waits until they reach the cache (a failed
/// store-to-load forward, about 15 cycles on x86-64). Writing a vector that Eigen reads
/// next entry by entry costs that wait at each read; pack4() assembles the entries in
/// registers and stores each packet at once. The numbers are the same: only the way
/// they reach memory differs. docs/performance.md, "Store-to-load forwarding".
#if defined(__AVX__) || defined(__SSE2__)
#include <immintrin.h>
#endif

namespace hrom {

/// Writes out[0..3] = (a, b, c, d): one 32-byte store with AVX, two 16-byte stores with
/// SSE2 (the packets Eigen then loads), four scalar stores elsewhere. `out` needs no
/// alignment; a packet boundary of the vector read next should fall at out or out + 2.
inline void pack4(double* out, double a, double b, double c, double d) {
#if defined(__AVX__)
  _mm256_storeu_pd(out, _mm256_set_pd(d, c, b, a));
#elif defined(__SSE2__)
  _mm_storeu_pd(out, _mm_set_pd(b, a));
  _mm_storeu_pd(out + 2, _mm_set_pd(d, c));
#else
  out[0] = a;
  out[1] = b;
  out[2] = c;
  out[3] = d;
#endif
}

}  // namespace hrom
