// The assembly of a tire of CorotationalTrapezoid elements on the road with the RegularizedCoulomb
// law, compiled once for fetire's own programs (tire/assembly.hpp, FETIRE_TIRE_ASSEMBLY_INSTANCES).
#include "fetire/contact/regularized_coulomb.hpp"
#include "fetire/contact/road_contact.hpp"
#include "fetire/element/corotational.hpp"
#include "fetire/tire/assembly.hpp"

FETIRE_TIRE_ASSEMBLY_INSTANCES(, fetire::element::CorotationalTrapezoid, fetire::contact::RoadContact<fetire::contact::RegularizedCoulomb>)
