#pragma once
// The set-up that tests/tire/test_symmetry.cpp and test_local_change.cpp share: the bundled
// tire on an 8 x 36 mesh without gravity, inflated, its rim free, a flat road 8 mm into its
// lowest point, and the TireSystem of the brush contact on it. Built in place and not
// copyable: the system refers to the members before it.
#include "fetire/tire/tire_system.hpp"

#include <memory>

#include "fetire/contact/brush_stribeck.hpp"
#include "fetire/element/craig_bampton.hpp"
#include "fetire/io/tire_file.hpp"
#include "fetire/road/flat_road.hpp"
#include "fetire/road/ground.hpp"
#include "fetire/tire/inflation.hpp"

namespace fetire::tire::testing {

struct PressedTire {
  using Element = element::CraigBamptonTrapezoid;
  using Law = contact::BrushStribeck;

  static TireDescription coarse_bundled_tire() {
    TireDescription description = io::read_tire_file(FETIRE_DATA_DIR "/tires/195_70R15.json");
    description.mesh.segments = 8;
    description.mesh.sections = 36;
    return description;
  }
  static TireOptions without_gravity() {
    TireOptions options;
    options.gravity.setZero();
    return options;
  }

  PressedTire()
      : tire(coarse_bundled_tire()), model(make_tire_model<Element>(tire, without_gravity())), data(model),
        inflated(inflated_equilibrium(model, data)),
        contact_model(contact::make_contact_model(model.mesh, tire, contact::brush_stribeck_from(tire.contact))),
        contact_data(contact_model.layout), overall_radius(0.5 * tire.tread.overall_diameter),
        ground(road::fixed_ground(std::make_shared<road::FlatRoad>(-overall_radius + 8e-3))),
        system(model, data, RimSupport::free(), contact_model, contact_data, ground) {}
  PressedTire(const PressedTire&) = delete;
  PressedTire& operator=(const PressedTire&) = delete;

  TireDescription tire;
  TireModel<Element> model;
  TireData<Element> data;
  InflationResult inflated;
  contact::ContactModel<Law> contact_model;
  contact::ContactData contact_data;
  double overall_radius;  ///< m, half the tread's overall diameter
  road::Ground ground;
  TireSystem<Element, Law> system;
};

} // namespace fetire::tire::testing
