#pragma once
/// \file
/// A tire mounted on the virtual test rig (33.3.1) over a flat road: the wheel model, its
/// element data and inflated equilibrium, the bristle contact model, and the same contact
/// with friction off (the manual computes load equilibria without friction, 33.3.13.4.1).
/// Gravity is off by default, as the manual recommends for tests under a given load
/// (33.3.14.1, note): the road's total normal force then equals the hub load. The switch
/// (the manual's eg) turns it on: the road then carries the load and the wheel's weight. The rim centre's rest pose is
/// the origin with zero angles; the road lies 1 mm into the unloaded tread, so that a load
/// equilibrium starts from a touching tire.

#include <cstddef>
#include <memory>
#include <optional>
#include <type_traits>

#include "fetire/contact/brush_stribeck.hpp"
#include "fetire/contact/road_contact.hpp"
#include "fetire/core/error.hpp"
#include "fetire/description/tire_description.hpp"
#include "fetire/element/craig_bampton.hpp"
#include "fetire/rig/hub_coupling.hpp"
#include "fetire/road/flat_road.hpp"
#include "fetire/road/ground.hpp"
#include "fetire/tire/inflation.hpp"
#include "fetire/tire/tire_model.hpp"
#include "fetire/tire/tire_system.hpp"

namespace fetire::rig {

/// How the rig builds its tire.
struct RigTireOptions {
  std::size_t segments = 0;  ///< n_s, elements across the profile; 0 keeps the tire file's
  std::size_t sections = 0;  ///< n_alpha, elements around; 0 keeps the tire file's
  unsigned threads = 0;      ///< element evaluation threads; 0: hardware concurrency
  bool gravity = false;      ///< the manual's eg: gravity (9.81 m/s^2 along -Z) on the wheel
  /// The "Hub coupling" bushing between hub and rim (33.3.1.3); none (the default): the rim
  /// is the hub. Every test then runs on rig::RigSystem's coupled form.
  std::optional<HubCoupling> hub_coupling;
};

/// The rim's coordinates (x, y, z, pi_x, pi_y, pi_z): m and rad (33.2.2).
using RimPose = Eigen::Matrix<double, 6, 1>;

/// A contact law the rig can build from a tire file: a contact::ContactLaw with two free
/// functions beside it, found by argument-dependent lookup: `contact_law_from(
/// std::type_identity<L>, const ContactParameters&)` (the law of the file's "contact" block)
/// and `frictionless(L)` (the same law with friction off, for the load equilibria).
/// contact::BrushStribeck and contact::RegularizedCoulomb have them.
template <typename L>
concept RigContactLaw = contact::ContactLaw<L> && requires(const L& law, const ContactParameters& parameters) {
  { contact_law_from(std::type_identity<L>{}, parameters) } -> std::same_as<L>;
  { frictionless(law) } -> std::same_as<L>;
};

/// A tire on the rig, for element policy E and contact law LawT. Not copyable: the systems
/// built on it hold references to its parts.
template <element::ElementFormulation E = element::CraigBamptonTrapezoid, RigContactLaw LawT = contact::BrushStribeck>
class RigTire {
public:
  using Law = LawT;
  /// The direct form of the rig system (the rim is the hub); the rig tests use RigSystem<E, Law>.
  using System = tire::TireSystem<E, Law>;

  /// Builds and inflates the tire of `description` (mesh sizes from `options` if set).
  /// \throws ArgumentError for bad options; the tire model's and the inflation's errors
  explicit RigTire(TireDescription description, const RigTireOptions& options = {})
      : description_(with_mesh(std::move(description), options)),
        model_(tire::make_tire_model<E>(description_, with_gravity(options.gravity))), data_(model_, options.threads),
        inflated_(tire::inflated_equilibrium(model_, data_)),
        contact_(contact::make_contact_model(model_.mesh, description_,
                                             contact_law_from(std::type_identity<Law>{}, description_.contact))),
        frictionless_(without_friction(contact_)),
        ground_(road::fixed_ground(std::make_shared<road::FlatRoad>(road_height()))),
        hub_coupling_(options.hub_coupling) {
    if (hub_coupling_) hub_coupling_->validate();
  }
  RigTire(const RigTire&) = delete;
  RigTire& operator=(const RigTire&) = delete;

  const TireDescription& description() const { return description_; }
  const tire::TireModel<E>& model() const { return model_; }
  tire::TireData<E>& data() { return data_; }
  /// All wheel coordinates of the inflated tire on the rim at rest pose, before any load.
  const tire::InflationResult& inflated() const { return inflated_; }
  /// The bristle contact with the tire file's friction, or (false) with friction off.
  const contact::ContactModel<Law>& contact_model(bool friction = true) const { return friction ? contact_ : frictionless_; }
  /// The bushing between hub and rim, if the rig has one.
  const std::optional<HubCoupling>& hub_coupling() const { return hub_coupling_; }
  /// The fixed flat road (the ground at rest).
  const road::Ground& ground() const { return ground_; }
  /// Starts every element's frame solve (33.2) from its reference placement again. The frames
  /// are warm-started from the last evaluation; a test that starts from a state far from it
  /// (the loaded state at rest, after a rolling test turned the wheel by radians) would leave
  /// the frame Newton too far away to converge. Every rig test calls it first.
  void reset_element_frames() {
    for (std::size_t e = 0; e < data_.elements.size(); ++e) data_.elements[e] = typename E::Data(model_.elements[e]);
  }
  /// Half the tread's overall diameter, m.
  double overall_radius() const { return 0.5 * description_.tread.overall_diameter; }
  /// Height of the road surface, m (the rim centre at rest is at 0).
  double road_height() const { return -overall_radius() + 1e-3; }
  /// The tire's weight: its shell mass times 9.81 m/s^2, N (the manual's minimum load, 33.3.14.1).
  double tire_weight() const { return model_.shell_mass * 9.81; }

private:
  static TireDescription with_mesh(TireDescription description, const RigTireOptions& options) {
    if (options.segments > 0) description.mesh.segments = options.segments;
    if (options.sections > 0) description.mesh.sections = options.sections;
    return description;
  }
  static tire::TireOptions with_gravity(bool on) {
    tire::TireOptions options;  // its default gravity: 9.81 m/s^2 along -Z
    if (!on) options.gravity.setZero();
    return options;
  }
  static contact::ContactModel<Law> without_friction(const contact::ContactModel<Law>& with) {
    contact::ContactModel<Law> model = with;
    model.law = frictionless(model.law);
    return model;
  }

  TireDescription description_;
  tire::TireModel<E> model_;
  tire::TireData<E> data_;
  tire::InflationResult inflated_;
  contact::ContactModel<Law> contact_;
  contact::ContactModel<Law> frictionless_;
  road::Ground ground_;
  std::optional<HubCoupling> hub_coupling_;
};

} // namespace fetire::rig
