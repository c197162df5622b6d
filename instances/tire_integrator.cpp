// Generalized-alpha on the tire of Craig-Bampton elements on the road with the brush and
// Stribeck law, compiled once for fetire's own programs (tire/tire_system.hpp,
// FETIRE_GENERALIZED_ALPHA_INSTANCES): the bounce test, the tire's road tests and the
// rolling benchmark integrate this system.
#include "fetire/contact/brush_stribeck.hpp"
#include "fetire/element/craig_bampton.hpp"
#include "fetire/integrate/generalized_alpha.hpp"
#include "fetire/tire/tire_system.hpp"

FETIRE_GENERALIZED_ALPHA_INSTANCES(, fetire::tire::TireSystem<fetire::element::CraigBamptonTrapezoid,
                                                              fetire::contact::BrushStribeck>)
