// The rig's bounce test on a tire of Craig-Bampton elements, compiled once for fetire's own
// programs (rig/bounce_test.hpp, FETIRE_RIG_BOUNCE_INSTANCES).
#include "fetire/element/craig_bampton.hpp"
#include "fetire/rig/bounce_test.hpp"

FETIRE_RIG_BOUNCE_INSTANCES(, fetire::element::CraigBamptonTrapezoid)
