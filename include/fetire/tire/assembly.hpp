#pragma once
/// \file
/// The wheel's equations of motion (33.4) in the tire's coordinates q (tire/tire_model.hpp):
///
///     F(q, q_dot, q_ddot) = M(q) q_ddot + k(q, q_dot) - Q(q) = 0,
///
/// assembled from the elements' absolute equations M_k z_ddot + k_k = Q_k (33.3) through
/// the node map z = z(x) of tire/node_motion.hpp (33.2.2). With J = dz/dx for the nodes of an
/// element and z_ddot = J x_ddot + J_dot x_dot, virtual work gives each element's
/// generalised force J^T (M_k z_ddot + k_k): relative coordinates, the rim's motion and the
/// centrifugal, Coriolis and Euler terms of a moving rim all come out of J and J_dot. Add the
/// rim as a rigid body (tire/rim_body.hpp), gravity on lumped node masses and on the rim,
/// and the inflation pressure with its rim compensation (tire/pressure.hpp).
///
/// **Jacobians.** dF/dq_ddot = M = sum J^T M_k J; dF/dq_dot = sum J^T (dk_k/dz_dot J +
/// M_k dz_ddot/dx_dot); dF/dq = sum J^T (dk_k/dz J + dk_k/dz_dot dz_dot/dx + M_k dz_ddot/dx)
/// + sum_nodes d(J^T g)/dx at fixed g (g the node's absolute force) - dQ/dq. One term is
/// left out of dF/dq: the elements' (dM_k/dz) z_ddot, the derivative of their mass matrices
/// along the absolute acceleration, which the element seam (element/concepts.hpp) does not
/// provide. It vanishes in every static state (equilibrium, the linearisation for
/// frequencies) and is of the order of the inertia forces' variation in a moving one; the
/// Newton iterations of the integrators only lose speed from it, not accuracy. The tests
/// check the Jacobians against finite differences where it vanishes, and measure it where
/// it does not.
///
/// Elements and nodes are evaluated on data.threads threads into per-item storage and
/// summed in a fixed order, so results do not depend on the thread count.

#include <array>
#include <string>
#include <vector>

#include "fetire/core/error.hpp"
#include "fetire/core/parallel.hpp"
#include "fetire/element/element_loads.hpp"
#include "fetire/tire/node_motion.hpp"
#include "fetire/tire/pressure.hpp"
#include "fetire/tire/rim_body.hpp"
#include "fetire/tire/tire_model.hpp"

