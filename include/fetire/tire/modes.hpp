#pragma once
/// \file
/// Frequencies and eigenvalues of the tire linearised at an equilibrium with the rim fixed
/// and no contact (33.3.13.2): M q_ddot + D q_dot + K q = 0 on the free coordinates, with
/// K = dF/dq (unsymmetric under pressure, the follower load), D = dF/dq_dot and M (33.2.8).
///  - natural frequencies of the symmetrised K (33.3.13.2.2): Spectra shift-invert Lanczos;
///  - refined frequencies: the unsymmetric K with damping off, reduced to those modes;
///  - damped eigenvalues (frequency and damping ratio): M, D, K reduced to the modes
///    (33.3.13.2.3). Without pressure D = beta K exactly, and the damping ratio of mode j is
///    beta omega_j / 2 (33.13); modes above omega* = 2 / beta are overdamped (33.12).
/// The state must be an equilibrium (the manual's note: frequencies of a non-equilibrium
/// state are wrong); gravity belongs to the model's options.

#include "fetire/solve/modal.hpp"
#include "fetire/tire/assembly.hpp"
#include "fetire/tire/tire_model.hpp"

namespace fetire::tire {

/// The linearised equations on the free coordinates (rim fixed) at a state q.
struct LinearisedTire {
  SparseMatrix stiffness;  ///< K = dF/dq
  SparseMatrix damping;    ///< D = dF/dq_dot
  SparseMatrix mass;       ///< M
};

/// Linearises the tire at q with zero velocities and accelerations (rim rows and columns dropped).
template <element::ElementFormulation E>
LinearisedTire linearise_held_rim(const TireModel<E>& model, TireData<E>& data, const VectorX& q) {
  const VectorX zero = VectorX::Zero(q.size());
  evaluate_tire(model, data, q, zero, zero, Evaluate::residual_and_jacobians);
  const auto n = static_cast<Eigen::Index>(model.free_coordinate_count());
  LinearisedTire out;
  out.stiffness = data.jacobian_q.topLeftCorner(n, n);
  out.damping = data.jacobian_qdot.topLeftCorner(n, n);
  out.mass = data.mass.topLeftCorner(n, n);
  return out;
}

/// Frequencies and eigenvalues of one linearisation.
struct TireModes {
  solve::NaturalModes natural;         ///< symmetrised K: frequencies and M-normalised shapes
  solve::ReducedEigenvalues refined;   ///< unsymmetric K, damping off, reduced to the shapes
  solve::ReducedEigenvalues damped;    ///< M, D, K reduced to the shapes
};

/// The lowest `count` modes of the tire at the equilibrium q, rim fixed, and their refined
/// and damped eigenvalues.
template <element::ElementFormulation E>
TireModes tire_modes(const TireModel<E>& model, TireData<E>& data, const VectorX& q, int count,
                     solve::EigenMethod method = solve::EigenMethod::automatic) {
  const LinearisedTire linear = linearise_held_rim(model, data, q);
  solve::NaturalModeOptions options;
  options.count = count;
  options.method = method;
  TireModes out;
  out.natural = solve::natural_modes(linear.stiffness, linear.mass, options);
  out.refined = solve::refined_frequencies(linear.mass, linear.stiffness, out.natural.shapes);
  out.damped = solve::reduced_eigenvalues(linear.mass, linear.damping, linear.stiffness, out.natural.shapes);
  return out;
}

} // namespace fetire::tire

/// tire_modes for element policy E, compiled once for fetire's own programs (instances/; see
/// FETIRE_ELEMENT_INSTANCES in element/floating_frame.hpp).
#define FETIRE_TIRE_MODES_INSTANCES(kind, E)                                                              \
  kind template fetire::tire::TireModes fetire::tire::tire_modes<E>(                                      \
      const fetire::tire::TireModel<E>&, fetire::tire::TireData<E>&, const fetire::VectorX&, int,         \
      fetire::solve::EigenMethod);

#ifdef FETIRE_EXTERN_TEMPLATES
#include "fetire/element/corotational.hpp"
#include "fetire/element/craig_bampton.hpp"
FETIRE_TIRE_MODES_INSTANCES(extern, fetire::element::CraigBamptonTrapezoid)
FETIRE_TIRE_MODES_INSTANCES(extern, fetire::element::CorotationalTrapezoid)
#endif
