#pragma once
/// \file
/// The wheel with a flexible tire (33.2.4): the shell of the mesh's elements on a rigid rim.
/// TireModel<E> is immutable after construction (mesh, laminates, one element reference per
/// profile segment shared by every ring, element models, coordinate map, the sparse pattern
/// of the Jacobians); TireData<E> holds everything that changes (element states with their
/// warm-started frames, node motions, results, workspaces). The equations are assembled by
/// tire/assembly.hpp.
///
/// **Coordinates** (33.2.2, 33.2.4): free node n owns q[c_n .. c_n + 6) = (Delta r, Delta pi):
/// its displacement from the undeformed position in rim components, m, and the 3-1-2 angles
/// of its frame relative to the rim frame, rad; zero in the undeformed tire. Bead nodes are
/// fixed to the rim and own none. The six rim coordinates come last: r_w (wheel centre,
/// inertial, m) and pi_w (3-1-2 angles of the rim frame, rad). mesh.coordinate_count =
/// 6 (n_s - 1) n_alpha + 6.
///
/// The coordinate map (which coordinates each element's slots read, and the Jacobians'
/// pattern) comes from tire/coordinate_map.hpp, the one place that a reduction replaces.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <iomanip>
#include <memory>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "fetire/core/error.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/core/parallel.hpp"
#include "fetire/core/sparse.hpp"
#include "fetire/description/tire_description.hpp"
#include "fetire/element/concepts.hpp"
#include "fetire/element/floating_frame.hpp"
#include "fetire/material/laminate.hpp"
#include "fetire/mesh/tire_mesh.hpp"
#include "fetire/tire/coordinate_map.hpp"
#include "fetire/tire/node_motion.hpp"
#include "fetire/tire/shell_properties.hpp"

namespace fetire::tire {

using VectorX = Eigen::VectorXd;
using Matrix24x30 = Eigen::Matrix<double, 24, 30>;
using Matrix30 = Eigen::Matrix<double, 30, 30>;
using Vector30 = Eigen::Matrix<double, 30, 1>;

/// Settings of a tire model that are not in the tire file.
struct TireOptions {
  Vector3 gravity{0.0, 0.0, -9.81};  ///< gravitational acceleration, inertial frame, m/s^2 (zero: off)
  /// Inflation pressure, Pa; negative (default) means the tire file's inflation_pressure.
  double pressure = -1.0;
};

/// Immutable model of a wheel with a flexible tire, for element policy E. Its coordinate map
/// (element slots, the Jacobians' pattern, tire/coordinate_map.hpp) is its base.
template <element::ElementFormulation E>
struct TireModel : CoordinateMap {
  static_assert(element::PlaceableElement<E>,
                "TireModel<E>: make_tire_model builds E::Model from each element's reference and placement "
                "(element::PlaceableElement)");

  TireDescription description;
  mesh::TireMesh mesh;
  std::vector<material::Laminate> laminates;  ///< per material zone
  /// One reference (linear K, M, modes) per profile segment, shared by every ring (DESIGN.md §3).
  std::vector<std::shared_ptr<const element::ElementReference>> segment_references;
  std::vector<typename E::Model> elements;
  std::vector<double> node_mass;   ///< each node's share of the shell mass (a quarter of each element's), kg
  double shell_mass = 0.0;         ///< kg
  double pressure = 0.0;           ///< inflation (gauge) pressure, Pa
  Vector3 gravity = Vector3::Zero();  ///< m/s^2
  double rim_mass = 0.0;           ///< kg
  Vector3 rim_inertia = Vector3::Zero();  ///< principal moments about the wheel centre, rim frame, kg m^2

  std::size_t coordinate_count() const { return mesh.coordinate_count; }
  std::size_t free_coordinate_count() const { return mesh.rim_first_coordinate; }
  int rim_first() const { return static_cast<int>(mesh.rim_first_coordinate); }
};

/// Mutable state of one tire model: element states (warm-started frames) and results.
template <element::ElementFormulation E>
struct TireData {
  explicit TireData(const TireModel<E>& model, unsigned thread_request = 0)
      : threads(thread_count(thread_request)), node_motions(model.mesh.node_count()),
        node_forces(model.mesh.node_count(), Vector6::Zero()), element_forces(model.mesh.element_count()),
        element_stiffness(model.mesh.element_count()), element_damping(model.mesh.element_count()),
        element_mass(model.mesh.element_count()), residual(VectorX::Zero(model.coordinate_count())),
        jacobian_q(model.pattern), jacobian_qdot(model.pattern), mass(model.pattern) {
    elements.reserve(model.elements.size());
    for (const auto& element_model : model.elements) elements.emplace_back(element_model);
  }