namespace fetire::tire {

/// What an evaluation computes besides the residual.
enum class Evaluate {
  residual,               ///< F only
  residual_and_mass,      ///< F and M (no element tangents: what an ODE-form integrator needs per step)
  residual_and_jacobians  ///< F, dF/dq, dF/dq_dot and M
};

namespace detail {

/// E::evaluate of element e, its failure named with the element's place in the mesh.
/// \throws NumericalError naming the element whose frame solve (33.2) failed
template <element::ElementFormulation E>
void evaluate_element(const TireModel<E>& model, typename E::Data& element_data, std::size_t e,
                      const element::Vector24& z, const element::Vector24& z_dot, bool jacobians) {
  try {
    E::evaluate(model.elements[e], element_data, z, z_dot, jacobians);
  } catch (const NumericalError& error) {
    const auto& mesh = model.mesh;
    throw NumericalError("tire element " + std::to_string(e) + " (section " + std::to_string(mesh.element_section(e)) +
                         ", profile segment " + std::to_string(mesh.element_segment(e)) + "): " + error.what());
  }
}

/// An element's generalised blocks (33.4) through the node map J of its four nodes and the
/// rim (24 x 30): mass = J^T M_k J; when `jacobians`, also damping = J^T (dk/dz_dot J +
/// M_k dz_ddot/dx_dot) and stiffness = J^T (dk/dz J + dk/dz_dot dz_dot/dx + M_k dz_ddot/dx),
/// an external load's derivatives (if `load`) taken from dk/dz and dk/dz_dot on the node positions.
template <typename ElementData>
void element_blocks(const ElementData& element_data, const std::array<const NodeMotion*, 4>& motions,
                    const element::ElementLoad* load, bool jacobians, Matrix30& mass, Matrix30& damping, Matrix30& stiffness) {
  Matrix24x30 map = Matrix24x30::Zero(), velocity_q = Matrix24x30::Zero(), acceleration_q = Matrix24x30::Zero(),
              acceleration_qdot = Matrix24x30::Zero();
  for (int a = 0; a < 4; ++a) {
    const NodeMotion& motion = *motions[a];
    auto place = [a](Matrix24x30& target, const Matrix6x12& node_block) {
      target.block<6, 6>(6 * a, 6 * a) = node_block.leftCols<6>();
      target.block<6, 6>(6 * a, 24) = node_block.rightCols<6>();
    };
    place(map, motion.jacobian);
    if (!jacobians) continue;
    place(velocity_q, motion.velocity_q);
    place(acceleration_q, motion.acceleration_q);
    place(acceleration_qdot, motion.acceleration_qdot);
  }
  const Matrix24x30 mass_map = element_data.mass * map;
  mass = map.transpose() * mass_map;
  if (!jacobians) return;
  if (load == nullptr) {
    damping = map.transpose() * (element_data.force_qdot * map + element_data.mass * acceleration_qdot);
    stiffness = map.transpose() * (element_data.force_q * map + element_data.force_qdot * velocity_q +
                                   element_data.mass * acceleration_q);
    return;
  }
  element::Matrix24x24 force_z = element_data.force_q, force_zdot = element_data.force_qdot;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) {
      force_z.block<3, 3>(6 * a, 6 * b) -= load->force_position.block<3, 3>(3 * a, 3 * b);
      force_zdot.block<3, 3>(6 * a, 6 * b) -= load->force_velocity.block<3, 3>(3 * a, 3 * b);
    }
  damping = map.transpose() * (force_zdot * map + element_data.mass * acceleration_qdot);
  stiffness = map.transpose() * (force_z * map + force_zdot * velocity_q + element_data.mass * acceleration_q);
}

} // namespace detail

