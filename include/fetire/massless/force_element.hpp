#pragma once
/// \file
/// The massless tire as a force element: a steady-state model (TMEasy or the tabular model)
/// with a linear vertical spring and damper, behind the wheel interface
/// (wheel/wheel_state.hpp). From the wheel's pose and twist and the road it finds the
/// contact point and the local track plane, the normal load, the slips, and returns the force
/// and moment at the wheel centre, by the equations (W1)-(W7) of MasslessTire::evaluate (the
/// signs of the slips are those of docs/theory/massless.md, "Sign conventions"); the geometry is Rill's [G. Rill, Road Vehicle Dynamics: Fundamentals
/// and Modeling, CRC Press 2011; 2nd ed. with A. Arrieta Castro 2020, the contact point and
/// the local track plane], cross-checked against Project Chrono's ChTMeasyTire (the slips and
/// the regularisation speed v_N = 0.01 m/s, r_D = (2 R0 + r_S) / 3).
///
/// | expression (M a model) | meaning |
/// |---|---|
/// | `steady_state_forces(model, Fz, s_x, s_y)` | `SteadyStateForces` {Fx, Fy, Mz}: N, N, N m; s_x a fraction, s_y = tan(alpha) |
/// | `model.validate()` | throws ArgumentError naming a parameter out of range |
///
/// The models have no camber, rolling-resistance moment, bore torque or transient (relaxation)
/// part (docs/theory/massless.md): a cambered wheel changes only the geometry (the contact
/// point moves, the lever arm of the forces changes), not the forces at given slips.

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "fetire/core/error.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/massless/tabular.hpp"
#include "fetire/massless/tmeasy.hpp"
#include "fetire/road/road.hpp"
#include "fetire/wheel/wheel_state.hpp"

namespace fetire::massless {

/// Fx, Fy, Mz of a steady-state model in its contact frame (the common result of
/// tmeasy_forces and tabular_forces).
struct SteadyStateForces {
  double Fx = 0.0;  ///< longitudinal force, N (> 0 driving)
  double Fy = 0.0;  ///< lateral force, N (> 0 for s_y > 0)
  double Mz = 0.0;  ///< aligning moment about the normal through the contact point, N m
};

/// TMEasy (T1)-(T9) at (Fz, s_x, s_y).
inline SteadyStateForces steady_state_forces(const TMeasyParameters& model, double load, double sx, double sy) {
  const TMeasyForces f = tmeasy_forces(model, load, sx, sy);
  return {f.Fx, f.Fy, f.Mz};
}

/// The tabular model (P1)-(P8) at (Fz, s_x, s_y).
inline SteadyStateForces steady_state_forces(const TabularModel& model, double load, double sx, double sy) {
  const TabularForces f = tabular_forces(model, load, sx, sy);
  return {f.Fx, f.Fy, f.Mz};
}

/// A steady-state tire model the force element can carry (see the table of the file comment).
template <typename M>
concept SteadyStateTireModel = requires(const M& model, double x) {
  { steady_state_forces(model, x, x, x) } -> std::same_as<SteadyStateForces>;
  model.validate();
};

/// What the force element needs besides the model's curves: the vertical tire and the rolling
/// radius, from the rig's static table (docs/file-formats.md, "Rig result": `static.R0_m`,
/// `Kz_N_per_m`, `effective_radius_m` per load).
struct VerticalProperties {
  double unloaded_radius = 0.0;     ///< R0, m
  double vertical_stiffness = 0.0;  ///< Kz of (W3), N/m
  double vertical_damping = 0.0;    ///< Dz of (W3), N s/m
  /// The loads of the rolling-radius table, N: > 0, strictly ascending, at least one.
  std::vector<double> rolling_radius_loads;
  /// The effective rolling radius r_e0 = V / Omega of free rolling at each load, m (> 0).
  std::vector<double> rolling_radius;

