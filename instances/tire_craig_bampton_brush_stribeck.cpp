// The assembly of a tire of CraigBamptonTrapezoid elements on the road with the BrushStribeck law,
// compiled once for fetire's own programs (tire/assembly.hpp, FETIRE_TIRE_ASSEMBLY_INSTANCES).
#include "fetire/contact/brush_stribeck.hpp"
#include "fetire/contact/road_contact.hpp"
#include "fetire/element/craig_bampton.hpp"
#include "fetire/tire/assembly.hpp"

FETIRE_TIRE_ASSEMBLY_INSTANCES(, fetire::element::CraigBamptonTrapezoid, fetire::contact::RoadContact<fetire::contact::BrushStribeck>)
