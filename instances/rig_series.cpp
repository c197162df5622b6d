// The rig's automatic series on a tire of Craig-Bampton elements, compiled once for fetire's own
// programs (rig/series.hpp, FETIRE_RIG_SERIES_INSTANCES).
#include "fetire/element/craig_bampton.hpp"
#include "fetire/rig/series.hpp"

FETIRE_RIG_SERIES_INSTANCES(, fetire::element::CraigBamptonTrapezoid)
