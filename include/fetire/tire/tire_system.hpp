#pragma once
/// \file
/// The tire as a SecondOrderSystem for the time integrators (integrate/second_order_system.hpp):
/// the whole wheel (free rim, all coordinates), the tire on a rim held at a fixed pose (the
/// free nodes' coordinates only; the manual's "frequency computation" hub), or anything
/// between: a RimSupport (tire/rim_support.hpp) holds any of the rim's six coordinates at
/// given values and applies a constant generalised force on the others (a vertical load on a
/// hub that may only move up and down). With a contact model and a ground the bristles'
/// forces join the equations (contact/road_contact.hpp) and their anchors advance on every
/// accepted step (contact/contact_acceptance.hpp; the step loop allocates nothing there).

#include <array>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "fetire/contact/contact_acceptance.hpp"
#include "fetire/contact/no_contact.hpp"
#include "fetire/contact/road_contact.hpp"
#include "fetire/core/rotation.hpp"
#include "fetire/integrate/second_order_system.hpp"
#include "fetire/tire/assembly.hpp"
#include "fetire/tire/rim_support.hpp"
#include "fetire/tire/tire_model.hpp"

namespace fetire::tire {

/// Adapter of a tire model and its data (and, for Law != contact::NoContact, its road contact)
/// to integrate::SecondOrderSystem.
template <element::ElementFormulation E, typename Law = contact::NoContact>
class TireSystem {
  static constexpr bool with_contact = !std::is_same_v<Law, contact::NoContact>;

public:
  /// The whole wheel: every coordinate, rim free.
  TireSystem(const TireModel<E>& model, TireData<E>& data)
    requires(!with_contact)
      : TireSystem(model, data, RimSupport::free()) {}

  /// The tire on a rim held at `rim_pose` (r_w m, pi_w rad) at rest: the free coordinates.
  TireSystem(const TireModel<E>& model, TireData<E>& data, const Eigen::Matrix<double, 6, 1>& rim_pose)
    requires(!with_contact)
      : TireSystem(model, data, RimSupport::held_at(rim_pose)) {}

  /// The tire with its rim supported as `support` says, no road.
  TireSystem(const TireModel<E>& model, TireData<E>& data, const RimSupport& support)
    requires(!with_contact)
      : model_(model), data_(data), support_(support) {
    build_selection();
  }

  /// The tire with its rim supported as `support` says, on the ground.
  TireSystem(const TireModel<E>& model, TireData<E>& data, const RimSupport& support,
             const contact::ContactModel<Law>& contact_model, contact::ContactData& contact_data,
             const road::Ground& ground)
    requires(with_contact)
      : model_(model), data_(data), support_(support), contact_model_(&contact_model), contact_data_(&contact_data),
        ground_(&ground), road_contact_(std::in_place, contact_model, contact_data, ground),
        acceptance_(std::in_place, model.mesh.node_count()),
        accepted_q_(VectorX::Zero(static_cast<Eigen::Index>(model.coordinate_count()))),
        accepted_q_dot_(accepted_q_) {
    build_selection();
  }

  Eigen::Index size() const { return static_cast<Eigen::Index>(selected_.size()); }
  bool rim_held() const { return selected_.size() == model_.free_coordinate_count(); }

