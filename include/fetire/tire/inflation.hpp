#pragma once
/// \file
/// Equilibrium of the tire on a rim held at a pose, without road contact: the inflated
/// state (33.3.13.2.1, "automatic computation of equilibrium"). The unknowns are the free
/// nodes' coordinates; the equations are the static residual F(q, 0, 0) = k(q, 0) - Q(q) = 0
/// on them (tire/assembly.hpp), with the analytic sparse Jacobian, solved by KINSOL or
/// Ipopt (solve/kinsol.hpp, solve/ipopt.hpp). Reports the inflated radius growth and
/// section width.
///
/// Newton's steps are not limited in length (KINSOL's default limit, 1000 in the scaled
/// norm, stops the solve on the bundled tire: the node frames turn by ~0.13 rad = 13 units
/// of the 0.01 rad scale, over thousands of coordinates). The pressure may be applied in
/// increments (continuation), each starting from the last one's equilibrium; one increment
/// converges in 5 iterations on the bundled tire.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "fetire/core/error.hpp"
#include "fetire/solve/ipopt.hpp"
#include "fetire/solve/kinsol.hpp"
#include "fetire/solve/nonlinear_system.hpp"
#include "fetire/tire/assembly.hpp"
#include "fetire/tire/static_equilibrium_options.hpp"
#include "fetire/tire/tire_model.hpp"

namespace fetire::tire {

/// The free coordinates of a tire on a rim held at a pose, as a solve::SquareSystem.
template <element::ElementFormulation E>
class HeldRimSystem {
public:
  /// \param rim_pose (r_w m, pi_w rad) at which the rim is held
  HeldRimSystem(const TireModel<E>& model, TireData<E>& data, const Eigen::Matrix<double, 6, 1>& rim_pose)
      : model_(model), data_(data), q_(undeformed_coordinates(model)), zero_(VectorX::Zero(q_.size())) {
    q_.segment<6>(model.rim_first()) = rim_pose;
  }

