// Generalized-alpha on the rig's system with a tire of Craig-Bampton elements, compiled once
// for fetire's own programs (rig/rig_system.hpp, FETIRE_GENERALIZED_ALPHA_INSTANCES): every
// rig test integrates this system.
#include "fetire/element/craig_bampton.hpp"
#include "fetire/integrate/generalized_alpha.hpp"
#include "fetire/rig/rig_system.hpp"

FETIRE_GENERALIZED_ALPHA_INSTANCES(, fetire::rig::RigSystem<fetire::element::CraigBamptonTrapezoid>)