  unsigned threads;                           ///< threads used for elements and nodes
  /// Factor on the model's pressure (a load factor for continuation, tire/inflation.hpp).
  double pressure_factor = 1.0;
  std::vector<typename E::Data> elements;
  std::vector<NodeMotion> node_motions;       ///< last evaluation: absolute motion of every node
  std::vector<Vector6> node_forces;           ///< absolute nodal force g = sum_e (M_k z_ddot + k_k) - f_gravity
  std::vector<Eigen::Matrix<double, 24, 1>> element_forces;  ///< M_k z_ddot + k_k per element
  std::vector<Matrix30> element_stiffness, element_damping, element_mass;  ///< generalised element blocks

  VectorX residual;        ///< F(q, q_dot, q_ddot) = M q_ddot + k - Q
  SparseMatrix jacobian_q;    ///< dF/dq (the elements' dM_k/dz z_ddot left out, tire/assembly.hpp)
  SparseMatrix jacobian_qdot; ///< dF/dq_dot
  SparseMatrix mass;          ///< dF/dq_ddot = M(q)
  /// Changes of M, dF/dq_dot and dF/dq on a few elements since the last evaluation with
  /// Jacobians (evaluate_local_jacobian_change; empty until its first call).
  SparseMatrix local_mass_change, local_damping_change, local_stiffness_change;
  double elastic_energy = 0.0;  ///< J
  double kinetic_energy = 0.0;  ///< shell and rim, J
  long long evaluations = 0;
};

/// Builds the model: mesh, laminates, per-segment element references, element placements,
/// lumped node masses, coordinate map and sparse pattern.
/// \throws ArgumentError for inconsistent input (naming the quantity)
template <element::ElementFormulation E>
TireModel<E> make_tire_model(const TireDescription& description, const TireOptions& options = {}) {
  TireModel<E> model;
  model.description = description;
  model.mesh = tire_mesh(description);
  model.laminates = zone_laminates(description);
  model.pressure = options.pressure < 0.0 ? description.inflation_pressure : options.pressure;
  require_argument(std::isfinite(model.pressure), "pressure [Pa]", model.pressure, "a finite number");
  require_argument(options.gravity.allFinite(), "gravity [m/s^2]", options.gravity.norm(), "finite components");
  model.gravity = options.gravity;
  model.rim_mass = description.rim.mass;
  model.rim_inertia = description.rim.inertia;
  require_argument(model.rim_mass > 0.0, "rim.mass [kg]", model.rim_mass, "> 0");
  require_argument(model.rim_inertia.minCoeff() > 0.0, "rim.inertia [kg m^2]", model.rim_inertia.minCoeff(),
                   "> 0 for each principal moment");

  const auto& mesh = model.mesh;
  const element::DrillingParameters drilling{description.fe_options.drilling_stiffness_factor,
                                             description.fe_options.drilling_frequency};
  const element::ElementDamping damping{description.damping.beta, description.damping.modal_damping_ratio};
  model.segment_references.resize(mesh.segment_count);
  for (std::size_t j = 0; j < mesh.segment_count; ++j) {
    const std::size_t zone = mesh.profile.segment_zone[j];
    try {
      model.segment_references[j] =
          element::make_element_reference(mesh.segment_shapes[j].local_nodes, model.laminates[zone], drilling, damping);
    } catch (const Error& e) {
      throw ArgumentError("tire '" + description.name + "', profile segment " + std::to_string(j) + " (zone '" +
                          description.zones[zone].name + "'): " + e.what());
    }
  }

  model.node_mass.assign(mesh.node_count(), 0.0);
  model.elements.reserve(mesh.element_count());
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const std::size_t j = mesh.element_segment(e);
    const Matrix3 rotation = mesh.section_rotation(mesh.element_section(e));
    element::FloatingFrameModel element_model;  // what a placeable element's Model is made from
    element_model.reference = model.segment_references[j];
    // Node frames are parallel to the rim frame in the undeformed tire (element-pitfalls.md 1).
    element_model.placement = element::ElementPlacement::with_aligned_nodes(
        rotation * mesh.segment_shapes[j].frame_section0, rotation * mesh.segment_shapes[j].origin_section0);
    element_model.tolerance = description.fe_options.error_tolerance;
    model.elements.emplace_back(element_model);
    const double element_mass = mesh.segment_shapes[j].area * model.laminates[mesh.element_zone[e]].mass_per_area;
    model.shell_mass += element_mass;
    for (const std::size_t n : mesh.elements[e]) model.node_mass[n] += 0.25 * element_mass;
  }

