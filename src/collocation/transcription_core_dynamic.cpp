// TranscriptionCore at run-time sizes: every problem whose sizes CompiledCore does not list.
#include "transcription_core_impl.hpp"

namespace hrom::collocation {
template class TranscriptionCore<Eigen::Dynamic, Eigen::Dynamic>;
}  // namespace hrom::collocation
