#pragma once
/// \file
/// The brush contact of a tire with a road (33.2.5, docs/theory/contact.md): every bristle's tip (contact/bristle_tip.hpp)
/// is tested against the ground (road/ground.hpp); where it is inside the road the contact
/// law (contact/concepts.hpp) gives the normal and friction forces, which act on the tire at
/// the tip and reach the element's node positions by virtual work (tire/element_loads.hpp).
///
/// **Geometry of one bristle in contact** (road frame; n the road's outward normal at the
/// nearest surface point, P = I - n n^T): compression Delta_n = the tip's penetration,
/// its rate = -n . (p_dot - v_ground); tangential deviation Delta_tau = P (p - anchor), the
/// anchor being where the tip stuck to the road (moving with the ground); sliding velocity
/// v = P (p_dot - v_ground). The force on the tire is f = N n + F.
///
/// **History.** The anchors and friction modes (ContactData::state) change only when a step
/// is accepted (accept_contact_step): within a step the residual sees the anchors of the last
/// accepted step, so every residual is a function of (q, q_dot) alone, as the implicit
/// integrators need. A bristle that touches the road first within a step is anchored where it
/// touched: its tip and penetration at the last accepted step (above the road) and now (in it)
/// give the fraction of the step before the touch, and the tip's tangential motion relative to
/// the road since then is its deviation (docs/theory/contact.md, section 6).
///
/// **Jacobians.** With the road locally flat (road/road.hpp), the derivatives are exact up
/// to the road's curvature: df/dp = -(dN/dDelta_n) n n^T + (dF/dDelta_tau) P - (dF/dDelta_n) n^T,
/// df/dp_dot likewise with the rates, through dp/dx and dp_dot/dx from a Dual<12> pass of
/// the tip kernel, plus the geometric term f . d^2p/dx^2 of the bristle's turning normal.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fetire/contact/bristle_layout.hpp"
#include "fetire/contact/bristle_tip.hpp"
#include "fetire/contact/concepts.hpp"
#include "fetire/core/dual.hpp"
#include "fetire/core/error.hpp"
#include "fetire/description/tire_description.hpp"
#include "fetire/element/element_loads.hpp"
#include "fetire/mesh/tire_mesh.hpp"
#include "fetire/road/ground.hpp"

