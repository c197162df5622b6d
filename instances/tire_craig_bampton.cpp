// The tire of CraigBamptonTrapezoid elements without a road: its model and assembly, compiled once
// for fetire's own programs (tire/*.hpp, FETIRE_TIRE_*_INSTANCES).
#include "fetire/element/craig_bampton.hpp"
#include "fetire/tire/assembly.hpp"
#include "fetire/tire/tire_model.hpp"

FETIRE_TIRE_MODEL_INSTANCES(, fetire::element::CraigBamptonTrapezoid)
FETIRE_TIRE_ASSEMBLY_INSTANCES(, fetire::element::CraigBamptonTrapezoid, fetire::element::NoElementLoads)