  // The coordinate map of the full model (reduction/full.hpp), built in the one place that a
  // reduction will replace.
  static_cast<CoordinateMap&>(model) = full_coordinate_map(mesh);
  return model;
}

/// The tire's coordinates of the undeformed wheel with its centre at `rim_position` and its
/// frame at the 3-1-2 angles `rim_angles` (zero velocities are the caller's).
template <element::ElementFormulation E>
VectorX undeformed_coordinates(const TireModel<E>& model, const Vector3& rim_position = Vector3::Zero(),
                               const Vector3& rim_angles = Vector3::Zero()) {
  VectorX q = VectorX::Zero(static_cast<Eigen::Index>(model.coordinate_count()));
  q.segment<3>(model.rim_first()) = rim_position;
  q.segment<3>(model.rim_first() + 3) = rim_angles;
  return q;
}

/// The signature of a model's mesh for state files (integrate/state_file.hpp): tire name,
/// element, n_s, n_alpha, coordinate count and a hash of the undeformed node positions, so
/// that a state saved on another mesh, or on another tire of the same mesh size, is refused
/// (the manual warns that initial-condition files of another mesh are incompatible).
template <element::ElementFormulation E>
std::string mesh_signature(const TireModel<E>& model) {
  // FNV-1a over the bits of every node coordinate: equal meshes give equal hashes exactly.
  std::uint64_t hash = 14695981039346656037ull;
  for (const Vector3& position : model.mesh.node_positions)
    for (int k = 0; k < 3; ++k) {
      std::uint64_t bits = 0;
      const double value = position[k];
      std::memcpy(&bits, &value, sizeof bits);
      for (int byte = 0; byte < 8; ++byte) {
        hash ^= (bits >> (8 * byte)) & 0xffu;
        hash *= 1099511628211ull;
      }
    }
  std::ostringstream out;
  out << "fetire-tire '" << model.description.name << "' element=" << E::name << " n_s=" << model.mesh.segment_count
      << " n_alpha=" << model.mesh.section_count << " coordinates=" << model.coordinate_count() << " geometry=" << std::hex
      << std::setw(16) << std::setfill('0') << hash;
  return out.str();
}

/// The 12 node-map inputs x = (Delta r, Delta pi, r_w, pi_w) of node n from a coordinate
/// vector (zeros for a bead node's own six).
template <element::ElementFormulation E>
Vector12 node_inputs(const TireModel<E>& model, std::size_t node, const VectorX& q) {
  Vector12 x;
  const std::ptrdiff_t first = model.mesh.node_first_coordinate[node];
  if (first == mesh::no_coordinate) x.head<6>().setZero();
  else x.head<6>() = q.segment<6>(first);
  x.tail<6>() = q.segment<6>(model.rim_first());
  return x;
}

/// Starts every element's frame solve from the undeformed element carried by the rim pose
/// in q (call after a jump of the state; time stepping warm-starts from the last frame).
template <element::ElementFormulation E>
void reset_element_frames(const TireModel<E>& model, TireData<E>& data, const VectorX& q) {
  const Vector3 rim_position = q.segment<3>(model.rim_first());
  const Matrix3 rim_rotation = rotation_312(Vector3(q.segment<3>(model.rim_first() + 3)));
  for (std::size_t e = 0; e < model.elements.size(); ++e) {
    data.elements[e].frame_orientation = rim_rotation * model.elements[e].placement.frame;
    data.elements[e].frame_origin = rim_position + rim_rotation * model.elements[e].placement.origin;
  }
}

} // namespace fetire::tire

/// make_tire_model for element policy E, compiled once for fetire's own programs (instances/;
/// see FETIRE_ELEMENT_INSTANCES in element/floating_frame.hpp for the scheme).
#define FETIRE_TIRE_MODEL_INSTANCES(kind, E)                                                          \
  kind template fetire::tire::TireModel<E> fetire::tire::make_tire_model<E>(const fetire::TireDescription&, \
                                                                           const fetire::tire::TireOptions&);

#ifdef FETIRE_EXTERN_TEMPLATES
#include "fetire/element/corotational.hpp"
#include "fetire/element/craig_bampton.hpp"
FETIRE_TIRE_MODEL_INSTANCES(extern, fetire::element::CraigBamptonTrapezoid)
FETIRE_TIRE_MODEL_INSTANCES(extern, fetire::element::CorotationalTrapezoid)
#endif
