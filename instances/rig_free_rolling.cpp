// The rig's free-rolling test on a tire of Craig-Bampton elements, compiled once for fetire's own
// programs (rig/free_rolling.hpp, FETIRE_RIG_FREE_ROLLING_INSTANCES).
#include "fetire/element/craig_bampton.hpp"
#include "fetire/rig/free_rolling.hpp"

FETIRE_RIG_FREE_ROLLING_INSTANCES(, fetire::element::CraigBamptonTrapezoid)
