#pragma once
/// \file
/// A second contact law behind the same seam: the normal force of (33.5) and Coulomb
/// friction regularised in the sliding velocity, F = -mu N v / sqrt(|v|^2 + eps^2), with no
/// stick anchor. It sticks only approximately (a creep of order eps under a tangential load)
/// and has no static-friction peak; it is smooth, stateless and cheap, the usual choice of
/// multibody codes, and proves that the contact kernel does not depend on the brush law.

#include <cmath>
#include <type_traits>

#include "fetire/contact/concepts.hpp"
#include "fetire/core/error.hpp"
#include "fetire/description/tire_description.hpp"

namespace fetire::contact {

/// Regularised Coulomb friction with the normal force of (33.5).
struct RegularizedCoulomb {
  static constexpr const char* name = "regularized-coulomb";
  static constexpr bool stateless = true;

  double friction_coefficient = 0.8;       ///< mu
  double regularization_velocity = 0.01;   ///< eps, m/s: the friction reaches 71 % of mu N at |v| = eps

  void validate() const {
    require_argument(std::isfinite(friction_coefficient) && friction_coefficient >= 0.0, "friction coefficient mu",
                     friction_coefficient, ">= 0");
    require_argument(std::isfinite(regularization_velocity) && regularization_velocity > 0.0,
                     "regularization velocity eps [m/s]", regularization_velocity, "> 0");
  }

  BristleResponse respond(const BristleKinematics& kinematics, const BristleStiffness& stiffness, FrictionMode) const {
    BristleResponse response;
    const double normal = stiffness.normal_stiffness * kinematics.penetration +
                          stiffness.normal_damping * kinematics.penetration_rate;
    response.mode = FrictionMode::sliding;
    if (normal <= 0.0) return response;
    response.normal_force = normal;
    response.normal_force_penetration = stiffness.normal_stiffness;
    response.normal_force_rate = stiffness.normal_damping;
    const Vector3& v = kinematics.sliding_velocity;
    const double root = std::sqrt(v.squaredNorm() + regularization_velocity * regularization_velocity);
    const Vector3 shape = v / root;  // |shape| < 1
    response.friction_force = -friction_coefficient * normal * shape;
    response.friction_coefficient = friction_coefficient * shape.norm();
    response.friction_velocity =
        -friction_coefficient * normal * (Matrix3::Identity() - shape * shape.transpose()) / root;
    response.friction_penetration = -friction_coefficient * stiffness.normal_stiffness * shape;
    response.friction_rate = -friction_coefficient * stiffness.normal_damping * shape;
    return response;
  }

  Vector3 deviation_after_step(const BristleKinematics&, const BristleStiffness&, const BristleResponse&) const {
    return Vector3::Zero();
  }
};

static_assert(ContactLaw<RegularizedCoulomb>);

/// Regularised Coulomb for a tire file's "contact" block (the rig's customisation point,
/// rig::RigContactLaw): mu the static coefficient f0 (the brush law's peak), eps its default.
/// \throws ArgumentError for an f0 out of range
inline RegularizedCoulomb contact_law_from(std::type_identity<RegularizedCoulomb>, const ContactParameters& contact) {
  RegularizedCoulomb law;
  law.friction_coefficient = contact.f0;
  law.validate();
  return law;
}

/// The same law with friction off (the rig's load equilibria): mu = 0.
inline RegularizedCoulomb frictionless(RegularizedCoulomb law) {
  law.friction_coefficient = 0.0;
  return law;
}

} // namespace fetire::contact