/// Evaluates the wheel's equations at (q, q_dot, q_ddot) into data.residual and, as asked,
/// data.mass alone or data.jacobian_q, data.jacobian_qdot and data.mass; also the energies.
/// External element loads (the road contact, tire/element_loads.hpp) enter with the
/// elements' own forces, so their tangents pass through the same node map.
/// \throws NumericalError naming the element whose frame solve (33.2) failed
template <element::ElementFormulation E, element::ElementLoads Loads>
void evaluate_tire(const TireModel<E>& model, TireData<E>& data, const VectorX& q, const VectorX& q_dot,
                   const VectorX& q_ddot, Evaluate what, const Loads& loads) {
  const auto n = static_cast<Eigen::Index>(model.coordinate_count());
  require_argument(q.size() == n && q_dot.size() == n && q_ddot.size() == n, "tire state size", q.size(),
                   std::to_string(n) + " coordinates (q, q_dot and q_ddot)");
  const bool jacobians = what == Evaluate::residual_and_jacobians;
  const bool with_mass = jacobians || what == Evaluate::residual_and_mass;
  const auto& mesh = model.mesh;

  // 1. Node motions (33.2.2).
  parallel_for(mesh.node_count(), data.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t node = begin; node < end; ++node) {
      const Vector12 x = node_inputs(model, node, q), x_dot = node_inputs(model, node, q_dot),
                     x_ddot = node_inputs(model, node, q_ddot);
      NodeMotion& motion = data.node_motions[node];
      if (jacobians) {
        motion = node_motion_with_derivatives(mesh.node_positions[node], x, x_dot, x_ddot);
      } else {
        const NodeMotionT<double> value = node_motion_value(mesh.node_positions[node], x, x_dot, x_ddot);
        motion.position = value.position;
        motion.velocity = value.velocity;
        motion.acceleration = value.acceleration;
        motion.jacobian = value.jacobian;
      }
    }
  });

  // 2. Elements in absolute coordinates (33.3) and their generalised blocks.
  parallel_for(mesh.element_count(), data.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t e = begin; e < end; ++e) {
      element::Vector24 z, z_dot, z_ddot;
      for (int a = 0; a < 4; ++a) {
        const NodeMotion& motion = data.node_motions[mesh.elements[e][a]];
        z.segment<6>(6 * a) = motion.position;
        z_dot.segment<6>(6 * a) = motion.velocity;
        z_ddot.segment<6>(6 * a) = motion.acceleration;
      }
      auto& element_data = data.elements[e];
      detail::evaluate_element(model, element_data, e, z, z_dot, jacobians);
      data.element_forces[e] = element_data.mass * z_ddot + element_data.force;
      Eigen::Matrix<double, 12, 1> x, x_dot;
      for (int a = 0; a < 4; ++a) {
        x.segment<3>(3 * a) = z.segment<3>(6 * a);
        x_dot.segment<3>(3 * a) = z_dot.segment<3>(6 * a);
      }
      element::ElementLoad load;
      const bool loaded = loads.element_load(e, x, x_dot, jacobians, load);
      if (loaded) {  // an external force: the residual is internal minus external
        element::Vector24& element_force = data.element_forces[e];
        for (int a = 0; a < 4; ++a) element_force.segment<3>(6 * a) -= load.force.segment<3>(3 * a);
      }
      if (!with_mass) continue;
      const std::array<const NodeMotion*, 4> motions{
          &data.node_motions[mesh.elements[e][0]], &data.node_motions[mesh.elements[e][1]],
          &data.node_motions[mesh.elements[e][2]], &data.node_motions[mesh.elements[e][3]]};
      detail::element_blocks(element_data, motions, loaded ? &load : nullptr, jacobians, data.element_mass[e],
                             data.element_damping[e], data.element_stiffness[e]);
    }
  });

  // 3. Nodal forces in a fixed order, then generalised by J^T.
  for (std::size_t node = 0; node < mesh.node_count(); ++node) {
    Vector6& force = data.node_forces[node];
    force.setZero();
    force.head<3>() = -model.node_mass[node] * model.gravity;
  }
  data.elastic_energy = 0.0;
  data.kinetic_energy = 0.0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const element::Vector24& element_force = data.element_forces[e];
    for (int a = 0; a < 4; ++a) data.node_forces[mesh.elements[e][a]] += element_force.segment<6>(6 * a);
    data.elastic_energy += E::elastic_energy(model.elements[e], data.elements[e]);
    data.kinetic_energy += E::kinetic_energy(model.elements[e], data.elements[e]);
  }
  VectorX& residual = data.residual;
  residual.setZero(n);
  const int rim = model.rim_first();
  for (std::size_t node = 0; node < mesh.node_count(); ++node) {
    const Vector12 generalized = data.node_motions[node].jacobian.transpose() * data.node_forces[node];
    const std::ptrdiff_t first = mesh.node_first_coordinate[node];
    if (first != mesh::no_coordinate) residual.segment<6>(first) += generalized.head<6>();
    residual.segment<6>(rim) += generalized.tail<6>();
  }

  // 4. The rim: rigid-body inertia and gravity.
  const RimInertia rim_body = rim_inertia(model.rim_mass, model.rim_inertia, q.segment<6>(rim), q_dot.segment<6>(rim),
                                          q_ddot.segment<6>(rim));
  residual.segment<6>(rim) += rim_body.force;
  residual.segment<3>(rim) -= model.rim_mass * model.gravity;
  {
    const Vector3 omega = angular_velocity_matrix_body(Vector3(q.segment<3>(rim + 3))) * q_dot.segment<3>(rim + 3);
    data.kinetic_energy += 0.5 * model.rim_mass * q_dot.segment<3>(rim).squaredNorm() +
                           0.5 * omega.dot(model.rim_inertia.cwiseProduct(omega));
  }

  // 5. Inflation pressure on the free nodes' relative positions (tire/pressure.hpp).
  std::vector<ElementPressureForce> pressure_forces;
  const double pressure = model.pressure * data.pressure_factor;
  if (pressure != 0.0) {
    pressure_forces.resize(mesh.element_count());
    for (std::size_t e = 0; e < mesh.element_count(); ++e) {
      std::array<Vector3, 4> x;
      for (int a = 0; a < 4; ++a) {
        const std::size_t node = mesh.elements[e][a];
        const std::ptrdiff_t first = mesh.node_first_coordinate[node];
        x[a] = mesh.node_positions[node];
        if (first != mesh::no_coordinate) x[a] += q.segment<3>(first);
      }
      pressure_forces[e] = element_pressure_force(pressure, x);
      for (int a = 0; a < 4; ++a) {
        const int slot = model.element_coordinates[e][6 * a];
        if (slot >= 0) residual.segment<3>(slot) -= pressure_forces[e].nodal_force;
      }
    }
  }
  ++data.evaluations;
  if (!with_mass) return;

  // 6. Sparse Jacobians into the fixed pattern.
  data.mass.coeffs().setZero();
  double* mass = data.mass.valuePtr();
  if (!jacobians) {
    for (std::size_t e = 0; e < mesh.element_count(); ++e) {
      const auto& entries = model.element_entries[e];
      for (int b = 0; b < 30; ++b)
        for (int a = 0; a < 30; ++a)
          if (entries[a + 30 * b] >= 0) mass[entries[a + 30 * b]] += data.element_mass[e](a, b);
    }
    for (int b = 0; b < 6; ++b)
      for (int a = 0; a < 6; ++a) mass[detail::entry_index(data.mass, rim + a, rim + b)] += rim_body.mass(a, b);
    return;
  }
  data.jacobian_q.coeffs().setZero();
  data.jacobian_qdot.coeffs().setZero();
  double* stiffness = data.jacobian_q.valuePtr();
  double* damping = data.jacobian_qdot.valuePtr();
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const auto& entries = model.element_entries[e];
    for (int b = 0; b < 30; ++b)
      for (int a = 0; a < 30; ++a) {
        const int at = entries[a + 30 * b];
        if (at < 0) continue;
        stiffness[at] += data.element_stiffness[e](a, b);
        damping[at] += data.element_damping[e](a, b);
        mass[at] += data.element_mass[e](a, b);
      }
  }
  for (std::size_t node = 0; node < mesh.node_count(); ++node) {
    const Matrix12 geometric = generalized_force_derivative(data.node_motions[node], data.node_forces[node]);
    const auto& entries = model.node_entries[node];
    for (int b = 0; b < 12; ++b)
      for (int a = 0; a < 12; ++a)
        if (entries[a + 12 * b] >= 0) stiffness[entries[a + 12 * b]] += geometric(a, b);
  }
  for (int b = 0; b < 6; ++b)
    for (int a = 0; a < 6; ++a) {
      const int at = detail::entry_index(data.jacobian_q, rim + a, rim + b);
      stiffness[at] += rim_body.force_q(a, b);
      damping[at] += rim_body.force_qdot(a, b);
      mass[at] += rim_body.mass(a, b);
    }
  if (pressure != 0.0) {
    for (std::size_t e = 0; e < mesh.element_count(); ++e) {
      const auto& entries = model.element_entries[e];
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
          for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i) {
              const int at = entries[(6 * a + i) + 30 * (6 * b + j)];
              if (at >= 0) stiffness[at] -= pressure_forces[e].nodal_force_derivative[b](i, j);
            }
    }
  }
}