namespace fetire::contact {

/// What a bristle carries from one accepted step to the next (saved with the state).
struct BristleState {
  bool in_contact = false;
  FrictionMode mode = FrictionMode::sticking;
  Vector3 anchor = Vector3::Zero();  ///< where the tip sticks, road frame, m (in contact)
  /// Out of contact, but near the road: the tip (road frame, m) and its penetration (m, <= 0
  /// above the road) at the last accepted step, where the anchor of a first touch is found.
  bool previous_tip_known = false;
  Vector3 previous_tip = Vector3::Zero();
  double previous_penetration = 0.0;
};

/// One bristle at the last accepted step (outputs, ParaView export).
struct BristleResult {
  bool in_contact = false;
  FrictionMode mode = FrictionMode::sticking;
  Vector3 tip = Vector3::Zero();             ///< undeformed bristle's tip, inertial, m
  Vector3 contact_point = Vector3::Zero();   ///< the road point under the tip, inertial, m
  double normal_force = 0.0;                 ///< N
  Vector3 friction_force = Vector3::Zero();  ///< N, on the tire
  double sliding_speed = 0.0;                ///< |v| while sliding, 0 while sticking, m/s
};

/// The tire's contact outputs at the last accepted step (33.3.11): road frame, SI.
struct ContactTotals {
  double time = std::numeric_limits<double>::quiet_NaN();  ///< s
  Vector3 force = Vector3::Zero();   ///< sum of bristle forces on the tire: (Fx, Fy, Fz), N
  Vector3 moment = Vector3::Zero();  ///< their moment about the wheel centre, N m
  double normal_force = 0.0;         ///< sum of the bristles' normal forces N, N
  double patch_length = 0.0;         ///< L: extent of the contact points along the wheel's heading, m
  double patch_width = 0.0;          ///< extent across the heading, m
  double friction_power = 0.0;       ///< FrPower: sum of -F . v over sliding bristles (>= 0 each), W
  double friction_work = 0.0;        ///< FrWork: FrPower integrated over accepted steps, J
  double max_pressure = 0.0;         ///< Pmax: largest N / (area per bristle), Pa
  double mean_pressure = 0.0;        ///< Pmean: mean of N / (area per bristle) over bristles in contact, Pa
  std::size_t bristles_in_contact = 0;
  std::size_t bristles_sliding = 0;
};

/// The immutable contact model of a tire: bristle layout and law.
template <typename L>
struct ContactModel {
  static_assert(ContactLaw<L>, "ContactModel<L>: L must model fetire::contact::ContactLaw");
  BristleLayout layout;
  L law;
};

/// The contact model of a mesh from its tire description (tread, contact parameters), with
/// the law built by the caller (the brush law takes the file's friction parameters: see
/// brush_stribeck_from()).
template <ContactLaw L>
ContactModel<L> make_contact_model(const mesh::TireMesh& mesh, const TireDescription& description, L law) {
  law.validate();
  return {make_bristle_layout(mesh, description.tread, description.contact), std::move(law)};
}

/// Mutable contact state and the results of the last accepted step.
struct ContactData {
  explicit ContactData(const BristleLayout& layout) : state(layout.size()), results(layout.size()) {}
  std::vector<BristleState> state;
  std::vector<BristleResult> results;
  ContactTotals totals;
};

/// Name of the contact history block in state files (integrate/state_file.hpp).
inline constexpr const char* contact_history_name = "bristle_anchors";

/// The contact history for a state file: per bristle six numbers, then the time of the last
/// accepted step and FrWork. In contact: 1, mode (0 sticking / 1 sliding), anchor x, y, z (m),
/// 0. Out of contact: 0, 0, the tip's position x, y, z at that step (road frame, m) and its
/// penetration there (m, <= 0), or -DBL_MAX in the last slot when the road was not found
/// under the tip.
inline Eigen::VectorXd contact_history(const ContactData& data) {
  const auto n = static_cast<Eigen::Index>(data.state.size());
  Eigen::VectorXd history(6 * n + 2);
  for (Eigen::Index b = 0; b < n; ++b) {
    const BristleState& state = data.state[static_cast<std::size_t>(b)];
    history[6 * b] = state.in_contact ? 1.0 : 0.0;
    history[6 * b + 1] = state.mode == FrictionMode::sliding ? 1.0 : 0.0;
    if (state.in_contact) {
      history.segment<3>(6 * b + 2) = state.anchor;
      history[6 * b + 5] = 0.0;
    } else {
      history.segment<3>(6 * b + 2) = state.previous_tip;
      history[6 * b + 5] = state.previous_tip_known ? state.previous_penetration : -std::numeric_limits<double>::max();
    }
  }
  // A state saved before any accepted step has no time yet: -inf stands for "none" (finite files).
  history[6 * n] = std::isnan(data.totals.time) ? -std::numeric_limits<double>::max() : data.totals.time;
  history[6 * n + 1] = data.totals.friction_work;
  return history;
}

/// Restores the contact history saved by contact_history() (the results and totals other
/// than time and FrWork are those of the next accepted step). A history of five numbers
/// per bristle (files written before the tips out of contact were kept) restores the
/// anchors; bristles that touch first in the next step then start without a deviation.
/// \throws ArgumentError when the block does not belong to this layout
inline void restore_contact_history(ContactData& data, const Eigen::VectorXd& history) {
  const auto n = static_cast<Eigen::Index>(data.state.size());
  require_argument(history.size() == 6 * n + 2 || history.size() == 5 * n + 2,
                   std::string("state block '") + contact_history_name + "' size", history.size(),
                   std::to_string(6 * n + 2) + " (6 per bristle of this tire's layout, plus 2; or " +
                       std::to_string(5 * n + 2) + ", 5 per bristle, from older files)");
  const Eigen::Index per_bristle = history.size() == 6 * n + 2 ? 6 : 5;
  for (Eigen::Index b = 0; b < n; ++b) {
    BristleState& state = data.state[static_cast<std::size_t>(b)];
    const Eigen::Index at = per_bristle * b;
    require_argument(history[at] == 0.0 || history[at] == 1.0, "bristle_anchors: contact flag of bristle " + std::to_string(b),
                     history[at], "0 or 1");
    state = BristleState{};
    state.in_contact = history[at] == 1.0;
    state.mode = history[at + 1] == 1.0 ? FrictionMode::sliding : FrictionMode::sticking;
    if (state.in_contact) {
      state.anchor = history.segment<3>(at + 2);
    } else if (per_bristle == 6 && history[at + 5] != -std::numeric_limits<double>::max()) {
      require_argument(history[at + 5] <= 0.0, "bristle_anchors: penetration of bristle " + std::to_string(b) + " out of contact",
                       history[at + 5], "<= 0 m (above the road), or -DBL_MAX (road not found)");
      state.previous_tip_known = true;
      state.previous_tip = history.segment<3>(at + 2);
      state.previous_penetration = history[at + 5];
    }
  }
  data.results.assign(data.results.size(), BristleResult{});
  data.totals = ContactTotals{};
  const Eigen::Index tail = per_bristle * n;
  data.totals.time = history[tail] == -std::numeric_limits<double>::max() ? std::numeric_limits<double>::quiet_NaN()
                                                                          : history[tail];
  data.totals.friction_work = history[tail + 1];
}

namespace detail {

/// One bristle against the ground: geometry and law response.
struct BristleContact {
  bool touching = false;
  bool surface_found = false;               ///< the road was found under the tip
  double penetration = 0.0;                 ///< the tip's signed penetration (< 0 above), when found, m
  Vector3 road_tip = Vector3::Zero();       ///< the tip in the road frame, m
  Vector3 normal = Vector3::UnitZ();
  Vector3 contact_point = Vector3::Zero();  ///< road frame
  /// d Delta_tau / dp at fixed history (road locally flat): P with an anchor, the first touch's
  /// (C11a) within a step, zero for a first touch without a previous tip.
  Matrix3 deviation_tip = Matrix3::Zero();
  BristleKinematics kinematics;
  BristleResponse response;
};

/// \param within_step true when `time` is after the last accepted step's (a time step, not
///   a static solve at the accepted time): only then is a first touch anchored where it
///   happened during the step
template <ContactLaw L>
BristleContact bristle_contact(const L& law, const Bristle& bristle, const BristleState& state,
                               const road::Ground& ground, double time, bool within_step, const Vector3& tip,
                               const Vector3& tip_velocity) {
  BristleContact contact;
  contact.road_tip = ground.to_road(tip, time);
  const road::SurfacePoint surface = ground.surface->probe(contact.road_tip);
  contact.surface_found = surface.found;
  contact.penetration = surface.penetration;
  if (!surface.found || !(surface.penetration > 0.0)) return contact;
  contact.touching = true;
  contact.normal = surface.normal;
  contact.contact_point = surface.surface_point;
  const Vector3 relative_velocity = tip_velocity - ground.velocity;
  const Matrix3 tangential = Matrix3::Identity() - surface.normal * surface.normal.transpose();
  contact.kinematics.penetration = surface.penetration;
  contact.kinematics.penetration_rate = -surface.normal.dot(relative_velocity);
  if (state.in_contact) {
    contact.kinematics.deviation = tangential * (surface.surface_point - state.anchor);
    contact.deviation_tip = tangential;
  } else if (within_step && state.previous_tip_known) {
    // (C11a) first touch within the step: the penetration, linear in time from g <= 0 at the
    // last accepted step to p > 0 now, was zero at the fraction s = -g / (p - g) of the step;
    // the tip's tangential motion relative to the road since then, (1 - s) w with
    // w = P (tip - previous tip), is the deviation from where it touched.
    const double g = state.previous_penetration, p = surface.penetration;
    const double s = -g / (p - g);
    const Vector3 w = tangential * (contact.road_tip - state.previous_tip);
    contact.kinematics.deviation = (1.0 - s) * w;
    // ds/dp = g / (p - g)^2 and dp/dtip = -n.
    contact.deviation_tip = (1.0 - s) * tangential + (g / ((p - g) * (p - g))) * w * surface.normal.transpose();
  }
  contact.kinematics.sliding_velocity = tangential * relative_velocity;
  contact.response = law.respond(contact.kinematics, bristle.stiffness,
                                 state.in_contact ? state.mode : FrictionMode::sticking);
  return contact;
}

} // namespace detail

/// The road contact of one tire at one time, as element loads for tire/assembly.hpp.
/// Holds references: the model, data and ground must outlive it.
template <typename L>
class RoadContact {
  static_assert(ContactLaw<L>, "RoadContact<L>: L must model fetire::contact::ContactLaw");

public:
  RoadContact(const ContactModel<L>& model, const ContactData& data, const road::Ground& ground)
      : model_(model), data_(data), ground_(ground) {
    require_argument(ground.surface != nullptr, "ground surface", "null", "a road");
    require_argument(data.state.size() == model.layout.size(), "contact data size", data.state.size(),
                     std::to_string(model.layout.size()) + " bristles (data of this contact model)");
    // The longest bristle of each element, once: may_touch runs for every element at every evaluation.
    const BristleLayout& layout = model.layout;
    element_reach_.assign(layout.element_first.empty() ? 0 : layout.element_first.size() - 1, 0.0);
    for (std::size_t e = 0; e < element_reach_.size(); ++e)
      for (std::uint32_t b = layout.element_first[e]; b < layout.element_first[e + 1]; ++b)
        element_reach_[e] = std::max(element_reach_[e], layout.bristles[b].free_length);
  }
  /// The time at which the next evaluations happen (the ground moves), s.
  void set_time(double time) { time_ = time; }
  double time() const { return time_; }

