// The tire of CorotationalTrapezoid elements without a road: its model and assembly, compiled once
// for fetire's own programs (tire/*.hpp, FETIRE_TIRE_*_INSTANCES).
#include "fetire/element/corotational.hpp"
#include "fetire/tire/assembly.hpp"
#include "fetire/tire/tire_model.hpp"

FETIRE_TIRE_MODEL_INSTANCES(, fetire::element::CorotationalTrapezoid)
FETIRE_TIRE_ASSEMBLY_INSTANCES(, fetire::element::CorotationalTrapezoid, fetire::element::NoElementLoads)