/// The change of the Jacobians on a few elements since the last evaluate_tire with Jacobians:
/// for every element e with `is_local(e, x)` (x its node positions, inertial, 12 entries), its
/// generalised blocks (detail::element_blocks, with its load) at (q, q_dot, q_ddot) minus those
/// of that evaluation (data.element_mass, _damping, _stiffness), summed into
/// data.local_mass_change, data.local_damping_change and data.local_stiffness_change (the
/// model's pattern; zero outside those elements). The node term d(J^T g)/dx is left out. On the
/// rolling tire the Newton matrix changes mainly near the road, where the contact patch and the
/// flattened carcass move through the mesh (the rim frame keeps the rest nearly constant), so
/// an integrator can correct a kept matrix there (integrate/generalized_alpha.hpp, "local
/// correction") at the cost of the few elements near the road.
/// \throws NumericalError naming the element whose frame solve failed
template <element::ElementFormulation E, element::ElementLoads Loads, typename IsLocal>
void evaluate_local_jacobian_change(const TireModel<E>& model, TireData<E>& data, const VectorX& q,
                                    const VectorX& q_dot, const VectorX& q_ddot, const Loads& loads,
                                    const IsLocal& is_local) {
  const auto n = static_cast<Eigen::Index>(model.coordinate_count());
  require_argument(q.size() == n && q_dot.size() == n && q_ddot.size() == n, "tire state size", q.size(),
                   std::to_string(n) + " coordinates (q, q_dot and q_ddot)");
  if (data.local_stiffness_change.nonZeros() != model.pattern.nonZeros()) {
    data.local_mass_change = model.pattern;
    data.local_damping_change = model.pattern;
    data.local_stiffness_change = model.pattern;
  }
  const auto& mesh = model.mesh;
  std::vector<Vector3> positions(mesh.node_count());
  parallel_for(mesh.node_count(), data.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t node = begin; node < end; ++node)
      positions[node] = node_motion_value(mesh.node_positions[node], node_inputs(model, node, q),
                                          node_inputs(model, node, q_dot), node_inputs(model, node, q_ddot))
                            .position.template head<3>();
  });
  std::vector<std::size_t> local;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    Eigen::Matrix<double, 12, 1> x;
    for (int a = 0; a < 4; ++a) x.segment<3>(3 * a) = positions[mesh.elements[e][a]];
    if (is_local(e, x)) local.push_back(e);
  }
  // The motions of their nodes, once per node.
  std::vector<int> motion_index(mesh.node_count(), -1);
  std::vector<std::size_t> local_nodes;
  for (const std::size_t e : local)
    for (int a = 0; a < 4; ++a) {
      const std::size_t node = mesh.elements[e][a];
      if (motion_index[node] >= 0) continue;
      motion_index[node] = static_cast<int>(local_nodes.size());
      local_nodes.push_back(node);
    }
  std::vector<NodeMotion> motions(local_nodes.size());
  parallel_for(local_nodes.size(), data.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const std::size_t node = local_nodes[k];
      motions[k] = node_motion_with_derivatives(mesh.node_positions[node], node_inputs(model, node, q),
                                                node_inputs(model, node, q_dot), node_inputs(model, node, q_ddot));
    }
  });
  struct Change {
    Matrix30 mass, damping, stiffness;
  };
  std::vector<Change> changes(local.size());
  parallel_for(local.size(), data.threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const std::size_t e = local[k];
      std::array<const NodeMotion*, 4> element_motions;
      element::Vector24 z, z_dot;
      Eigen::Matrix<double, 12, 1> x, x_dot;
      for (int a = 0; a < 4; ++a) {
        const NodeMotion& motion = motions[static_cast<std::size_t>(motion_index[mesh.elements[e][a]])];
        element_motions[a] = &motion;
        z.segment<6>(6 * a) = motion.position;
        z_dot.segment<6>(6 * a) = motion.velocity;
        x.segment<3>(3 * a) = motion.position.head<3>();
        x_dot.segment<3>(3 * a) = motion.velocity.head<3>();
      }
      auto& element_data = data.elements[e];  // its outputs are scratch until the next evaluate_tire
      detail::evaluate_element(model, element_data, e, z, z_dot, true);
      element::ElementLoad load;
      const bool loaded = loads.element_load(e, x, x_dot, true, load);
      Change& change = changes[k];
      detail::element_blocks(element_data, element_motions, loaded ? &load : nullptr, true, change.mass,
                             change.damping, change.stiffness);
      change.mass -= data.element_mass[e];
      change.damping -= data.element_damping[e];
      change.stiffness -= data.element_stiffness[e];
    }
  });
  data.local_mass_change.coeffs().setZero();
  data.local_damping_change.coeffs().setZero();
  data.local_stiffness_change.coeffs().setZero();
  double* mass = data.local_mass_change.valuePtr();
  double* damping = data.local_damping_change.valuePtr();
  double* stiffness = data.local_stiffness_change.valuePtr();
  for (std::size_t k = 0; k < local.size(); ++k) {
    const auto& entries = model.element_entries[local[k]];
    for (int b = 0; b < 30; ++b)
      for (int a = 0; a < 30; ++a) {
        const int at = entries[a + 30 * b];
        if (at < 0) continue;
        mass[at] += changes[k].mass(a, b);
        damping[at] += changes[k].damping(a, b);
        stiffness[at] += changes[k].stiffness(a, b);
      }
  }
}