  bool element_load(std::size_t e, const Eigen::Matrix<double, 12, 1>& x, const Eigen::Matrix<double, 12, 1>& x_dot,
                    bool jacobians, element::ElementLoad& load) const {
    const BristleLayout& layout = model_.layout;
    const std::uint32_t first = layout.element_first[e], last = layout.element_first[e + 1];
    if (first == last || !may_touch(element_reach_[e], x)) return false;
    std::array<Vector3, 4> nodes;
    for (int a = 0; a < 4; ++a) nodes[a] = x.segment<3>(3 * a);
    bool loaded = false;
    load.force.setZero();
    if (jacobians) {
      load.force_position.setZero();
      load.force_velocity.setZero();
    }
    using Dual12 = Dual<12>;
    std::array<Vector3T<Dual12>, 4> dual_nodes;  // seeded at the first touching bristle: most loaded elements have none
    bool dual_nodes_seeded = false;
    const bool within_step = time_ > data_.totals.time;  // false before any accepted step (NaN)
    for (std::uint32_t b = first; b < last; ++b) {
      const Bristle& bristle = layout.bristles[b];
      const BristleTip<double> tip = bristle_tip<double>(nodes, bristle.xi, bristle.eta, bristle.free_length);
      const Vector3 tip_velocity = tip.jacobian * x_dot;
      const detail::BristleContact contact =
          detail::bristle_contact(model_.law, bristle, data_.state[b], ground_, time_, within_step, tip.position, tip_velocity);
      if (!contact.touching) continue;
      const BristleResponse& r = contact.response;
      const Vector3 force = r.normal_force * contact.normal + r.friction_force;
      if (r.normal_force <= 0.0) continue;
      loaded = true;
      load.force += tip.jacobian.transpose() * force;
      if (!jacobians) continue;
      // df/dp and df/dp_dot (road locally flat; the history fixed within the step).
      const Vector3& n = contact.normal;
      const Matrix3 tangential = Matrix3::Identity() - n * n.transpose();
      const Matrix3 force_tip = -r.normal_force_penetration * n * n.transpose() +
                                r.friction_deviation * contact.deviation_tip - r.friction_penetration * n.transpose();
      const Matrix3 force_tip_velocity = r.normal_force_rate * (-n * n.transpose()) + r.friction_velocity * tangential -
                                         r.friction_rate * n.transpose();
      // Second derivatives of the tip from the dual pass: d(J)/dx gives dp_dot/dx = dJ/dx x_dot
      // and the geometric stiffness J^T f differentiated at fixed f.
      if (!dual_nodes_seeded) {
        for (int a = 0; a < 4; ++a)
          for (int i = 0; i < 3; ++i) dual_nodes[a][i] = Dual12::variable(nodes[a][i], 3 * a + i);
        dual_nodes_seeded = true;
      }
      const BristleTip<Dual12> dual_tip = bristle_tip<Dual12>(dual_nodes, bristle.xi, bristle.eta, bristle.free_length);
      Eigen::Matrix<double, 3, 12> velocity_position = Eigen::Matrix<double, 3, 12>::Zero();
      Eigen::Matrix<double, 12, 12> geometric = Eigen::Matrix<double, 12, 12>::Zero();
      for (int k = 0; k < 12; ++k)
        for (int i = 0; i < 3; ++i) {
          const Dual12& entry = dual_tip.jacobian(i, k);
          for (int l = 0; l < 12; ++l) {
            velocity_position(i, l) += entry.derivative[l] * x_dot[k];
            geometric(k, l) += force[i] * entry.derivative[l];
          }
        }
      load.force_position += tip.jacobian.transpose() * (force_tip * tip.jacobian + force_tip_velocity * velocity_position) +
                             geometric;
      load.force_velocity += tip.jacobian.transpose() * force_tip_velocity * tip.jacobian;
    }
    return loaded;
  }

