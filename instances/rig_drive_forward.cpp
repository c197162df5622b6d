// The rig's wheel driven forward on a tire of Craig-Bampton elements, compiled once for fetire's
// own programs (rig/drive_forward.hpp, FETIRE_RIG_DRIVE_FORWARD_INSTANCES).
#include "fetire/element/craig_bampton.hpp"
#include "fetire/rig/drive_forward.hpp"

FETIRE_RIG_DRIVE_FORWARD_INSTANCES(, fetire::element::CraigBamptonTrapezoid)
