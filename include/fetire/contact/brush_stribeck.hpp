#pragma once
/// \file
/// The specification's brush law (33.2.5): a bristle presses on the road with
/// N = k_n Delta_n + d_n dDelta_n/dt, never pulling (33.5); its tip sticks to an anchor on
/// the road while the spring-damper force k_tau Delta_tau + d_tau dDelta_tau/dt stays within
/// f0 N, and slides with the force f(v_s) N otherwise (33.6), f following Stribeck's curve
/// (33.7) f(v_s) = f_inf + (f0 - f_inf) exp(-(v_s / v_str)^delta).
///
/// **Modes between steps.** The mode of the last accepted step decides the switch: a
/// sticking bristle starts to slide when the trial force T = k_tau Delta_tau + d_tau v
/// exceeds f0 N (static friction); a sliding one sticks again when T falls to f(v_s) N or
/// below (the root slows down or turns). While it slides the force acts along T, and when
/// the step is accepted the anchor is moved so that the spring holds the sliding force,
/// k_tau |Delta_tau| = f N: the tip is dragged behind the root as a massless tip would be.
/// The hysteresis between f0 and f keeps the mode from flipping with the step size.
/// docs/theory/contact.md derives the derivatives.

#include <algorithm>
#include <cassert>
#include <cmath>
#include <type_traits>

#include "fetire/contact/concepts.hpp"
#include "fetire/core/error.hpp"
#include "fetire/description/tire_description.hpp"

namespace fetire::contact {

/// Friction parameters of the brush law (33.3.5, Figure 33.47).
struct StribeckFriction {
  double static_coefficient = 0.8;      ///< f0
  double sliding_coefficient = 0.55;    ///< f_inf, at large sliding velocity
  double stribeck_velocity = 3.0;       ///< v_str, m/s
  double exponent = 1.0;                ///< delta of (33.7), in [0.5, 1]

  /// f(v_s) of (33.7); \param sliding_speed v_s >= 0, m/s
  double coefficient(double sliding_speed) const {
    return sliding_coefficient +
           (static_coefficient - sliding_coefficient) * std::exp(-std::pow(sliding_speed / stribeck_velocity, exponent));
  }
  /// df/dv_s, 1/(m/s). At v_s = 0 the one-sided limit for delta = 1; for delta < 1 that limit
  /// is infinite and zero is returned (the sliding direction is undefined there anyway).
  double coefficient_derivative(double sliding_speed) const {
    if (sliding_speed <= 0.0) return exponent == 1.0 ? -(static_coefficient - sliding_coefficient) / stribeck_velocity : 0.0;
    const double ratio = sliding_speed / stribeck_velocity;
    return -(static_coefficient - sliding_coefficient) * std::exp(-std::pow(ratio, exponent)) * exponent *
           std::pow(ratio, exponent - 1.0) / stribeck_velocity;
  }
};

/// Checks the friction parameters; \throws ArgumentError naming the parameter.
inline void require_valid(const StribeckFriction& friction) {
  require_argument(std::isfinite(friction.static_coefficient) && friction.static_coefficient >= 0.0, "f0",
                   friction.static_coefficient, ">= 0");
  require_argument(std::isfinite(friction.sliding_coefficient) && friction.sliding_coefficient >= 0.0 &&
                       friction.sliding_coefficient <= friction.static_coefficient,
                   "f_inf", friction.sliding_coefficient, "in [0, f0] (Stribeck: friction falls with sliding speed)");
  require_argument(std::isfinite(friction.stribeck_velocity) && friction.stribeck_velocity > 0.0,
                   "Stribeck velocity [m/s]", friction.stribeck_velocity, "> 0");
  require_argument(friction.exponent >= 0.5 && friction.exponent <= 1.0, "Stribeck exponent delta", friction.exponent,
                   "in [0.5, 1] (33.7)");
}

/// The brush law with stick/slip and Stribeck friction, (33.5)-(33.7).
struct BrushStribeck {
  static constexpr const char* name = "brush-stribeck";
  static constexpr bool stateless = false;

  StribeckFriction friction;
  /// False: normal forces only (the manual's equilibrium with friction off, 33.3.13).
  bool friction_enabled = true;

  void validate() const { require_valid(friction); }

