// TranscriptionCore at the cart-pole (examples/cart_pole.hpp).
#include "transcription_core_impl.hpp"

namespace hrom::collocation {
template class TranscriptionCore<4, 1>;
}  // namespace hrom::collocation
