// The rig's slip tests on a tire of Craig-Bampton elements, compiled once for fetire's own programs
// (rig/slip_tests.hpp, FETIRE_RIG_SLIP_INSTANCES).
#include "fetire/element/craig_bampton.hpp"
#include "fetire/rig/slip_tests.hpp"

FETIRE_RIG_SLIP_INSTANCES(, fetire::element::CraigBamptonTrapezoid)