  Eigen::Index size() const { return static_cast<Eigen::Index>(model_.free_coordinate_count()); }
  void residual(const VectorX& x, VectorX& r) {
    evaluate(x, Evaluate::residual);
    r = data_.residual.head(size());
  }
  void jacobian(const VectorX& x, solve::SparseJacobian& J) {
    evaluate(x, Evaluate::residual_and_jacobians);
    J = data_.jacobian_q.topLeftCorner(size(), size());
  }
  /// All coordinates: x for the free nodes, the held rim pose last.
  VectorX coordinates(const VectorX& x) const {
    VectorX q = q_;
    q.head(size()) = x;
    return q;
  }

private:
  void evaluate(const VectorX& x, Evaluate what) {
    q_.head(size()) = x;
    evaluate_tire(model_, data_, q_, zero_, zero_, what);
  }
  const TireModel<E>& model_;
  TireData<E>& data_;
  VectorX q_, zero_;
};

/// An inflated equilibrium that did not converge: the solver's numbers (result()) and the
/// last iterate of all coordinates, for the caller to inspect or restart from.
class InflationError : public solve::NonlinearSolveError {
public:
  InflationError(solve::NonlinearSolveResult result, VectorX last_iterate)
      : solve::NonlinearSolveError(std::move(result)), last_iterate_(std::move(last_iterate)) {}
  const VectorX& last_iterate() const noexcept { return last_iterate_; }

private:
  VectorX last_iterate_;
};

/// Options of inflated_equilibrium().
struct InflationOptions {
  EquilibriumSolver solver = EquilibriumSolver::kinsol;
  /// Convergence on the residual scaled by force_scale (translations) and force_scale x
  /// element size (rotations); see solve::NonlinearSolveOptions.
  double residual_tolerance = 1e-9;
  int max_iterations = 50;     ///< per pressure increment
  int pressure_increments = 1; ///< equal steps of the pressure from 0 to the model's (continuation)
  /// Force scale of the residual, N; NaN (default) = pressure x mean element area (or 1 N
  /// without pressure).
  double force_scale = std::numeric_limits<double>::quiet_NaN();
};

/// The inflated state and what it measures.
struct InflationResult {
  VectorX q;                          ///< all coordinates at equilibrium (rim at the held pose)
  solve::NonlinearSolveResult solve;  ///< the last increment's solve: iterations, residual norms, status
  int total_iterations = 0;           ///< Newton iterations over all increments
  double radius_growth = 0.0;         ///< largest radius of a node minus its undeformed value at the crown, m
  double section_width = 0.0;         ///< inflated axial width of the profile, m
  double undeformed_section_width = 0.0;  ///< m
};

/// Section width (axial extent of the profile nodes of section 0) and the radius of the
/// outermost node of section 0, for coordinates q, rim frame (m).
template <element::ElementFormulation E>
std::pair<double, double> section_width_and_radius(const TireModel<E>& model, const VectorX& q) {
  const auto& mesh = model.mesh;
  double y_min = std::numeric_limits<double>::infinity(), y_max = -y_min, radius = 0.0;
  for (std::size_t j = 0; j <= mesh.segment_count; ++j) {
    const std::size_t node = mesh.node_index(0, j);
    Vector3 x = mesh.node_positions[node];
    const std::ptrdiff_t first = mesh.node_first_coordinate[node];
    if (first != mesh::no_coordinate) x += q.segment<3>(first);
    y_min = std::min(y_min, x.y());
    y_max = std::max(y_max, x.y());
    radius = std::max(radius, std::hypot(x.x(), x.z()));
  }
  return {y_max - y_min, radius};
}

/// Scales of the free coordinates and of their equations: 1 mm and 0.01 rad; force_scale
/// and force_scale x the longest element diagonal.
template <element::ElementFormulation E>
std::pair<VectorX, VectorX> free_coordinate_scales(const TireModel<E>& model, double force_scale) {
  double size = 0.0;
  for (const auto& reference : model.segment_references) size = std::max(size, reference->size);
  const auto n = static_cast<Eigen::Index>(model.free_coordinate_count());
  VectorX x_scale(n), f_scale(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const bool translation = k % 6 < 3;
    x_scale[k] = translation ? 1e-3 : 1e-2;
    f_scale[k] = translation ? force_scale : force_scale * size;
  }
  return {x_scale, f_scale};
}

/// The equilibrium of the tire at the model's pressure on a rim held at `rim_pose`, no
/// contact, starting from `start` (the undeformed tire when empty; a start state is taken
/// to be an equilibrium at the full pressure already, and solved in one increment).
/// \throws InflationError when an increment fails: its message names the increment, the
///   pressure and the solver's numbers (result()), last_iterate() holds the coordinates;
///   data.pressure_factor is left at that increment's
template <element::ElementFormulation E>
InflationResult inflated_equilibrium(const TireModel<E>& model, TireData<E>& data,
                                     const InflationOptions& options = {},
                                     const Eigen::Matrix<double, 6, 1>& rim_pose = Eigen::Matrix<double, 6, 1>::Zero(),
                                     const VectorX& start = VectorX()) {
  HeldRimSystem<E> system(model, data, rim_pose);
  VectorX x = start.size() == 0 ? VectorX::Zero(system.size()) : VectorX(start.head(system.size()));
  require_argument(start.size() == 0 || start.size() == static_cast<Eigen::Index>(model.coordinate_count()),
                   "inflated_equilibrium: start size", start.size(),
                   std::to_string(model.coordinate_count()) + " coordinates or none");
  double area = 0.0;
  for (const auto& shape : model.mesh.segment_shapes) area += shape.area;
  area /= static_cast<double>(model.mesh.segment_count);
  double force_scale = options.force_scale;
  if (std::isnan(force_scale)) force_scale = model.pressure != 0.0 ? std::abs(model.pressure) * area : 1.0;
  require_argument(force_scale > 0.0, "InflationOptions.force_scale [N]", force_scale, "> 0");

  solve::NonlinearSolveOptions solve_options;
  solve_options.residual_tolerance = options.residual_tolerance;
  solve_options.max_iterations = options.max_iterations;
  solve_options.max_step = 1e12;  // no limit: the line search controls the step (file comment)
  std::tie(solve_options.x_scale, solve_options.f_scale) = free_coordinate_scales(model, force_scale);
  reset_element_frames(model, data, system.coordinates(x));

  require_argument(options.pressure_increments >= 1, "InflationOptions.pressure_increments",
                   options.pressure_increments, ">= 1");
  InflationResult result;
  const int increments = start.size() == 0 ? options.pressure_increments : 1;
  for (int increment = 1; increment <= increments; ++increment) {
    data.pressure_factor = static_cast<double>(increment) / increments;
    try {
      result.solve = options.solver == EquilibriumSolver::kinsol ? solve::solve_with_kinsol(system, x, solve_options)
                                                                 : solve::solve_with_ipopt(system, x, solve_options);
    } catch (const solve::NonlinearSolveError& error) {
      solve::NonlinearSolveResult failed = error.result();
      failed.message = "inflated equilibrium, pressure increment " + std::to_string(increment) + " of " +
                       std::to_string(increments) + " (" + std::to_string(data.pressure_factor * model.pressure) +
                       " Pa): " + failed.message;
      throw InflationError(failed, system.coordinates(x));
    }
    result.total_iterations += result.solve.iterations;
  }
  result.q = system.coordinates(x);
  const auto [width0, radius0] = section_width_and_radius(model, undeformed_coordinates(model));
  const auto [width, radius] = section_width_and_radius(model, result.q);
  result.undeformed_section_width = width0;
  result.section_width = width;
  result.radius_growth = radius - radius0;
  return result;
}

} // namespace fetire::tire

/// inflated_equilibrium for element policy E, compiled once for fetire's own programs
/// (instances/; see FETIRE_ELEMENT_INSTANCES in element/floating_frame.hpp).
#define FETIRE_TIRE_INFLATION_INSTANCES(kind, E)                                                          \
  kind template fetire::tire::InflationResult fetire::tire::inflated_equilibrium<E>(                      \
      const fetire::tire::TireModel<E>&, fetire::tire::TireData<E>&, const fetire::tire::InflationOptions&, \
      const Eigen::Matrix<double, 6, 1>&, const fetire::VectorX&);

#ifdef FETIRE_EXTERN_TEMPLATES
#include "fetire/element/corotational.hpp"
#include "fetire/element/craig_bampton.hpp"
FETIRE_TIRE_INFLATION_INSTANCES(extern, fetire::element::CraigBamptonTrapezoid)
FETIRE_TIRE_INFLATION_INSTANCES(extern, fetire::element::CorotationalTrapezoid)
#endif
