#pragma once
/// \file
/// Accepting a step of the road contact (33.6): the bristles' anchors, modes and the contact
/// outputs of 33.3.11 advance to the accepted state. The tire's system (tire/tire_system.hpp)
/// fills in where every mesh node is and how fast it moves; this piece keeps those
/// workspaces, sized once for the mesh (the step loop allocates nothing), finds the wheel's
/// heading in the road plane for the patch length, and calls accept_contact_step
/// (contact/road_contact.hpp).

#include <cstddef>
#include <vector>

#include "fetire/contact/road_contact.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/mesh/tire_mesh.hpp"
#include "fetire/road/ground.hpp"

namespace fetire::contact {

/// Forward in the road plane for a wheel whose rim has the rotation `rim_rotation` (columns:
/// the rim's axes, inertial): the spin axis (column 1) crossed with Z, whatever the spin
/// angle; +X when the spin axis is vertical.
inline Vector3 heading_in_road_plane(const Matrix3& rim_rotation) {
  const Vector3 heading = rim_rotation.col(1).cross(Vector3::UnitZ());
  return heading.norm() > 1e-12 ? Vector3(heading.normalized()) : Vector3::UnitX();
}

/// The node positions and velocities of an accepted state, and the call that accepts it.
struct ContactAcceptance {
  std::vector<Vector3> node_positions;   ///< every mesh node at the accepted time, inertial, m
  std::vector<Vector3> node_velocities;  ///< m/s

  explicit ContactAcceptance(std::size_t node_count) : node_positions(node_count), node_velocities(node_count) {}

  /// Accepts the state at `time` whose nodes are in node_positions and node_velocities.
  /// \param wheel_centre the rim centre (moments), inertial, m
  /// \param rim_rotation the rim's rotation (its heading in the road plane: the patch length)
  template <ContactLaw L>
  void accept(const ContactModel<L>& model, ContactData& data, const mesh::TireMesh& mesh, const road::Ground& ground,
              double time, const Vector3& wheel_centre, const Matrix3& rim_rotation) const {
    accept_contact_step(model, data, mesh, ground, time, node_positions, node_velocities, wheel_centre,
                        heading_in_road_plane(rim_rotation));
  }
};

} // namespace fetire::contact