  /// \throws ArgumentError naming the field: R0 <= 0, Kz <= 0, Dz < 0, non-finite values, an
  /// empty or unequal table, loads not > 0 and ascending, radii not > 0
  void validate() const {
    require_argument(std::isfinite(unloaded_radius) && unloaded_radius > 0.0, "unloaded radius R0 [m]",
                     unloaded_radius, "finite and > 0");
    require_argument(std::isfinite(vertical_stiffness) && vertical_stiffness > 0.0, "vertical stiffness Kz [N/m]",
                     vertical_stiffness, "finite and > 0");
    require_argument(std::isfinite(vertical_damping) && vertical_damping >= 0.0, "vertical damping Dz [N s/m]",
                     vertical_damping, "finite and >= 0");
    require_argument(!rolling_radius_loads.empty(), "rolling radius table: number of loads",
                     rolling_radius_loads.size(), ">= 1");
    require_argument(rolling_radius.size() == rolling_radius_loads.size(), "rolling radius table: number of radii",
                     rolling_radius.size(), std::to_string(rolling_radius_loads.size()) + " (one per load)");
    for (std::size_t k = 0; k < rolling_radius_loads.size(); ++k) {
      const double load = rolling_radius_loads[k];
      const bool ascending = k == 0 || load > rolling_radius_loads[k - 1];
      require_argument(std::isfinite(load) && load > 0.0 && ascending,
                       "rolling radius table: " + detail::indexed("loads", k) + " [N]", load,
                       "finite, > 0 and ascending");
      require_argument(std::isfinite(rolling_radius[k]) && rolling_radius[k] > 0.0,
                       "rolling radius table: " + detail::indexed("radii", k) + " [m]", rolling_radius[k],
                       "finite and > 0");
    }
  }

  /// r_e at a load: linear between the table's loads, the end values beyond them (no
  /// extrapolation: r_e changes little with load, and a straight line through the ends would
  /// drift without bound for a vehicle's peak loads).
  /// \param load Fz >= 0, N
  /// \return m
  double rolling_radius_at(double load) const {
    const std::vector<double>& L = rolling_radius_loads;
    if (load <= L.front()) return rolling_radius.front();
    if (load >= L.back()) return rolling_radius.back();
    const std::size_t k = static_cast<std::size_t>(std::upper_bound(L.begin(), L.end(), load) - L.begin()) - 1;
    const double t = (load - L[k]) / (L[k + 1] - L[k]);
    return rolling_radius[k] + t * (rolling_radius[k + 1] - rolling_radius[k]);
  }
};

/// Which radius r_D turns the spin rate into a rolling speed in the slips (W5).
enum class DynamicRadius {
  /// The rig's effective rolling radius at the current load (VerticalProperties::rolling_radius_at):
  /// the radius with which the rig defined its s_x = 1 - V / (r_e0 omega), so that the model's
  /// curves are read at the slips they were measured at. The default.
  rolling_radius,
  /// Rill's estimate r_D = 2/3 R0 + 1/3 r_S from the deflected geometry [Rill; Chrono's R_eff].
  rill,
};

/// Options of the force element.
struct ForceElementOptions {
  /// v_N of (W5), m/s: Rill's small regularisation speed added to r_D |Omega| in the slips'
  /// denominator, so that they stay finite at stand-still (Chrono: 0.01 m/s). It changes the
  /// slips by the factor r_D |Omega| / (r_D |Omega| + v_N), 0.25 % at 4 m/s. 0 gives Rill's
  /// slips exactly; then a wheel that does not spin has undefined slips (refused).
  double regularization_speed = 0.01;
  DynamicRadius dynamic_radius = DynamicRadius::rolling_radius;

