#pragma once
/// \file
/// The system that every rig test solves or integrates: the wheel on the rig's hub joint
/// (33.3.1.3), in one of two forms chosen by RigTireOptions::hub_coupling:
///  - direct (no coupling, the default): the joint acts on the rim's own coordinates, the rim
///    is the hub (tire::TireSystem with the joint as its RimSupport);
///  - coupled: the joint acts on a hub body and the rim hangs on it through the "Hub coupling"
///    bushing (rig/hub_coupling.hpp, HubCoupledSystem): the rim is free, the measured
///    stiffnesses are those of the tire and the bushing in series.
/// The tests speak of the hub's coordinates (the joint's six: x, y, z, pi_x, pi_y, pi_z) and of
/// the wheel's coordinates (every node and the rim); this class maps both to the system's, so
/// that a test reads the same in either form.

#include <limits>
#include <optional>
#include <utility>

#include "fetire/core/error.hpp"
#include "fetire/rig/hub_coupling.hpp"
#include "fetire/rig/rig_tire.hpp"
#include "fetire/tire/tire_system.hpp"

namespace fetire::rig {

/// The wheel on the rig's hub joint, direct or through the hub coupling (see the file
/// comment). A SecondOrderSystem; holds references to the rig, the contact data and the
/// ground, which must outlive it. Not copyable.
template <element::ElementFormulation E, RigContactLaw LawT = contact::BrushStribeck>
class RigSystem {
public:
  using Law = LawT;
  using Direct = tire::TireSystem<E, Law>;
  using Coupled = HubCoupledSystem<E, Law>;

  /// \param hub_joint the hub joint (RimSupport's meaning, on the hub's coordinates)
  /// \param friction the tire file's friction (true) or friction off (the load equilibria)
  /// \param contact_data bristle states, made from rig.contact_model(friction).layout
  RigSystem(RigTire<E, Law>& rig, const tire::RimSupport& hub_joint, bool friction, contact::ContactData& contact_data,
            const road::Ground& ground)
      : rim_(rig.model().rim_first()) {
    if (rig.hub_coupling())
      coupled_.emplace(rig.model(), rig.data(), hub_joint, *rig.hub_coupling(), rig.contact_model(friction),
                       contact_data, ground);
    else
      direct_.emplace(rig.model(), rig.data(), hub_joint, rig.contact_model(friction), contact_data, ground);
  }
  RigSystem(const RigSystem&) = delete;
  RigSystem& operator=(const RigSystem&) = delete;

  Eigen::Index size() const { return visit([](const auto& s) { return s.size(); }); }
  void evaluate(double t, const VectorX& q, const VectorX& q_dot, const VectorX& q_ddot, bool jacobians) {
    visit([&](auto& s) { s.evaluate(t, q, q_dot, q_ddot, jacobians); });
  }
  const VectorX& residual() const { return visit([](const auto& s) -> const VectorX& { return s.residual(); }); }
  const SparseMatrix& jacobian_q() const {
    return visit([](const auto& s) -> const SparseMatrix& { return s.jacobian_q(); });
  }
  const SparseMatrix& jacobian_qdot() const {
    return visit([](const auto& s) -> const SparseMatrix& { return s.jacobian_qdot(); });
  }
  const SparseMatrix& mass() const { return visit([](const auto& s) -> const SparseMatrix& { return s.mass(); }); }
  /// The local change of the Jacobians (integrate::LocalJacobianSystem): the elements near the road.
  void evaluate_local_change(double t, const VectorX& q, const VectorX& q_dot, const VectorX& q_ddot) {
    visit([&](auto& s) { s.evaluate_local_change(t, q, q_dot, q_ddot); });
  }
  const SparseMatrix& local_mass_change() const {
    return visit([](const auto& s) -> const SparseMatrix& { return s.local_mass_change(); });
  }
  const SparseMatrix& local_jacobian_qdot_change() const {
    return visit([](const auto& s) -> const SparseMatrix& { return s.local_jacobian_qdot_change(); });
  }
  const SparseMatrix& local_jacobian_q_change() const {
    return visit([](const auto& s) -> const SparseMatrix& { return s.local_jacobian_q_change(); });
  }
  /// The wheel's rotational symmetry (integrate::SymmetricSystem, tire::TireSystem's): with the
  /// direct hub only (NaN phase through the hub coupling, whose bushing is not part of the map).
  double symmetry_phase(double t, const VectorX& q) const {
    return direct_ ? direct_->symmetry_phase(t, q) : std::numeric_limits<double>::quiet_NaN();
  }
  void symmetry_map_residual(int k, const VectorX& q_reference, const VectorX& in, VectorX& out) const {
    if (direct_) direct_->symmetry_map_residual(k, q_reference, in, out);
    else out = in;
  }
  void symmetry_map_correction(int k, const VectorX& q_reference, const VectorX& in, VectorX& out) const {
    if (direct_) direct_->symmetry_map_correction(k, q_reference, in, out);
    else out = in;
  }
  void accept_step(double t, const VectorX& q, const VectorX& q_dot) {
    visit([&](auto& s) { s.accept_step(t, q, q_dot); });
  }
  bool coordinate_is_angle(Eigen::Index k) const { return visit([k](const auto& s) { return s.coordinate_is_angle(k); }); }
  const road::Ground* ground() const { return visit([](const auto& s) { return s.ground(); }); }
  /// True when the rim hangs on the hub through the bushing.
  bool coupled() const { return coupled_.has_value(); }

