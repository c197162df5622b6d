// The frequencies and damped eigenvalues of a tire of CorotationalTrapezoid elements, compiled once
// for fetire's own programs (tire/modes.hpp, FETIRE_TIRE_MODES_INSTANCES).
#include "fetire/element/corotational.hpp"
#include "fetire/tire/modes.hpp"

FETIRE_TIRE_MODES_INSTANCES(, fetire::element::CorotationalTrapezoid)