  /// \throws ArgumentError for a negative or non-finite v_N
  void validate() const {
    require_argument(std::isfinite(regularization_speed) && regularization_speed >= 0.0,
                     "regularization speed v_N [m/s]", regularization_speed, "finite and >= 0");
  }
};

namespace detail {

/// Tolerance of the orthonormality check of the rim's rotation: |A^T A - I|_max and |det A - 1|.
inline constexpr double rotation_tolerance = 1e-9;

inline void require_finite(const Vector3& v, const char* name) {
  if (!v.allFinite()) {
    std::ostringstream value;
    value << '[' << v.x() << ", " << v.y() << ", " << v.z() << ']';
    require_argument(false, std::string("wheel state: ") + name, value.str(), "finite");
  }
}

inline void require_wheel_state(const WheelState& s) {
  require_finite(s.position, "position [m]");
  require_finite(s.velocity, "velocity [m/s]");
  require_finite(s.angular_velocity, "angular velocity [rad/s]");
  require_argument(s.rotation.allFinite(), "wheel state: rotation", "(a non-finite entry)", "finite");
  const double orthogonality = (s.rotation.transpose() * s.rotation - Matrix3::Identity()).cwiseAbs().maxCoeff();
  require_argument(orthogonality <= rotation_tolerance, "wheel state: rotation, max |A^T A - I|", orthogonality,
                   "<= " + number(rotation_tolerance) + " (an orthonormal matrix)");
  const double determinant = s.rotation.determinant();
  require_argument(std::abs(determinant - 1.0) <= rotation_tolerance, "wheel state: rotation, det A", determinant,
                   "1 (a rotation, not a reflection)");
}

/// The contact frame at a surface point of normal n (W1): e_x = normalized(e_yR x n) and the
/// rim plane's direction e_zB = e_x x e_yR towards the centre ("up" in the rim plane). False
/// when the spin axis is (nearly) parallel to n: the wheel lies flat and has no heading.
inline bool track_directions(const Vector3& spin_axis, const Vector3& normal, Vector3& e_x, Vector3& e_zB) {
  e_x = spin_axis.cross(normal);
  const double length = e_x.norm();
  if (!(length > 1e-9)) return false;
  e_x /= length;
  e_zB = e_x.cross(spin_axis);
  return true;
}

} // namespace detail

/// The massless tire: a steady-state model, its vertical properties and the options; one
/// evaluation per call, no state (the model is steady state: no relaxation lengths).
template <SteadyStateTireModel Model>
class MasslessTire {
public:
  /// \throws ArgumentError for an invalid model, vertical properties or options
  MasslessTire(Model model, VerticalProperties vertical, ForceElementOptions options = {})
      : model_(std::move(model)), vertical_(std::move(vertical)), options_(options) {
    model_.validate();
    vertical_.validate();
    options_.validate();
  }

  const Model& model() const { return model_; }
  const VerticalProperties& vertical() const { return vertical_; }
  const ForceElementOptions& options() const { return options_; }

