#pragma once
/// \file
/// What the time integrators integrate: a second-order system in residual form
///
///     F(t, q, q_dot, q_ddot) = M(q) q_ddot + k(t, q, q_dot) - Q(t, q, q_dot) = 0,
///
/// with sparse Jacobians of a pattern that never changes. The tire on its rim is one
/// (tire/assembly.hpp through an adapter); any mechanical model with these members is
/// another, so the integrators are tested on small systems with known solutions.
///
/// | expression | meaning |
/// |---|---|
/// | `s.size()` | number of coordinates n |
/// | `s.evaluate(t, q, q_dot, q_ddot, jacobians)` | computes F into `s.residual()`; when `jacobians`, also dF/dq into `s.jacobian_q()`, dF/dq_dot into `s.jacobian_qdot()`, dF/dq_ddot = M into `s.mass()` |
/// | `s.residual()` | `const Eigen::VectorXd&`, n entries |
/// | `s.jacobian_q()`, `s.jacobian_qdot()`, `s.mass()` | `const SparseMatrix&`, n x n, compressed, all three with the SAME pattern, the same on every call (values may be zero) |
/// | `s.accept_step(t, q, q_dot)` | called once per accepted step, after it: history state (e.g. bristle stick anchors) advances here and only here |
/// | `s.coordinate_is_angle(k)` | true for rotational coordinates (rad), whose tolerances are scaled by the "accuracy weight for rotational DOFs" (33.3.4) |
/// | optional: `s.evaluate_with_mass(t, q, q_dot, q_ddot)` | F and M only (not dF/dq, dF/dq_dot): used when present by integrators that need M at every right-hand side (CVODE's ODE form) |
/// | optional: `s.evaluate_local_change(t, q, q_dot, q_ddot)`, `s.local_mass_change()`, `s.local_jacobian_qdot_change()`, `s.local_jacobian_q_change()` | the change of M, dF/dq_dot and dF/dq since the last `evaluate` with Jacobians, on the part of the system where they change fast (the tire: its elements near the road, where the contact patch moves through the mesh), zero elsewhere, in the pattern of jacobian_q(): used when present by generalized-alpha's local correction of a kept Newton matrix (LocalJacobianSystem) |
/// | optional: `s.symmetry_phase(t, q)`, `s.symmetry_map_residual(k, q_ref, in, out)`, `s.symmetry_map_correction(k, q_ref, in, out)` | a system whose equations are invariant under a discrete symmetry (the tire: turned by a section angle, its sections relabelled): its place in the cycle in periods (the spin angle over the section angle; NaN when it has no symmetry); a residual of the state q_ref moved on by k periods carried back to q_ref (out = Psi^-1 in), and a correction of q_ref carried to the moved state (out = DPhi in), so that a Newton matrix S made at q_ref serves the moved state as DPhi S^-1 Psi^-1. Used when present by generalized-alpha's Newton matrices by symmetry phase (SymmetricSystem) |
///
/// `evaluate` may throw fetire::NumericalError for a state it cannot evaluate (an element
/// frame that does not converge); integrators treat that as a failed step attempt (shorter
/// step) and give up with a clear error only when the step gets too small.

#include <concepts>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "fetire/core/sparse.hpp"

namespace fetire::integrate {

using fetire::SparseMatrix;

/// A second-order system in residual form (see the table above).
template <typename S>
concept SecondOrderSystem = requires(S& s, const S& cs, double t, const Eigen::VectorXd& v, bool jacobians,
                                     Eigen::Index k) {
  { cs.size() } -> std::convertible_to<Eigen::Index>;
  s.evaluate(t, v, v, v, jacobians);
  { cs.residual() } -> std::convertible_to<const Eigen::VectorXd&>;
  { cs.jacobian_q() } -> std::convertible_to<const SparseMatrix&>;
  { cs.jacobian_qdot() } -> std::convertible_to<const SparseMatrix&>;
  { cs.mass() } -> std::convertible_to<const SparseMatrix&>;
  s.accept_step(t, v, v);
  { cs.coordinate_is_angle(k) } -> std::convertible_to<bool>;
};

/// A SecondOrderSystem that can evaluate the local change of its Jacobians since the last
/// evaluation with Jacobians (see the table above).
template <typename S>
concept LocalJacobianSystem =
    SecondOrderSystem<S> && requires(S& s, const S& cs, double t, const Eigen::VectorXd& v) {
      s.evaluate_local_change(t, v, v, v);
      { cs.local_mass_change() } -> std::convertible_to<const SparseMatrix&>;
      { cs.local_jacobian_qdot_change() } -> std::convertible_to<const SparseMatrix&>;
      { cs.local_jacobian_q_change() } -> std::convertible_to<const SparseMatrix&>;
    };

/// A SecondOrderSystem with a discrete symmetry (see the table above): generalized-alpha may
/// reuse a Newton matrix made at phase p at any phase p + k, k an integer.
template <typename S>
concept SymmetricSystem = SecondOrderSystem<S> && requires(const S& cs, double t, const Eigen::VectorXd& v,
                                                          Eigen::VectorXd& out, int k) {
  { cs.symmetry_phase(t, v) } -> std::convertible_to<double>;
  cs.symmetry_map_residual(k, v, v, out);
  cs.symmetry_map_correction(k, v, v, out);
};

} // namespace fetire::integrate
