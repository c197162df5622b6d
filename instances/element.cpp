// The element's evaluation (frame, state, tangents), compiled once for fetire's own programs
// (element/floating_frame.hpp, FETIRE_ELEMENT_EVALUATION_INSTANCES): both element policies
// share it.
#include "fetire/element/floating_frame.hpp"

FETIRE_ELEMENT_EVALUATION_INSTANCES()
