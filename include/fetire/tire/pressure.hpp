#pragma once
/// \file
/// Inflation pressure (33.2.6): a follower load normal to each element, with the opposite
/// total force and moment applied to the rim, so that the wheel as a whole feels none.
///
/// On element e with current nodes x_0..x_3 the pressure p pushes with the force p a_e,
/// a_e = 1/2 (x_2 - x_0) x (x_3 - x_1) (area times unit normal of the flat quadrilateral;
/// the projected area vector of a warped one), shared equally by the four nodes, outward
/// for elements counter-clockwise about the outward normal (mesh/tire_mesh.hpp). The rim
/// receives F_c = -sum_i f_i and M_c = -sum_i (r_i - r_w) x f_i.
///
/// In the tire's coordinates (33.2.2) the virtual work of these forces is
///     sum_i f_i . delta r_i + F_c . delta r_w + M_c . delta phi_w,
///     delta r_i = delta r_w + delta phi_w x (r_i - r_w) + A_0w delta(Delta r_i),
/// so the rim's terms cancel exactly and what is left is the generalised force
/// A_0w^T f_i on the relative position Delta r_i of each free node: the pressure force in
/// rim components, computed from the rim-frame node positions r_i0 + Delta r_i. It does not
/// depend on the rim's pose, and a bead node (fixed to the rim) receives nothing. The test
/// tests/tire/test_pressure.cpp checks this against the physical forces and the
/// compensation carried through the node map (tire/node_motion.hpp).

#include <array>

#include "fetire/core/fwd.hpp"
#include "fetire/core/rotation.hpp"

namespace fetire::tire {

/// One element's pressure force per node (the same for all four) and its derivatives.
struct ElementPressureForce {
  Vector3 nodal_force;                    ///< p a_e / 4, components of the frame of the positions, N
  std::array<Matrix3, 4> nodal_force_derivative;  ///< d(p a_e / 4)/dx_b, b = 0..3, N/m
};

/// \param pressure gauge pressure p, Pa
/// \param x the element's four node positions (any one frame), m
template <typename = void>  // compiled only where it is used (docs/architecture.md)
ElementPressureForce element_pressure_force(double pressure, const std::array<Vector3, 4>& x) {
  const double share = 0.25 * pressure;
  const Vector3 d1 = x[2] - x[0], d2 = x[3] - x[1];
  ElementPressureForce out;
  out.nodal_force = share * 0.5 * d1.cross(d2);
  // d(d1 x d2) = -skew(d2) d(d1) + skew(d1) d(d2), d1 = x2 - x0, d2 = x3 - x1.
  out.nodal_force_derivative = {share * 0.5 * skew(d2), -share * 0.5 * skew(d1), -share * 0.5 * skew(d2),
                                share * 0.5 * skew(d1)};
  return out;
}

} // namespace fetire::tire
