// The wheel's rotational symmetry (TireSystem::symmetry_phase, symmetry_map_residual,
// symmetry_map_correction; integrate::SymmetricSystem): a pressed, deformed, spinning tire
// turned by k section angles with its sections relabelled has the same equations, and the
// maps carry its residual and its Newton matrices between the two states to round-off.
#include "fetire/tire/tire_system.hpp"

#include <catch2/catch.hpp>

#include <random>
#include <tuple>

#include "pressed_tire.hpp"

using namespace fetire;
using namespace fetire::tire;
using Element = element::CraigBamptonTrapezoid;
using Law = contact::BrushStribeck;

namespace {

/// The state q turned by k section angles: section s gets what section s + k had, its
/// components rotated back (u' = R^T u, A(pi') = R^T A(pi) R), the spin angle advanced by k alpha.
VectorX turned_state(const mesh::TireMesh& mesh, int rim, const VectorX& q, int k) {
  VectorX turned = q;
  const auto sections = static_cast<int>(mesh.section_count);
  const Matrix3 turn = mesh.section_rotation(static_cast<std::size_t>(((k % sections) + sections) % sections));
  for (std::size_t section = 0; section < mesh.section_count; ++section)
    for (std::size_t point = 1; point < mesh.segment_count; ++point) {
      const auto to = mesh.node_first_coordinate[mesh.node_index(section, point)];
      const auto from = mesh.node_first_coordinate[mesh.node_index(
          section + static_cast<std::size_t>(((k % sections) + sections) % sections), point)];
      turned.segment<3>(to) = turn.transpose() * q.segment<3>(from);
      turned.segment<3>(to + 3) =
          angles_312(Matrix3(turn.transpose() * rotation_312(Vector3(q.segment<3>(from + 3))) * turn));
    }
  turned[rim + 4] += k * mesh.section_angle_step();
  return turned;
}

double relative_difference(const VectorX& a, const VectorX& b) { return (a - b).norm() / b.norm(); }

} // namespace

TEST_CASE("tire symmetry: the pressed, deformed, spinning tire turned by whole sections has the mapped residual and "
          "Newton matrices",
          "[tire][contact]") {
  static_assert(integrate::SymmetricSystem<TireSystem<Element, Law>>);
  testing::PressedTire pressed;  // 8 x 36, inflated, the road 8 mm into it
  const auto& model = pressed.model;
  const auto& inflated = pressed.inflated;
  auto& system = pressed.system;

  // The inflated tire with every node moved and turned at random (up to 1 mm and 0.05 rad: not
  // axisymmetric, node angles far from zero), its rim 8 mm into the road; at rest, and spun at
  // 20 rad/s (node rates zero: their image is zero too, and so are the accelerations').
  const int rim = model.rim_first();
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  VectorX q = inflated.q;
  for (int c = 0; c < rim; ++c) q[c] += (c % 6 < 3 ? 1e-3 : 0.05) * unit(random);
  q[rim + 4] = 0.3;
  const VectorX q_ddot = VectorX::Zero(q.size());
  // Directions: x random, x_translations the same with the node angles' entries zero.
  VectorX x(q.size()), x_translations(q.size());
  for (Eigen::Index c = 0; c < x.size(); ++c) x[c] = unit(random);
  x_translations = x;
  for (int c = 0; c < rim; ++c)
    if (c % 6 >= 3) x_translations[c] = 0.0;

  for (const double spin_rate : {0.0, 20.0}) {
    INFO("spin rate " << spin_rate << " rad/s");
    VectorX q_dot = VectorX::Zero(q.size());
    q_dot[rim + 4] = spin_rate;
    for (const int k : {1, 5, -3}) {
      INFO("turned by " << k << " sections");
      // From the unturned state each time: the elements' frames are warm-started from there.
      system.evaluate(0.0, q, q_dot, q_ddot, true);
      const VectorX residual = system.residual();
      const SparseMatrix stiffness = system.jacobian_q(), damping = system.jacobian_qdot(), mass = system.mass();
      const VectorX q_turned = turned_state(model.mesh, rim, q, k);
      CHECK(system.symmetry_phase(0.0, q_turned) - system.symmetry_phase(0.0, q) == Approx(k).margin(1e-12));
      system.evaluate(0.0, q_turned, q_dot, q_ddot, true);
      // The residual: F(q') = Psi F(q), i.e. Psi^-1 F(q') = F(q).
      VectorX back;
      system.symmetry_map_residual(k, q, system.residual(), back);
      CHECK(relative_difference(back, residual) < 1e-9);
      // The matrices: S' DPhi x = Psi S x.
      // dF/dq only along translations: Psi depends on the node angles, so differentiating
      // F'(Phi(q)) = Psi(q) F(q) along an angle adds (dPsi x) F, which vanishes where F does (a
      // converged Newton iteration) but not at this random state.
      VectorX carried, product_back;
      const std::array<std::tuple<const SparseMatrix*, const SparseMatrix*, const VectorX*, const char*>, 3> cases{
          {{&system.jacobian_q(), &stiffness, &x_translations, "dF/dq"},
           {&system.jacobian_qdot(), &damping, &x, "dF/dq_dot"},
           {&system.mass(), &mass, &x, "M"}}};
      for (const auto& [turned_matrix, matrix, direction, name] : cases) {
        INFO("matrix " << name);
        system.symmetry_map_correction(k, q, *direction, carried);
        system.symmetry_map_residual(k, q, VectorX(*turned_matrix * carried), product_back);
        CHECK(relative_difference(product_back, VectorX(*matrix * *direction)) < 1e-9);
      }
      // The test can fail: the maps of the opposite turn do not carry the residual.
      system.symmetry_map_residual(-k, q, system.residual(), back);
      CHECK(relative_difference(back, residual) > 1e-2);
    }
  }
  // Contact forces are part of it: the same state lifted off the road has another residual.
  const VectorX q_dot = VectorX::Zero(q.size());
  system.evaluate(0.0, q, q_dot, q_ddot, false);
  const VectorX residual = system.residual();
  VectorX lifted = q;
  lifted[rim + 2] += 0.05;
  system.evaluate(0.0, lifted, q_dot, q_ddot, false);
  CHECK(relative_difference(system.residual(), residual) > 1e-3);

  system.symmetry_enabled = false;
  CHECK(std::isnan(system.symmetry_phase(0.0, q)));
}
