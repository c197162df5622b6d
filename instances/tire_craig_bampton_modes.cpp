// The frequencies and damped eigenvalues of a tire of CraigBamptonTrapezoid elements, compiled once
// for fetire's own programs (tire/modes.hpp, FETIRE_TIRE_MODES_INSTANCES).
#include "fetire/element/craig_bampton.hpp"
#include "fetire/tire/modes.hpp"

FETIRE_TIRE_MODES_INSTANCES(, fetire::element::CraigBamptonTrapezoid)