  /// True if the box of an element's node positions x (inertial, 12 entries), grown by
  /// `distance` (m) plus 1.5 times its longest bristle, reaches the road: the elements whose
  /// state the contact patch changes (the local correction's region, tire/tire_system.hpp).
  bool near_road(std::size_t e, const Eigen::Matrix<double, 12, 1>& x, double distance) const {
    return may_touch(element_reach_[e] + distance / 1.5, x);
  }

private:
  /// False if the element's bristles cannot reach the road: the box of its nodes grown by
  /// its longest bristle (reach, m) is clear of the road.
  bool may_touch(double reach, const Eigen::Matrix<double, 12, 1>& x) const {
    Vector3 lower = x.segment<3>(0), upper = x.segment<3>(0);
    for (int a = 1; a < 4; ++a) {
      lower = lower.cwiseMin(Vector3(x.segment<3>(3 * a)));
      upper = upper.cwiseMax(Vector3(x.segment<3>(3 * a)));
    }
    const Vector3 margin = Vector3::Constant(1.5 * reach);
    return ground_.surface->may_touch(ground_.to_road(lower - margin, time_), ground_.to_road(upper + margin, time_));
  }

  const ContactModel<L>& model_;
  const ContactData& data_;
  const road::Ground& ground_;
  std::vector<double> element_reach_;  ///< longest bristle per element, m
  double time_ = 0.0;
};

/// Accepts a step: updates every bristle's anchor and mode from the state at `time`, and
/// the results and totals (33.3.11), FrWork integrated since the previous accepted step.
/// \param node_positions, node_velocities every mesh node's position and velocity at `time`
/// \param wheel_centre position of the wheel centre (moments), inertial, m
/// \param heading unit forward direction of the wheel in the road plane (patch length)
template <ContactLaw L>
void accept_contact_step(const ContactModel<L>& model, ContactData& data, const mesh::TireMesh& mesh,
                         const road::Ground& ground, double time, const std::vector<Vector3>& node_positions,
                         const std::vector<Vector3>& node_velocities, const Vector3& wheel_centre,
                         const Vector3& heading) {
  const BristleLayout& layout = model.layout;
  ContactTotals totals;
  totals.time = time;
  totals.friction_work = data.totals.friction_work;
  // A first step, or a restart at an earlier time, adds no friction work.
  const double elapsed =
      std::isnan(data.totals.time) || time < data.totals.time ? 0.0 : time - data.totals.time;
  const bool within_step = time > data.totals.time;  // as RoadContact::element_load's residuals
  const Vector3 across = Vector3::UnitZ().cross(heading);
  double ahead = -1e300, behind = 1e300, left = -1e300, right = 1e300, pressure_sum = 0.0;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const std::uint32_t first = layout.element_first[e], last = layout.element_first[e + 1];
    if (first == last) continue;
    std::array<Vector3, 4> nodes;
    Eigen::Matrix<double, 12, 1> velocities;
    for (int a = 0; a < 4; ++a) {
      nodes[a] = node_positions[mesh.elements[e][a]];
      velocities.segment<3>(3 * a) = node_velocities[mesh.elements[e][a]];
    }
    for (std::uint32_t b = first; b < last; ++b) {
      const Bristle& bristle = layout.bristles[b];
      const BristleTip<double> tip = bristle_tip<double>(nodes, bristle.xi, bristle.eta, bristle.free_length);
      const Vector3 tip_velocity = tip.jacobian * velocities;
      BristleState& state = data.state[b];
      const detail::BristleContact contact =
          detail::bristle_contact(model.law, bristle, state, ground, time, within_step, tip.position, tip_velocity);
      BristleResult& result = data.results[b];
      result = BristleResult{};
      result.tip = tip.position;
      if (!contact.touching || contact.response.normal_force <= 0.0) {
        // Out of contact: the anchor is forgotten; the tip is kept for a first touch in the
        // next step (one leaving the road counts as touching at the next step's start).
        state = BristleState{};
        state.previous_tip_known = contact.surface_found;
        state.previous_tip = contact.road_tip;
        state.previous_penetration = std::min(contact.penetration, 0.0);
        continue;
      }
      const BristleResponse& r = contact.response;
      result.in_contact = true;
      result.mode = r.mode;
      result.contact_point = ground.to_inertial(contact.contact_point, time);
      result.normal_force = r.normal_force;
      result.friction_force = r.friction_force;
      result.sliding_speed = r.mode == FrictionMode::sliding ? contact.kinematics.sliding_velocity.norm() : 0.0;
      // (33.6) the anchor keeps the deviation the law leaves after the step.
      const Vector3 deviation = model.law.deviation_after_step(contact.kinematics, bristle.stiffness, r);
      state = BristleState{};
      state.in_contact = true;
      state.mode = r.mode;
      state.anchor = contact.contact_point - deviation;

      const Vector3 force = r.normal_force * contact.normal + r.friction_force;
      totals.force += force;
      totals.moment += (tip.position - wheel_centre).cross(force);  // applied at the tip, as in the equations
      totals.normal_force += r.normal_force;
      ++totals.bristles_in_contact;
      if (r.mode == FrictionMode::sliding && r.friction_force.squaredNorm() > 0.0) {
        ++totals.bristles_sliding;
        // Power dissipated: -F . v (a sliding bristle whose root turns back gives energy back, not counted).
        totals.friction_power += std::max(0.0, -r.friction_force.dot(contact.kinematics.sliding_velocity));
      }
      const double pressure = r.normal_force / layout.area_per_bristle[e];
      totals.max_pressure = std::max(totals.max_pressure, pressure);
      pressure_sum += pressure;
      const double along = result.contact_point.dot(heading), lateral = result.contact_point.dot(across);
      ahead = std::max(ahead, along);
      behind = std::min(behind, along);
      left = std::max(left, lateral);
      right = std::min(right, lateral);
    }
  }
  if (totals.bristles_in_contact > 0) {
    totals.patch_length = ahead - behind;
    totals.patch_width = left - right;
    totals.mean_pressure = pressure_sum / static_cast<double>(totals.bristles_in_contact);
  }
  totals.friction_work += elapsed * totals.friction_power;
  data.totals = totals;
}

} // namespace fetire::contact

/// The contact's templates for law L, compiled once for fetire's own programs (instances/;
/// see FETIRE_ELEMENT_INSTANCES in element/floating_frame.hpp).
#define FETIRE_CONTACT_INSTANCES(kind, L)                                                                       \
  kind template fetire::contact::ContactModel<L> fetire::contact::make_contact_model<L>(                         \
      const fetire::mesh::TireMesh&, const fetire::TireDescription&, L);                                        \
  kind template void fetire::contact::accept_contact_step<L>(                                                   \
      const fetire::contact::ContactModel<L>&, fetire::contact::ContactData&, const fetire::mesh::TireMesh&,     \
      const fetire::road::Ground&, double, const std::vector<fetire::Vector3>&, const std::vector<fetire::Vector3>&, \
      const fetire::Vector3&, const fetire::Vector3&);

#ifdef FETIRE_EXTERN_TEMPLATES
#include "fetire/contact/brush_stribeck.hpp"
#include "fetire/contact/regularized_coulomb.hpp"
FETIRE_CONTACT_INSTANCES(extern, fetire::contact::BrushStribeck)
FETIRE_CONTACT_INSTANCES(extern, fetire::contact::RegularizedCoulomb)
#endif
