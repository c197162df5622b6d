// The tire's local change of its Jacobians (tire/assembly.hpp, evaluate_local_jacobian_change,
// through TireSystem::evaluate_local_change): against the change of two full Jacobian
// evaluations as the wheel turns over the road, exact on the nodes whose elements are all
// near the road (to round-off), zero away from it, and all but a few per cent of the whole change.
#include "fetire/tire/tire_system.hpp"

#include <catch2/catch.hpp>

#include <vector>

#include <Eigen/Dense>

#include "pressed_tire.hpp"

using namespace fetire;
using namespace fetire::tire;
using Element = element::CraigBamptonTrapezoid;
using Law = contact::BrushStribeck;

TEST_CASE("the tire's local change of its Jacobians equals the change of the full Jacobians on the translations of "
          "the nodes near the road, is zero away from it and holds 95 % of the change as the wheel turns",
          "[tire][contact][slow]") {
  testing::PressedTire pressed;  // 8 x 36, inflated, the road 8 mm into it
  const auto& model = pressed.model;
  auto& data = pressed.data;
  const auto& inflated = pressed.inflated;
  const auto& contact_model = pressed.contact_model;
  auto& contact_data = pressed.contact_data;
  const double overall_radius = pressed.overall_radius;
  const auto& ground = pressed.ground;
  auto& system = pressed.system;
  static_assert(integrate::LocalJacobianSystem<TireSystem<Element, Law>>);
  static_assert(!integrate::LocalJacobianSystem<TireSystem<Element>>);

  const int rim = model.rim_first();
  VectorX q_a = inflated.q, q_dot = VectorX::Zero(q_a.size()), q_ddot = VectorX::Zero(q_a.size());
  q_dot[rim + 0] = 1.0;  // rolling forward at 1 m/s
  q_dot[rim + 4] = 1.0 / overall_radius;
  system.accept_step(0.0, q_a, q_dot);
  REQUIRE(contact_data.totals.bristles_in_contact > 20);
  // B: the wheel turned by a third of a section and 1 mm forward, pressed 0.5 mm further: the
  // patch has moved through the mesh.
  VectorX q_b = q_a;
  q_b[rim + 4] += model.mesh.section_angle_step() / 3.0;
  q_b[rim + 0] += 1e-3;
  q_b[rim + 2] -= 5e-4;

  system.evaluate(0.0, q_a, q_dot, q_ddot, true);
  const Eigen::MatrixXd stiffness_a(system.jacobian_q()), damping_a(system.jacobian_qdot()), mass_a(system.mass());
  system.evaluate_local_change(0.0, q_b, q_dot, q_ddot);
  const Eigen::MatrixXd local_stiffness(system.local_jacobian_q_change());
  const Eigen::MatrixXd local_damping(system.local_jacobian_qdot_change());
  const Eigen::MatrixXd local_mass(system.local_mass_change());
  system.evaluate(0.0, q_b, q_dot, q_ddot, true);
  const Eigen::MatrixXd stiffness_change = Eigen::MatrixXd(system.jacobian_q()) - stiffness_a;
  const Eigen::MatrixXd damping_change = Eigen::MatrixXd(system.jacobian_qdot()) - damping_a;
  const Eigen::MatrixXd mass_change = Eigen::MatrixXd(system.mass()) - mass_a;

  // The elements near the road at B, as TireSystem chooses them, and the nodes all of whose
  // elements are among them.
  const contact::RoadContact<Law> road_contact(contact_model, contact_data, ground);
  const auto& mesh = model.mesh;
  std::vector<int> elements_near(mesh.node_count(), 0), elements_at(mesh.node_count(), 0);
  std::size_t local_elements = 0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    Eigen::Matrix<double, 12, 1> x;
    for (int a = 0; a < 4; ++a) x.segment<3>(3 * a) = data.node_motions[mesh.elements[e][a]].position.head<3>();
    const bool near = road_contact.near_road(e, x, system.local_region_distance);
    local_elements += near ? 1 : 0;
    for (int a = 0; a < 4; ++a) {
      ++elements_at[mesh.elements[e][a]];
      elements_near[mesh.elements[e][a]] += near ? 1 : 0;
    }
  }
  std::vector<int> interior;  // translational coordinates of those nodes
  for (std::size_t node = 0; node < mesh.node_count(); ++node) {
    const std::ptrdiff_t first = mesh.node_first_coordinate[node];
    if (first == mesh::no_coordinate || elements_near[node] != elements_at[node]) continue;
    for (int i = 0; i < 3; ++i) interior.push_back(static_cast<int>(first) + i);
  }
  REQUIRE(local_elements > 10);
  REQUIRE(local_elements < mesh.element_count() / 2);
  REQUIRE(interior.size() > 30);

  const auto restricted = [&interior](const Eigen::MatrixXd& m) {
    Eigen::MatrixXd out(interior.size(), interior.size());
    for (std::size_t j = 0; j < interior.size(); ++j)
      for (std::size_t i = 0; i < interior.size(); ++i) out(i, j) = m(interior[i], interior[j]);
    return out;
  };
  const double interior_error = (restricted(local_stiffness) - restricted(stiffness_change)).norm();
  const double damping_error = (restricted(local_damping) - restricted(damping_change)).norm();
  const double mass_error = (restricted(local_mass) - restricted(mass_change)).norm();
  const double whole_error = (local_stiffness - stiffness_change).norm();
  INFO(local_elements << " of " << mesh.element_count() << " elements near the road, " << interior.size()
                      << " interior translations; |change of dF/dq| " << stiffness_change.norm() << " (interior "
                      << restricted(stiffness_change).norm() << "), |local - change| interior " << interior_error
                      << ", whole " << whole_error << "; damping " << restricted(damping_change).norm() << " / "
                      << damping_error << "; mass " << restricted(mass_change).norm() << " / " << mass_error);
  CHECK(restricted(stiffness_change).norm() > 1e-4 * stiffness_a.norm());  // the state did change there
  CHECK(interior_error < 1e-9 * restricted(stiffness_change).norm());
  CHECK(damping_error < 1e-9 * restricted(damping_change).norm() + 1e-12 * damping_a.norm());
  CHECK(mass_error < 1e-9 * restricted(mass_change).norm() + 1e-12 * mass_a.norm());
  // Outside those entries only the node term and the elements at the region's edge are missing.
  CHECK(whole_error < 0.05 * stiffness_change.norm());
  // Zero away from the road: entries between coordinates of nodes with no element near it.
  double far = 0.0;
  for (std::size_t node = 0; node < mesh.node_count(); ++node) {
    const std::ptrdiff_t first = mesh.node_first_coordinate[node];
    if (first == mesh::no_coordinate || elements_near[node] > 0) continue;
    far = std::max(far, local_stiffness.block(first, 0, 6, local_stiffness.cols()).cwiseAbs().maxCoeff());
  }
  CHECK(far == 0.0);
}
