// The inflated equilibrium of a tire of CorotationalTrapezoid elements (KINSOL or Ipopt), compiled
// once for fetire's own programs (tire/inflation.hpp, FETIRE_TIRE_INFLATION_INSTANCES).
#include "fetire/element/corotational.hpp"
#include "fetire/tire/inflation.hpp"

FETIRE_TIRE_INFLATION_INSTANCES(, fetire::element::CorotationalTrapezoid)