  void evaluate(double t, const VectorX& q, const VectorX& q_dot, const VectorX& q_ddot, bool jacobians) {
    evaluate_as(t, q, q_dot, q_ddot, jacobians ? Evaluate::residual_and_jacobians : Evaluate::residual);
  }
  /// F and M only (no element tangents), for integrators that need M at every right-hand side.
  void evaluate_with_mass(double t, const VectorX& q, const VectorX& q_dot, const VectorX& q_ddot) {
    evaluate_as(t, q, q_dot, q_ddot, Evaluate::residual_and_mass);
  }
  /// The change of M, dF/dq_dot and dF/dq since the last evaluate with Jacobians on the
  /// elements near the road (within `local_region_distance` plus their bristles' reach), into
  /// local_mass_change(), local_jacobian_qdot_change() and local_jacobian_q_change() (the
  /// pattern of jacobian_q(), zero elsewhere): where the Newton matrix of the rolling tire
  /// changes from step to step (tire/assembly.hpp, evaluate_local_jacobian_change), for the
  /// integrators' local correction of a kept matrix (integrate/second_order_system.hpp,
  /// LocalJacobianSystem).
  void evaluate_local_change(double t, const VectorX& q, const VectorX& q_dot, const VectorX& q_ddot)
    requires(with_contact)
  {
    set_state(t, q, q_dot, q_ddot);
    road_contact_->set_time(t);
    const auto& contact = *road_contact_;
    const double distance = local_region_distance;
    evaluate_local_jacobian_change(model_, data_, full_q_, full_q_dot_, full_q_ddot_, contact,
                                   [&contact, distance](std::size_t e, const Eigen::Matrix<double, 12, 1>& x) {
                                     return contact.near_road(e, x, distance);
                                   });
    if (whole_) return;
    if (local_mass_change_.nonZeros() != jacobian_q_.nonZeros()) {
      local_mass_change_ = jacobian_q_;
      local_jacobian_qdot_change_ = jacobian_q_;
      local_jacobian_q_change_ = jacobian_q_;
    }
    copy_values(data_.local_mass_change, local_mass_change_);
    copy_values(data_.local_damping_change, local_jacobian_qdot_change_);
    copy_values(data_.local_stiffness_change, local_jacobian_q_change_);
  }
  const SparseMatrix& local_mass_change() const
    requires(with_contact)
  {
    return whole_ ? data_.local_mass_change : local_mass_change_;
  }
  const SparseMatrix& local_jacobian_qdot_change() const
    requires(with_contact)
  {
    return whole_ ? data_.local_damping_change : local_jacobian_qdot_change_;
  }
  const SparseMatrix& local_jacobian_q_change() const
    requires(with_contact)
  {
    return whole_ ? data_.local_stiffness_change : local_jacobian_q_change_;
  }
  /// The local region of evaluate_local_change: elements whose node box comes within this
  /// distance (plus 1.5 times their longest bristle) of the road, m.
  double local_region_distance = 0.03;
  /// The wheel's rotational symmetry (integrate::SymmetricSystem): turned by one section angle
  /// 2 pi / n_alpha about its axis, with every node's six coordinates moved to the next section
  /// and their components rotated, the tire is the same (its elements are the same ring by
  /// ring). The phase is the spin angle pi_y over the section angle (at time t for a held spin);
  /// NaN when symmetry_enabled is false. A road that is not flat, a tread pattern whose period
  /// is not a whole number of sections, and the change of the state since a matrix was made
  /// break the symmetry: the Newton matrices it carries over are then approximations.
  double symmetry_phase(double t, const VectorX& q) const {
    if (!symmetry_enabled) return std::numeric_limits<double>::quiet_NaN();
    double angle = support_.pose[4];
    if (!support_.held[4]) {
      const int spin = model_.rim_first() + 4;
      for (std::size_t k = selected_.size(); k-- > 0;)  // the rim's coordinates come last
        if (selected_[k] == spin) {
          angle = q[static_cast<Eigen::Index>(k)];
          break;
        }
    } else if (support_.motion[4]) {
      angle = support_.motion[4](t).value;
    }
    return angle / model_.mesh.section_angle_step();
  }
  /// A residual of the state turned by k section angles (phase p + k) carried back to the
  /// state q_reference (phase p), out = Psi_k^-1 in, and a correction of q_reference carried to
  /// the turned state, out = DPhi_k in; with them the Newton matrix made at q_reference serves the
  /// turned state: S' = Psi_k S DPhi_k^-1, S'^-1 r = DPhi_k S^-1 Psi_k^-1 r. Turning moves section
  /// s + k of q_reference to section s and rotates its node components back by k section angles,
  /// R = R_y(k alpha): u' = R^T u, and the nodes' rotations relative to the rim A(pi') = R^T A(pi) R,
  /// so that angle increments map as G(pi')^-1 R^T G(pi) and their generalised torques as
  /// G(pi')^T R^T G(pi)^-T (G = angular_velocity_matrix_fixed). The rim's coordinates are unchanged.
  void symmetry_map_residual(int k, const VectorX& q_reference, const VectorX& in, VectorX& out) const {
    map_turned(k, q_reference, in, out, true);
  }
  /// See symmetry_map_residual.
  void symmetry_map_correction(int k, const VectorX& q_reference, const VectorX& in, VectorX& out) const {
    map_turned(k, q_reference, in, out, false);
  }
  /// Offer the rotational symmetry to the integrator (symmetry_phase returns NaN when false).
  bool symmetry_enabled = true;
  const VectorX& residual() const { return residual_; }
  const SparseMatrix& jacobian_q() const { return whole_ ? data_.jacobian_q : jacobian_q_; }
  const SparseMatrix& jacobian_qdot() const { return whole_ ? data_.jacobian_qdot : jacobian_qdot_; }
  const SparseMatrix& mass() const { return whole_ ? data_.mass : mass_; }