  /// All wheel coordinates (nodes and rim) for the system's coordinates q.
  VectorX wheel_coordinates(const VectorX& q) const {
    return direct_ ? direct_->wheel_coordinates(q) : coupled_->wheel_coordinates(q);
  }
  /// All wheel rates for the system's rates (held rim rates as the joint prescribes them).
  VectorX wheel_rates(const VectorX& q_dot) const {
    return direct_ ? direct_->wheel_rates(q_dot) : coupled_->wheel_coordinates(q_dot);
  }
  /// The system's coordinates (or rates: the map is a selection) from the wheel's and the
  /// hub's six. Direct: the hub is the rim, `hub` is not read.
  VectorX system_coordinates(const VectorX& wheel, const RimPose& hub) const {
    return direct_ ? direct_->system_coordinates(wheel) : coupled_->system_coordinates(wheel, hub);
  }
  /// The same with the hub where the rim is (the bushing unloaded): a start for a solve.
  VectorX system_coordinates(const VectorX& wheel) const { return system_coordinates(wheel, wheel.segment<6>(rim_)); }
  /// The hub's six coordinates (direct: the rim's) of the system's q; the held ones from the
  /// joint at the last evaluation or accepted step.
  RimPose hub_pose(const VectorX& q) const {
    if (direct_) return direct_->wheel_coordinates(q).template segment<6>(rim_);
    return coupled_->hub_pose(q);
  }
  /// The system index of rim coordinate k (0..5), or -1 when it is held (direct only).
  Eigen::Index rim_index(int k) const {
    if (coupled_) return rim_ + k;
    const std::vector<int>& selected = direct_->selected_coordinates();
    for (std::size_t i = 0; i < selected.size(); ++i)
      if (selected[i] == rim_ + k) return static_cast<Eigen::Index>(i);
    return -1;
  }
  /// The system index of hub coordinate k (0..5), or -1 when the joint holds it.
  Eigen::Index hub_index(int k) const { return coupled_ ? coupled_->hub_index(k) : rim_index(k); }

private:
  template <typename F>
  decltype(auto) visit(F&& f) {
    return direct_ ? f(*direct_) : f(*coupled_);
  }
  template <typename F>
  decltype(auto) visit(F&& f) const {
    return direct_ ? f(*direct_) : f(*coupled_);
  }

  int rim_;
  std::optional<Direct> direct_;
  std::optional<Coupled> coupled_;
};

} // namespace fetire::rig

#ifdef FETIRE_EXTERN_TEMPLATES
// The rig's integrator on its system, compiled once (instances/rig_integrator.cpp).
#include "fetire/element/craig_bampton.hpp"
#include "fetire/integrate/generalized_alpha.hpp"
FETIRE_GENERALIZED_ALPHA_INSTANCES(extern, fetire::rig::RigSystem<fetire::element::CraigBamptonTrapezoid>)
#endif
