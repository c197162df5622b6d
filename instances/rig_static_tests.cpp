// The rig's static tests on a tire of Craig-Bampton elements, compiled once for fetire's own
// programs (rig/static_tests.hpp, FETIRE_RIG_STATIC_INSTANCES).
#include "fetire/element/craig_bampton.hpp"
#include "fetire/rig/static_tests.hpp"

FETIRE_RIG_STATIC_INSTANCES(, fetire::element::CraigBamptonTrapezoid)
