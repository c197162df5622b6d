// The inflated equilibrium of a tire of CraigBamptonTrapezoid elements (KINSOL or Ipopt), compiled
// once for fetire's own programs (tire/inflation.hpp, FETIRE_TIRE_INFLATION_INSTANCES).
#include "fetire/element/craig_bampton.hpp"
#include "fetire/tire/inflation.hpp"

FETIRE_TIRE_INFLATION_INSTANCES(, fetire::element::CraigBamptonTrapezoid)