  BristleResponse respond(const BristleKinematics& kinematics, const BristleStiffness& stiffness,
                          FrictionMode previous_mode) const {
    BristleResponse response;
    response.mode = previous_mode;
    const double normal = stiffness.normal_stiffness * kinematics.penetration +
                          stiffness.normal_damping * kinematics.penetration_rate;  // (33.5)
    if (normal <= 0.0) {  // separating faster than the bristle relaxes: it never pulls
      response.mode = FrictionMode::sliding;
      return response;
    }
    response.normal_force = normal;
    response.normal_force_penetration = stiffness.normal_stiffness;
    response.normal_force_rate = stiffness.normal_damping;
    if (!friction_enabled) return response;

    const Vector3 trial = stiffness.shear_stiffness * kinematics.deviation +
                          stiffness.shear_damping * kinematics.sliding_velocity;  // (33.6) sticking force
    const double trial_norm = trial.norm();
    const double speed = kinematics.sliding_velocity.norm();
    const double sliding_coefficient = friction.coefficient(speed);  // (33.7)
    const bool slides = previous_mode == FrictionMode::sticking ? trial_norm > friction.static_coefficient * normal
                                                                : trial_norm > sliding_coefficient * normal;
    if (!slides) {
      response.mode = FrictionMode::sticking;
      response.friction_force = -trial;
      response.friction_deviation = -stiffness.shear_stiffness * Matrix3::Identity();
      response.friction_velocity = -stiffness.shear_damping * Matrix3::Identity();
      return response;
    }
    // (33.6) sliding: F = -f(v_s) N e, e = T / |T|.
    response.mode = FrictionMode::sliding;
    response.friction_coefficient = sliding_coefficient;
    const Vector3 direction = trial / trial_norm;
    response.friction_force = -sliding_coefficient * normal * direction;
    const Matrix3 direction_trial = (Matrix3::Identity() - direction * direction.transpose()) / trial_norm;
    response.friction_deviation = -sliding_coefficient * normal * stiffness.shear_stiffness * direction_trial;
    response.friction_velocity = -sliding_coefficient * normal * stiffness.shear_damping * direction_trial;
    // For delta < 1, f' grows without bound as v_s -> 0; the Jacobian takes it at no less than
    // 1e-3 v_str (the force itself is exact), so that Newton is not thrown by a near-infinite slope.
    if (speed > 0.0)
      response.friction_velocity -=
          normal *
          friction.coefficient_derivative(friction.exponent < 1.0 ? std::max(speed, 1e-3 * friction.stribeck_velocity)
                                                                  : speed) *
          direction * (kinematics.sliding_velocity / speed).transpose();
    response.friction_penetration = -sliding_coefficient * stiffness.normal_stiffness * direction;
    response.friction_rate = -sliding_coefficient * stiffness.normal_damping * direction;
    return response;
  }

  Vector3 deviation_after_step(const BristleKinematics& kinematics, const BristleStiffness& stiffness,
                               const BristleResponse& response) const {
    if (response.normal_force <= 0.0 || !friction_enabled) return Vector3::Zero();
    if (response.mode == FrictionMode::sticking) return kinematics.deviation;
    // Sliding: the spring alone holds the sliding force, along the force's line.
    assert(stiffness.shear_stiffness > 0.0);
    return (-1.0 / stiffness.shear_stiffness) * response.friction_force;
  }
};

static_assert(ContactLaw<BrushStribeck>);

/// The brush law with the friction parameters of a tire file's "contact" block (33.3.5).
/// \throws ArgumentError for parameters outside their ranges
inline BrushStribeck brush_stribeck_from(const ContactParameters& contact) {
  BrushStribeck law;
  law.friction.static_coefficient = contact.f0;
  law.friction.sliding_coefficient = contact.f_inf;
  law.friction.stribeck_velocity = contact.v_stribeck;
  law.friction.exponent = contact.stribeck_exponent;
  require_valid(law.friction);
  return law;
}

/// The law of a tire file's "contact" block (the rig's customisation point, rig::RigContactLaw):
/// brush_stribeck_from().
inline BrushStribeck contact_law_from(std::type_identity<BrushStribeck>, const ContactParameters& contact) {
  return brush_stribeck_from(contact);
}

/// The same law with friction off (the rig's load equilibria, 33.3.13.4.1): bristles carry
/// normal forces only.
inline BrushStribeck frictionless(BrushStribeck law) {
  law.friction_enabled = false;
  return law;
}

} // namespace fetire::contact
