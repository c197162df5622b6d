// The element's reference (the linear shell, its modes, the Craig-Bampton reduction),
// compiled once for fetire's own programs (element/floating_frame.hpp,
// FETIRE_ELEMENT_REFERENCE_INSTANCES): both element policies share it.
#include "fetire/element/floating_frame.hpp"

FETIRE_ELEMENT_REFERENCE_INSTANCES()
