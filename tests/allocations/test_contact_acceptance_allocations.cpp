// Accepting a step of the road contact allocates nothing (tire/tire_system.hpp's accept_step,
// contact/contact_acceptance.hpp; issue 22 item 8): the accepted wheel state and every node's
// position and velocity go to workspaces sized when the system is made. The tire is the
// bundled one on a coarse mesh, pressed on the flat road by 3 kN, on one assembly thread
// (more threads are std::threads, which allocate). Every heap allocation of the process is
// counted (allocation_counter.hpp).
#include "fetire/tire/tire_system.hpp"

#include <catch2/catch.hpp>

#include <memory>

#include "allocation_counter.hpp"
#include "fetire/contact/brush_stribeck.hpp"
#include "fetire/element/craig_bampton.hpp"
#include "fetire/io/tire_file.hpp"
#include "fetire/road/flat_road.hpp"
#include "fetire/road/ground.hpp"
#include "fetire/tire/inflation.hpp"
#include "fetire/tire/static_equilibrium.hpp"

using namespace fetire;
using Element = element::CraigBamptonTrapezoid;
using Law = contact::BrushStribeck;

TEST_CASE("accepting a step of the road contact allocates nothing") {
#ifndef FETIRE_COUNTS_ALLOCATIONS
  WARN("allocations are not counted here: malloc belongs to the sanitizer (or this is not glibc)");
  return;
#else
  TireDescription tire = io::read_tire_file(FETIRE_DATA_DIR "/tires/195_70R15.json");
  tire.mesh.segments = 8;
  tire.mesh.sections = 24;
  tire::TireOptions options;
  options.gravity.setZero();
  const tire::TireModel<Element> model = tire::make_tire_model<Element>(tire, options);
  tire::TireData<Element> data(model, 1);
  const tire::InflationResult inflated = tire::inflated_equilibrium(model, data);
  const auto contact_model = contact::make_contact_model(model.mesh, tire, contact::brush_stribeck_from(tire.contact));
  contact::ContactData contact_data(contact_model.layout);
  const road::Ground ground = road::fixed_ground(std::make_shared<road::FlatRoad>(-0.5 * tire.tread.overall_diameter + 1e-3));
  const double load = 3000.0;
  tire::TireSystem<Element, Law> system(model, data,
                                        tire::RimSupport::free_rolling(Eigen::Matrix<double, 6, 1>::Zero(), -load),
                                        contact_model, contact_data, ground);
  const tire::StaticEquilibriumResult rest = tire::static_equilibrium(
      system, system.system_coordinates(inflated.q), 0.0, {tire::EquilibriumSolver::kinsol, 1e-8, 1.0, 100});
  REQUIRE(rest.solve.converged);
  VectorX q = rest.q, q_dot = VectorX::Zero(q.size());
  q_dot[q.size() - 1] = 10.0;  // spinning: the bristles slide, move their anchors
  system.accept_step(0.0, q, q_dot);
  const long long counted = test::allocations_of([&] {
    for (int step = 1; step <= 5; ++step) {
      q[q.size() - 1] += 1e-3;  // the spin angle moves on
      system.accept_step(1e-4 * step, q, q_dot);
    }
  });
  CHECK(counted == 0);
  // The accepted steps did their work: the road carries the load on bristles in contact.
  CHECK(contact_data.totals.bristles_in_contact > 0);
  CHECK(contact_data.totals.normal_force > 0.5 * load);
#endif
}
