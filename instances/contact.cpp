// The contact model and the acceptance of a step for both contact laws, compiled once for
// fetire's own programs (contact/road_contact.hpp, FETIRE_CONTACT_INSTANCES).
#include "fetire/contact/brush_stribeck.hpp"
#include "fetire/contact/regularized_coulomb.hpp"
#include "fetire/contact/road_contact.hpp"

FETIRE_CONTACT_INSTANCES(, fetire::contact::BrushStribeck)
FETIRE_CONTACT_INSTANCES(, fetire::contact::RegularizedCoulomb)