  /// Advances the bristles' anchors and the contact outputs to the accepted state.
  void accept_step(double t, const VectorX& q, const VectorX& q_dot) {
    update_held(t);
    if constexpr (with_contact) {
      // The wheel's coordinates and rates into workspaces of their size (no allocation).
      to_wheel(q, full_q_, accepted_q_);
      to_wheel(q_dot, full_q_dot_, accepted_q_dot_);
      const auto& mesh = model_.mesh;
      contact::ContactAcceptance& acceptance = *acceptance_;
      const Vector12 zero = Vector12::Zero();
      parallel_for(mesh.node_count(), data_.threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t node = begin; node < end; ++node) {
          const NodeMotionT<double> motion =
              node_motion_value(mesh.node_positions[node], node_inputs(model_, node, accepted_q_),
                                node_inputs(model_, node, accepted_q_dot_), zero);
          acceptance.node_positions[node] = motion.position.template head<3>();
          acceptance.node_velocities[node] = motion.velocity.template head<3>();
        }
      });
      const int rim = model_.rim_first();
      acceptance.accept(*contact_model_, *contact_data_, mesh, *ground_, t, Vector3(accepted_q_.segment<3>(rim)),
                        rotation_312(Vector3(accepted_q_.segment<3>(rim + 3))));
    } else {
      (void)t, (void)q, (void)q_dot;
    }
  }
  /// Angles: the last three of each node's six (Delta pi) and of the rim's (pi_w).
  bool coordinate_is_angle(Eigen::Index k) const { return selected_[static_cast<std::size_t>(k)] % 6 >= 3; }

  /// All coordinates of the wheel for the system's coordinates q (the held ones filled in).
  VectorX wheel_coordinates(const VectorX& q) const {
    VectorX full;
    to_wheel(q, full_q_, full);
    return full;
  }
  /// All rates of the wheel (held coordinates: their prescribed rates at the last evaluation
  /// or accepted step; zero at rest).
  VectorX wheel_rates(const VectorX& q_dot) const {
    VectorX full;
    to_wheel(q_dot, full_q_dot_, full);
    return full;
  }
  /// The system's coordinates from all of the wheel's.
  VectorX system_coordinates(const VectorX& wheel_q) const {
    VectorX q(size());
    for (std::size_t k = 0; k < selected_.size(); ++k) q[static_cast<Eigen::Index>(k)] = wheel_q[selected_[k]];
    return q;
  }
  /// The ground the tire stands on (null without contact).
  const road::Ground* ground() const { return ground_; }
  /// The wheel coordinate of each system coordinate.
  const std::vector<int>& selected_coordinates() const { return selected_; }