  /// The road's load on the wheel, (W1)-(W7):
  /// (W1) the road is probed at C - R0 e_zB (e_zB the rim plane's upward direction for the
  ///      road frame's Z), then again at the contact point found, and the second surface point
  ///      and normal e_n define the local track plane; e_x = normalized(e_yR x e_n),
  ///      e_y = e_n x e_x;
  /// (W2) P = C - r_S e_zB on the track plane, r_S = e_n.(C - S) / (e_n.e_zB) = |P - C| the
  ///      static radius; dz = R0 - r_S;
  /// (W3) Fz = max(0, Kz dz + Dz dz_dot), dz_dot = -e_n.v_P: never pulling;
  /// (W4) v_P = v_C + omega_K x (P - C), omega_K = omega - Omega e_yR the rim's angular velocity
  ///      without its spin Omega = e_yR.omega; v_x = e_x.v_P, v_y = e_y.v_P;
  /// (W5) s_x = -(v_x - r_D Omega) / (r_D |Omega| + v_N), s_y = -v_y / (r_D |Omega| + v_N);
  /// (W6) (Fx, Fy, Mz) of the model at (Fz, s_x, s_y);
  /// (W7) F = Fx e_x + Fy e_y + Fz e_n at P; the moment at C: (P - C) x F + Mz e_n.
  /// Off the road (the probe finds no surface, the spin axis is parallel to the normal, or
  /// dz <= 0) the loads are zero and in_contact is false.
  /// \param state the wheel's pose and twist (road frame)
  /// \param road the road surface
  /// \return the loads at the centre and the contact's diagnostics
  /// \throws ArgumentError for a non-finite state, a rotation that is not orthonormal, or
  ///         (v_N = 0 only) a wheel in contact that does not spin
  WheelLoads evaluate(const WheelState& state, const road::Road& road) const {
    detail::require_wheel_state(state);
    WheelLoads out;
    const Vector3& C = state.position;
    const Vector3 spin_axis = state.rotation.col(1);
    const double R0 = vertical_.unloaded_radius;

    // (W1), (W2): first estimate with the road frame's vertical, then the track plane twice.
    Vector3 e_x, e_zB;
    if (!detail::track_directions(spin_axis, Vector3::UnitZ(), e_x, e_zB)) return out;
    road::SurfacePoint surface = road.probe(C - R0 * e_zB);
    Vector3 P = Vector3::Zero();
    double static_radius = 0.0;
    for (int pass = 0; pass < 2; ++pass) {
      if (!surface.found || !detail::track_directions(spin_axis, surface.normal, e_x, e_zB)) return out;
      const double cosine = surface.normal.dot(e_zB);  // cos of the camber against the track plane
      if (!(cosine > 0.0)) return out;
      static_radius = surface.normal.dot(C - surface.surface_point) / cosine;
      P = C - static_radius * e_zB;
      if (pass == 0) surface = road.probe(P);
    }
    const Vector3 e_n = surface.normal;
    const double deflection = R0 - static_radius;
    if (!(deflection > 0.0)) return out;

    // (W4), (W3)
    const double spin_rate = spin_axis.dot(state.angular_velocity);
    const Vector3 carrier_angular_velocity = state.angular_velocity - spin_rate * spin_axis;
    const Vector3 v_P = state.velocity + carrier_angular_velocity.cross(P - C);
    const double deflection_rate = -e_n.dot(v_P);
    const double Fz = std::max(
        0.0, vertical_.vertical_stiffness * deflection + vertical_.vertical_damping * deflection_rate);

    // (W5)
    const double r_D = options_.dynamic_radius == DynamicRadius::rolling_radius
                           ? vertical_.rolling_radius_at(Fz)
                           : 2.0 / 3.0 * R0 + 1.0 / 3.0 * static_radius;
    const Vector3 e_y = e_n.cross(e_x);
    const double v_x = e_x.dot(v_P);
    const double v_y = e_y.dot(v_P);
    const double denominator = r_D * std::abs(spin_rate) + options_.regularization_speed;
    if (!(denominator > 0.0))
      require_argument(false, "spin rate Omega [rad/s] of a wheel in contact", spin_rate,
                       "!= 0 with the regularization speed v_N = 0 (the slips are undefined)");
    const double sx = -(v_x - r_D * spin_rate) / denominator;
    const double sy = -v_y / denominator;

    // (W6), (W7)
    const SteadyStateForces f = steady_state_forces(model_, Fz, sx, sy);
    const Vector3 force = f.Fx * e_x + f.Fy * e_y + Fz * e_n;
    out.force = force;
    out.moment = (P - C).cross(force) + f.Mz * e_n;
    out.in_contact = true;
    out.contact_point = P;
    out.contact_normal = e_n;
    out.longitudinal_direction = e_x;
    out.lateral_direction = e_y;
    out.static_radius = static_radius;
    out.deflection = deflection;
    out.deflection_rate = deflection_rate;
    out.dynamic_radius = r_D;
    out.spin_rate = spin_rate;
    out.slip_x = sx;
    out.slip_y = sy;
    out.normal_load = Fz;
    out.longitudinal_force = f.Fx;
    out.lateral_force = f.Fy;
    out.aligning_moment = f.Mz;
    return out;
  }

private:
  Model model_;
  VerticalProperties vertical_;
  ForceElementOptions options_;
};

static_assert(SteadyStateTireModel<TMeasyParameters>);
static_assert(SteadyStateTireModel<TabularModel>);

} // namespace fetire::massless
