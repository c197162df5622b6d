// The element's tangents by dual numbers, the tests' reference, compiled once
// (element/floating_frame.hpp, FETIRE_ELEMENT_DUAL_TANGENT_INSTANCES).
#include "fetire/element/floating_frame.hpp"

FETIRE_ELEMENT_DUAL_TANGENT_INSTANCES()
