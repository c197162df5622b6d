#pragma once
/// \file
/// What crosses the wheel interface that every tire model presents to a vehicle (DESIGN.md §6,
/// "one wheel interface shared by the FE tire and the massless models"): the wheel's pose and
/// twist in, the force and moment at the wheel centre out, plus what the tire saw at the
/// contact (diagnostics for logs and plots). The massless tire (massless/force_element.hpp) is
/// the first implementation; the FE tire will present the same two structs, and the interface
/// itself (co-simulation and tight coupling) is built in this folder.
///
/// Frames and units: everything in the road frame (X forward, Y left, Z up, DESIGN.md §5), SI.
/// The contact frame is Rill's local track frame at the contact point P [Rill 2011, 2020]:
/// e_n the road's outward normal, e_x = normalized(e_yR x e_n) the wheel's heading in the track
/// plane (e_yR the rim's spin axis), e_y = e_n x e_x.

#include "fetire/core/fwd.hpp"

namespace fetire::wheel {

/// The state of the wheel (rim) that the vehicle gives the tire, road frame.
struct WheelState {
  /// C, the wheel centre, m.
  Vector3 position = Vector3::Zero();
  /// A_0R, the rim's orientation: maps rim components to road components; its columns are the
  /// rim's axes in the road frame, column 1 (the rim's y axis e_yR) is the spin axis, pointing
  /// to the wheel's left for a wheel rolling forward. Must be orthonormal with det = +1.
  Matrix3 rotation = Matrix3::Identity();
  /// v_C, the velocity of the wheel centre, m/s.
  Vector3 velocity = Vector3::Zero();
  /// omega, the rim's absolute angular velocity (spin included), rad/s. Its component
  /// Omega = e_yR . omega is the spin rate, > 0 for a wheel rolling forward.
  Vector3 angular_velocity = Vector3::Zero();
};

/// What the tire returns: the load on the wheel and the contact it came from.
struct WheelLoads {
  /// The road's force on the wheel, reduced to the wheel centre, road frame, N.
  Vector3 force = Vector3::Zero();
  /// The road's moment on the wheel about the wheel centre, road frame, N m.
  Vector3 moment = Vector3::Zero();

  // Diagnostics; when in_contact is false all are zero except contact_normal (+Z).
  bool in_contact = false;                     ///< the tire touches the road and pushes (deflection > 0)
  Vector3 contact_point = Vector3::Zero();     ///< P, m (road frame)
  Vector3 contact_normal = Vector3::UnitZ();   ///< e_n, unit (road frame)
  Vector3 longitudinal_direction = Vector3::Zero();  ///< e_x, unit (road frame)
  Vector3 lateral_direction = Vector3::Zero();       ///< e_y, unit (road frame)
  double static_radius = 0.0;      ///< r_S = |P - C|, m
  double deflection = 0.0;         ///< dz = R0 - r_S, m
  double deflection_rate = 0.0;    ///< d(dz)/dt, m/s
  double dynamic_radius = 0.0;     ///< r_D used in the slips, m
  double spin_rate = 0.0;          ///< Omega = e_yR . omega, rad/s
  double slip_x = 0.0;             ///< s_x, fraction (> 0 driving)
  double slip_y = 0.0;             ///< s_y (tan alpha in free rolling, > 0 for Fy > 0)
  double normal_load = 0.0;        ///< Fz >= 0, N
  double longitudinal_force = 0.0; ///< Fx along e_x, N
  double lateral_force = 0.0;      ///< Fy along e_y, N
  double aligning_moment = 0.0;    ///< Mz about e_n through P, N m
};

} // namespace fetire::wheel

namespace fetire::massless {
// Their home until release 0.2 (massless/wheel_interface.hpp); kept as names for one release.
using wheel::WheelLoads;
using wheel::WheelState;
} // namespace fetire::massless
