// TranscriptionCore at the collocation benchmark's quadrotor-like problem (apps/bench_collocation.cpp).
#include "transcription_core_impl.hpp"

namespace hrom::collocation {
template class TranscriptionCore<12, 4>;
}  // namespace hrom::collocation