private:
  /// `wheel` (the held values) with the system's values `system` at their wheel coordinates,
  /// into `out` (no allocation once `out` has the wheel's size).
  void to_wheel(const VectorX& system, const VectorX& wheel, VectorX& out) const {
    out = wheel;
    for (std::size_t k = 0; k < selected_.size(); ++k) out[selected_[k]] = system[static_cast<Eigen::Index>(k)];
  }

  void build_selection() {
    const int n = static_cast<int>(model_.coordinate_count()), rim = model_.rim_first();
    for (int k = 0; k < rim; ++k) selected_.push_back(k);
    for (int k = 0; k < 6; ++k)
      if (!support_.held[static_cast<std::size_t>(k)]) selected_.push_back(rim + k);
    whole_ = static_cast<int>(selected_.size()) == n;
    full_q_ = undeformed_coordinates(model_);
    for (int k = 0; k < 6; ++k)
      if (support_.held[static_cast<std::size_t>(k)]) full_q_[rim + k] = support_.pose[k];
    full_q_dot_ = VectorX::Zero(n);
    full_q_ddot_ = VectorX::Zero(n);
    for (std::size_t k = 0; k < 6; ++k)
      require_argument(support_.held[k] || !support_.motion[k], "RimSupport.motion[" + std::to_string(k) + "]",
                       "set", "empty for a free coordinate (a prescribed motion needs held[k])");
    update_held(0.0);
    if (whole_) {
      find_joint_diagonal(model_.pattern, [](int wheel) { return wheel; });
      return;
    }
    // The system's pattern: the wheel's rows and columns that are selected; each value taken
    // from its place in the wheel's matrices (the pattern is fixed, so this is done once).
    std::vector<int> position(static_cast<std::size_t>(n), -1);
    for (std::size_t k = 0; k < selected_.size(); ++k) position[static_cast<std::size_t>(selected_[k])] = static_cast<int>(k);
    const SparseMatrix& pattern = model_.pattern;
    std::vector<Eigen::Triplet<double, int>> triplets;
    for (int column = 0; column < n; ++column) {
      if (position[static_cast<std::size_t>(column)] < 0) continue;
      for (int at = pattern.outerIndexPtr()[column]; at < pattern.outerIndexPtr()[column + 1]; ++at) {
        const int row = pattern.innerIndexPtr()[at];
        if (position[static_cast<std::size_t>(row)] >= 0)
          triplets.emplace_back(position[static_cast<std::size_t>(row)], position[static_cast<std::size_t>(column)], 0.0);
      }
    }
    const int m = static_cast<int>(selected_.size());
    jacobian_q_.resize(m, m);
    jacobian_q_.setFromTriplets(triplets.begin(), triplets.end());
    jacobian_q_.makeCompressed();
    value_source_.resize(static_cast<std::size_t>(jacobian_q_.nonZeros()));
    for (int column = 0; column < m; ++column)
      for (int at = jacobian_q_.outerIndexPtr()[column]; at < jacobian_q_.outerIndexPtr()[column + 1]; ++at)
        value_source_[static_cast<std::size_t>(at)] =
            detail::entry_index(pattern, selected_[static_cast<std::size_t>(jacobian_q_.innerIndexPtr()[at])],
                                selected_[static_cast<std::size_t>(column)]);
    jacobian_qdot_ = jacobian_q_;
    mass_ = jacobian_q_;
    find_joint_diagonal(jacobian_q_, [&position](int wheel) { return position[static_cast<std::size_t>(wheel)]; });
  }

  /// Value index, in the system's matrix pattern, of the diagonal entry of each free rim
  /// coordinate whose joint has a spring or a damper.
  template <typename SystemIndex>
  void find_joint_diagonal(const SparseMatrix& pattern, SystemIndex system_index) {
    const int rim = model_.rim_first();
    for (std::size_t k = 0; k < 6; ++k) {
      const auto e = static_cast<Eigen::Index>(k);
      if (support_.held[k] || (support_.stiffness[e] == 0.0 && support_.damping[e] == 0.0)) continue;
      require_argument(std::isfinite(support_.stiffness[e]) && std::isfinite(support_.damping[e]),
                       "RimSupport stiffness/damping[" + std::to_string(k) + "]", support_.stiffness[e], "finite");
      const int column = system_index(rim + static_cast<int>(k));
      joint_diagonal_.emplace_back(k, static_cast<int>(detail::entry_index(pattern, column, column)));
    }
  }

  /// symmetry_map_residual (residual = true) and symmetry_map_correction.
  void map_turned(int k, const VectorX& q_reference, const VectorX& in, VectorX& out, bool residual) const {
    const auto& mesh = model_.mesh;
    const auto sections = static_cast<long>(mesh.section_count);
    const auto shift = static_cast<std::size_t>(((k % sections) + sections) % sections);
    const Matrix3 turn = mesh.section_rotation(shift);  // R: section s to section s + k
    out.resize(in.size());
    const int rim = model_.rim_first();
    out.tail(in.size() - rim) = in.tail(in.size() - rim);
    for (std::size_t section = 0; section < mesh.section_count; ++section)
      for (std::size_t point = 1; point < mesh.segment_count; ++point) {
        const std::ptrdiff_t turned = mesh.node_first_coordinate[mesh.node_index(section, point)];
        const std::ptrdiff_t source = mesh.node_first_coordinate[mesh.node_index(section + shift, point)];
        // G and A of the source's angles (one sine and cosine each), and G of the turned ones from
        // the turned rotation's entries (cos pi_x = |(a01, a11)|, column 1 = (-sz cx, cz cx, sx)).
        const Vector3 angles(q_reference.segment<3>(source + 3));
        const Matrix3 rotation = rotation_312(angles);
        const Matrix3 rate = angular_velocity_matrix_fixed_of_rotation(rotation);
        const Matrix3 turned_rate = angular_velocity_matrix_fixed_of_rotation(Matrix3(turn.transpose() * rotation * turn));
        if (residual) {  // forces f = R f', torques G^T R G'^-T tau'
          out.segment<3>(source) = turn * in.segment<3>(turned);
          out.segment<3>(source + 3) =
              rate.transpose() * (turn * turned_rate.transpose().partialPivLu().solve(Vector3(in.segment<3>(turned + 3))));
        } else {  // u' = R^T u, pi' increments G'^-1 R^T G
          out.segment<3>(turned) = turn.transpose() * in.segment<3>(source);
          out.segment<3>(turned + 3) =
              turned_rate.partialPivLu().solve(Vector3(turn.transpose() * (rate * in.segment<3>(source + 3))));
        }
      }
  }

  /// The held rim coordinates that move, at time t.
  void update_held(double t) {
    const int rim = model_.rim_first();
    for (std::size_t k = 0; k < 6; ++k) {
      if (!support_.held[k] || !support_.motion[k]) continue;
      const PrescribedValue m = support_.motion[k](t);
      full_q_[rim + static_cast<int>(k)] = m.value;
      full_q_dot_[rim + static_cast<int>(k)] = m.rate;
      full_q_ddot_[rim + static_cast<int>(k)] = m.acceleration;
    }
  }

  /// The hub joint's generalised force on free rim coordinate k (see RimSupport).
  double joint_force(std::size_t k, double t, double q, double q_dot) const {
    double force = support_.applied[static_cast<Eigen::Index>(k)];
    if (support_.load[k]) force += support_.load[k](t).value;
    const double stiffness = support_.stiffness[static_cast<Eigen::Index>(k)];
    const double damping = support_.damping[static_cast<Eigen::Index>(k)];
    if (stiffness != 0.0 || damping != 0.0) {
      const PrescribedValue target =
          support_.target[k] ? support_.target[k](t) : PrescribedValue{support_.pose[static_cast<Eigen::Index>(k)]};
      force -= stiffness * (q - target.value) + damping * (q_dot - target.rate);
    }
    return force;
  }

  /// The wheel's state at t from the system's (the held coordinates filled in).
  void set_state(double t, const VectorX& q, const VectorX& q_dot, const VectorX& q_ddot) {
    update_held(t);
    for (std::size_t k = 0; k < selected_.size(); ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      full_q_[selected_[k]] = q[i];
      full_q_dot_[selected_[k]] = q_dot[i];
      full_q_ddot_[selected_[k]] = q_ddot[i];
    }
  }

  void evaluate_as(double t, const VectorX& q, const VectorX& q_dot, const VectorX& q_ddot, Evaluate what) {
    set_state(t, q, q_dot, q_ddot);
    if constexpr (with_contact) {
      road_contact_->set_time(t);
      evaluate_tire(model_, data_, full_q_, full_q_dot_, full_q_ddot_, what, *road_contact_);
    } else {
      (void)t;
      evaluate_tire(model_, data_, full_q_, full_q_dot_, full_q_ddot_, what);
    }
    const int rim = model_.rim_first();
    residual_.resize(size());
    for (std::size_t k = 0; k < selected_.size(); ++k) {
      const int i = selected_[k];
      residual_[static_cast<Eigen::Index>(k)] =
          data_.residual[i] -
          (i >= rim ? joint_force(static_cast<std::size_t>(i - rim), t, full_q_[i], full_q_dot_[i]) : 0.0);
    }
    if (what == Evaluate::residual_and_jacobians) {
      // The joint's springs and dampers on the diagonal: dF/dq += k, dF/dq_dot += d (F = internal - Q).
      SparseMatrix& stiffness = whole_ ? data_.jacobian_q : jacobian_q_;
      SparseMatrix& damping = whole_ ? data_.jacobian_qdot : jacobian_qdot_;
      if (!whole_) {
        copy_values(data_.jacobian_q, jacobian_q_);
        copy_values(data_.jacobian_qdot, jacobian_qdot_);
      }
      for (const auto& [k, at] : joint_diagonal_) {
        stiffness.valuePtr()[at] += support_.stiffness[static_cast<Eigen::Index>(k)];
        damping.valuePtr()[at] += support_.damping[static_cast<Eigen::Index>(k)];
      }
    }
    if (whole_ || what == Evaluate::residual) return;
    copy_values(data_.mass, mass_);
  }

  /// The system's entries of a wheel matrix (same pattern as the wheel's, fixed).
  void copy_values(const SparseMatrix& from, SparseMatrix& to) const {
    for (std::size_t at = 0; at < value_source_.size(); ++at) to.valuePtr()[at] = from.valuePtr()[value_source_[at]];
  }

  const TireModel<E>& model_;
  TireData<E>& data_;
  RimSupport support_;
  const contact::ContactModel<Law>* contact_model_ = nullptr;
  contact::ContactData* contact_data_ = nullptr;
  const road::Ground* ground_ = nullptr;
  std::optional<std::conditional_t<with_contact, contact::RoadContact<Law>, int>> road_contact_;
  std::optional<contact::ContactAcceptance> acceptance_;  ///< with contact: the accepted nodes' workspaces
  VectorX accepted_q_, accepted_q_dot_;                   ///< with contact: the accepted wheel state
  std::vector<int> selected_;      ///< wheel coordinate of each system coordinate
  bool whole_ = false;             ///< every wheel coordinate is a system coordinate
  std::vector<int> value_source_;  ///< value index in the wheel's pattern of each system entry
  std::vector<std::pair<std::size_t, int>> joint_diagonal_;  ///< (rim coordinate, value index) of joint springs
  VectorX full_q_, full_q_dot_, full_q_ddot_, residual_;
  SparseMatrix jacobian_q_, jacobian_qdot_, mass_;
  SparseMatrix local_mass_change_, local_jacobian_qdot_change_, local_jacobian_q_change_;  ///< evaluate_local_change
};

} // namespace fetire::tire

#ifdef FETIRE_EXTERN_TEMPLATES
// Generalized-alpha on the tire on the road, compiled once (instances/tire_integrator.cpp):
// the bounce test, the tire's road tests and the rolling benchmark integrate this system.
#include "fetire/contact/brush_stribeck.hpp"
#include "fetire/element/craig_bampton.hpp"
#include "fetire/integrate/generalized_alpha.hpp"
FETIRE_GENERALIZED_ALPHA_INSTANCES(extern, fetire::tire::TireSystem<fetire::element::CraigBamptonTrapezoid,
                                                                    fetire::contact::BrushStribeck>)
#endif
