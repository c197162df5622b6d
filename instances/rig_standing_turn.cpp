// The rig's standing turn on a tire of Craig-Bampton elements, compiled once for fetire's own
// programs (rig/standing_turn.hpp, FETIRE_RIG_STANDING_TURN_INSTANCES).
#include "fetire/element/craig_bampton.hpp"
#include "fetire/rig/standing_turn.hpp"

FETIRE_RIG_STANDING_TURN_INSTANCES(, fetire::element::CraigBamptonTrapezoid)
