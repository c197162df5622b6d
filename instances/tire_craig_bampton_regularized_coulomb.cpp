// The assembly of a tire of CraigBamptonTrapezoid elements on the road with the RegularizedCoulomb
// law, compiled once for fetire's own programs (tire/assembly.hpp, FETIRE_TIRE_ASSEMBLY_INSTANCES).
#include "fetire/contact/regularized_coulomb.hpp"
#include "fetire/contact/road_contact.hpp"
#include "fetire/element/craig_bampton.hpp"
#include "fetire/tire/assembly.hpp"

FETIRE_TIRE_ASSEMBLY_INSTANCES(, fetire::element::CraigBamptonTrapezoid, fetire::contact::RoadContact<fetire::contact::RegularizedCoulomb>)
