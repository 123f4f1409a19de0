// TranscriptionCore at the thrust OCP of the walk and the MPC (control/thrust_ocp.hpp).
#include "transcription_core_impl.hpp"

namespace hrom::collocation {
template class TranscriptionCore<13, 4>;
}  // namespace hrom::collocation