/// The wheel's equations without external element loads (no road).
template <element::ElementFormulation E>
void evaluate_tire(const TireModel<E>& model, TireData<E>& data, const VectorX& q, const VectorX& q_dot,
                   const VectorX& q_ddot, Evaluate what = Evaluate::residual) {
  evaluate_tire(model, data, q, q_dot, q_ddot, what, element::NoElementLoads{});
}

} // namespace fetire::tire

/// evaluate_tire for element policy E and element loads Loads, compiled once for fetire's own
/// programs (instances/; see FETIRE_ELEMENT_INSTANCES in element/floating_frame.hpp).
#define FETIRE_TIRE_ASSEMBLY_INSTANCES(kind, E, Loads)                                                            \
  kind template void fetire::tire::evaluate_tire<E, Loads>(                                                       \
      const fetire::tire::TireModel<E>&, fetire::tire::TireData<E>&, const fetire::VectorX&, const fetire::VectorX&, \
      const fetire::VectorX&, fetire::tire::Evaluate, const Loads&);

#ifdef FETIRE_EXTERN_TEMPLATES
#include "fetire/contact/brush_stribeck.hpp"
#include "fetire/contact/regularized_coulomb.hpp"
#include "fetire/contact/road_contact.hpp"
#include "fetire/element/corotational.hpp"
#include "fetire/element/craig_bampton.hpp"
FETIRE_TIRE_ASSEMBLY_INSTANCES(extern, fetire::element::CraigBamptonTrapezoid, fetire::element::NoElementLoads)
FETIRE_TIRE_ASSEMBLY_INSTANCES(extern, fetire::element::CraigBamptonTrapezoid,
                               fetire::contact::RoadContact<fetire::contact::BrushStribeck>)
FETIRE_TIRE_ASSEMBLY_INSTANCES(extern, fetire::element::CraigBamptonTrapezoid,
                               fetire::contact::RoadContact<fetire::contact::RegularizedCoulomb>)
FETIRE_TIRE_ASSEMBLY_INSTANCES(extern, fetire::element::CorotationalTrapezoid, fetire::element::NoElementLoads)
FETIRE_TIRE_ASSEMBLY_INSTANCES(extern, fetire::element::CorotationalTrapezoid,
                               fetire::contact::RoadContact<fetire::contact::BrushStribeck>)
FETIRE_TIRE_ASSEMBLY_INSTANCES(extern, fetire::element::CorotationalTrapezoid,
                               fetire::contact::RoadContact<fetire::contact::RegularizedCoulomb>)
#endif
