#pragma once
/// \file
/// A generic shell structure: any mesh of flat 4-node elements of one element policy E
/// (fetire::element::ElementFormulation), assembled into global sparse matrices, with
/// supports, nodal forces and moments and a follower pressure, and three solves: linear
/// statics, geometrically nonlinear statics by Newton with load increments, and the lowest
/// natural frequencies (Spectra, shift-invert). The tire assembles the same elements; this
/// is the test bench for them on plates and strips with known answers.
///
/// **Coordinates.** Node n owns the 6 absolute coordinates q_6n..q_6n+5 = (r_n, pi_n):
/// position r [m] and 3-1-2 angles pi [rad, stored by axis, core/rotation.hpp]. In the
/// reference state r is the node's given position and pi = 0 (node frames parallel to the
/// global axes). Assembled equations of motion, from the element equations (33.3):
///
///     M(q) q_ddot + k(q, q_dot) = Q(q),        k = sum_e k_e,  M = sum_e M_e,
///
/// and statics at load factor lambda: r(q) = k(q, 0) - lambda Q(q) = 0 on the free coordinates.
///
/// **External loads Q(q).** A force f at a node enters its position coordinates as f. A
/// moment m [N m, global components, fixed direction] enters its angle coordinates as the
/// generalised force G(pi)^T m (virtual work m . delta phi with delta phi = G(pi) delta pi,
/// G = angular_velocity_matrix_fixed); it depends on pi. The pressure p [Pa] on element e
/// with current nodes r_0..r_3 is the force p a_e, a_e = 1/2 (r_2 - r_0) x (r_3 - r_1) (the
/// element's area times its current unit normal for a flat quadrilateral, and the area
/// vector of the projected quadrilateral for a warped one), shared equally by the 4 nodes.
/// Positive p pushes along the reference normal e3 = (n1 - n0) x (n3 - n0) / |...|: for
/// elements counter-clockwise about the outward normal of a closed vessel, p > 0 is an
/// inflation pressure.
///
/// **Tangents.** dr/dq = sum_e dk_e/dq - lambda dQ/dq, with the exact derivative of both
/// load terms as written above: d(G^T m)/dpi (columns (dG/dpi_k)^T m, from
/// angular_velocity_matrix_fixed_derivative) and d(p a_e / 4)/dr_b (skew matrices of the
/// diagonals). The pressure tangent is therefore exact for the discrete follower load; it is
/// not symmetric (a follower load is not conservative in general), which is why the Newton
/// solves use Eigen::SparseLU.
///
/// **Model / Data.** ShellModel<E> is immutable after construction (element models, DOF
/// map, supports, loads, the sparse pattern analysed once); ShellData<E> holds every state,
/// result and workspace. Solves are free functions f(const ShellModel<E>&, ShellData<E>&, ...)
/// that return a reference into the data.
///
/// Problem files for the command line (`fetire shell`): io/shell_problem.hpp and
/// docs/shell-problem-format.md.

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "fetire/core/error.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/core/rotation.hpp"
#include "fetire/core/sparse.hpp"
#include "fetire/element/concepts.hpp"
#include "fetire/element/floating_frame.hpp"
#include "fetire/element/linear_shell.hpp"
#include "fetire/material/laminate.hpp"
#include "fetire/solve/modal.hpp"

namespace fetire::shell {

using fetire::SparseMatrix;

/// Coordinates per node: position (x, y, z) and 3-1-2 angles (X, Y, Z).
inline constexpr int coordinates_per_node = 6;

/// The letters that name a node's coordinates in supports: x y z positions, X Y Z angles.
inline constexpr std::array<char, 6> coordinate_letters{'x', 'y', 'z', 'X', 'Y', 'Z'};

/// Which coordinates of a node are fixed, from letters of "xyzXYZ" (any order, repeats allowed).
/// \param letters e.g. "xyz" (pinned) or "xyzXYZ" (clamped)
/// \param name the argument's name for the error message
/// \return mask[k] true when coordinate k = 0..5 of the node is fixed
/// \throws ArgumentError on an empty string or a letter outside x y z X Y Z (naming it)
inline std::array<bool, 6> coordinate_mask(const std::string& letters, const std::string& name) {
  require_argument(!letters.empty(), name, "\"\"", "one or more of the letters x y z X Y Z");
  std::array<bool, 6> mask{};
  for (const char c : letters) {
    const auto found = std::find(coordinate_letters.begin(), coordinate_letters.end(), c);
    require_argument(found != coordinate_letters.end(), name, "\"" + letters + "\"",
                     std::string("letters from x y z (positions) X Y Z (angles); '") + c + "' is none of them");
    mask[static_cast<std::size_t>(found - coordinate_letters.begin())] = true;
  }
  return mask;
}

/// Fixed coordinates of one node: they keep their reference values (zero displacement,
/// zero angles). Fixing X, Y, Z fixes the 3-1-2 angles, which for small rotations are the
/// rotation-vector components about x, y, z.
struct Support {
  std::size_t node = 0;        ///< node index, 0-based
  std::string coordinates;     ///< letters of x y z X Y Z, e.g. "xyzXYZ"
};

/// A force and a moment at a node, constant in the global frame (dead loads).
struct NodalLoad {
  std::size_t node = 0;                    ///< node index, 0-based
  Vector3 force = Vector3::Zero();         ///< N, global components
  Vector3 moment = Vector3::Zero();        ///< N m, global components, fixed direction
};

/// Everything that defines a shell structure (plain data; ShellModel checks it).
struct ShellDescription {
  /// Reference node positions [m]; the node frames are parallel to the global axes there.
  std::vector<Vector3> nodes;
  /// 4 node indices per element (0-based), counter-clockwise about the element's normal;
  /// each element must be flat (within 1e-9 of its size) and convex.
  std::vector<std::array<std::size_t, 4>> elements;
  /// One laminate for all elements, or one per element; about the elements' plane, the
  /// laminate's z along the element normal e3 and its x (ply angles) along e1, node 0 -> node 1.
  std::vector<material::Laminate> laminates;
  element::DrillingParameters drilling{};   ///< (33.3.4)
  element::ElementDamping damping{};        ///< (33.1); plays no part in statics and in the modes
  std::vector<Support> supports;            ///< fixed coordinates
  std::vector<NodalLoad> loads;             ///< nodal forces and moments at load factor 1
  double pressure = 0.0;                    ///< follower pressure at load factor 1, Pa, positive along e3
  /// Share one ElementReference (linear K, M, modes) between elements of identical shape
  /// and laminate (node coordinates in the element plane equal within 1e-12 of the
  /// structure's size): same results, less set-up time and memory.
  bool share_references = true;
  double frame_tolerance = 1e-10;           ///< the elements' frame solve (33.2), see FloatingFrameModel
  int frame_max_iterations = 30;
};

/// Reference geometry of one element, built from its 4 node positions.
struct ElementGeometry {
  Matrix3 frame = Matrix3::Identity();  ///< columns e1 (node 0 -> 1), e2 = e3 x e1, e3 (unit normal), global components
  Vector3 origin = Vector3::Zero();     ///< mean of the 4 nodes, m
  std::array<Vector2, 4> local_nodes;   ///< frame^T (p_i - origin), first two components, m
  double size = 0.0;                    ///< longest diagonal, m
  double area = 0.0;                    ///< m^2
};

/// The element frame of 4 node positions: e1 along node 0 -> node 1, e3 the normalised
/// (p1 - p0) x (p3 - p0), e2 = e3 x e1, origin the nodes' mean, local coordinates
/// frame^T (p - origin).
/// \param p node positions [m], counter-clockwise about the intended normal
/// \param name names the element in error messages, e.g. "element 12 (nodes 3, 4, 9, 8)"
/// \throws ArgumentError, naming `name`, when the nodes are not finite, when (p1 - p0) x
///         (p3 - p0) vanishes, when node 2 is farther than 1e-9 x size from the plane of
///         nodes 0, 1, 3 (the kernel needs a flat element) or when the quadrilateral in
///         its plane is not convex and counter-clockwise
inline ElementGeometry element_geometry(const std::array<Vector3, 4>& p, const std::string& name) {
  for (const Vector3& x : p)
    require_argument(x.allFinite(), name + ": node positions [m]", "non-finite", "finite coordinates");
  ElementGeometry g;
  g.size = std::max((p[2] - p[0]).norm(), (p[3] - p[1]).norm());
  const Vector3 normal = (p[1] - p[0]).cross(p[3] - p[0]);
  require_argument(g.size > 0.0 && normal.norm() > 1e-12 * g.size * g.size, name + ": |(p1 - p0) x (p3 - p0)| [m^2]",
                   normal.norm(), "> 1e-12 size^2 (nodes 0, 1, 3 distinct and not collinear)");
  const Vector3 e3 = normal.normalized();
  const Vector3 e1 = (p[1] - p[0]).normalized();
  g.frame.col(0) = e1;
  g.frame.col(1) = e3.cross(e1);
  g.frame.col(2) = e3;
  const double warp = e3.dot(p[2] - p[0]);
  if (!(std::abs(warp) <= 1e-9 * g.size)) {
    std::ostringstream value;
    value << warp << " m (element size " << g.size << " m)";
    throw ArgumentError(detail::argument_message(
        name + ": distance of node 2 from the plane of nodes 0, 1, 3", value.str(),
        "a flat element, within 1e-9 of its size: the element kernel is flat (split warped quadrilaterals "
        "or move the nodes into one plane)"));
  }
  g.origin = 0.25 * (p[0] + p[1] + p[2] + p[3]);
  for (int i = 0; i < 4; ++i) {
    const Vector3 local = g.frame.transpose() * (p[i] - g.origin);
    g.local_nodes[i] = Vector2(local.x(), local.y());
  }
  element::detail::require_convex_quadrilateral(g.local_nodes, name + ": nodes in the element plane [m]");
  const Vector2 d1 = g.local_nodes[2] - g.local_nodes[0], d2 = g.local_nodes[3] - g.local_nodes[1];
  g.area = 0.5 * (d1.x() * d2.y() - d1.y() * d2.x());
  return g;
}

/// Rotation vector [rad] of the rotation with 3-1-2 angles pi: axis times angle, angle in
/// [0, pi] (a full turn gives zero). For small rotations it equals the angles.
template <typename = void>  // compiled only where it is used (docs/architecture.md)
Vector3 rotation_vector(const Vector3& angles) {
  const Eigen::AngleAxisd axis_angle(rotation_312(angles));
  return axis_angle.angle() * axis_angle.axis();
}

/// One converged load increment of nonlinear_static().
struct LoadIncrement {
  int increment = 0;            ///< 1..n
  double load_factor = 0.0;     ///< lambda = increment / n
  int iterations = 0;           ///< Newton iterations (tangent factorisations) of this increment
  double residual_norm = 0.0;   ///< max |r_i| over the free coordinates at convergence, N or N m
  VectorX coordinates;          ///< q, absolute (positions m, 3-1-2 angles rad)
  std::vector<Vector6> displacements;  ///< per node (u, rotation vector), see node_displacements()
};

/// Options of nonlinear_static().
struct NewtonOptions {
  int increments = 10;              ///< load factors 1/n, 2/n, ..., 1
  int max_iterations = 30;          ///< Newton iterations per increment
  /// Converged when max |r_i| over the free coordinates <= max(residual_tolerance x
  /// max(|lambda Q|_inf, |k|_inf), round-off floor) ... The floor, 4 eps max_i |K_ii| max_n |r_n|,
  /// is the level at which the element forces stop being exact: the elements compute their
  /// deformation from absolute positions, u_i = A_0f^T (r_i - r_f) - rho_i (33.2), so it carries
  /// an error of about eps |r| and the forces one of eps |r| K (observed: 0.1 to 0.2 of that
  /// estimate); below it a residual test would only wait for lucky round-off.
  double residual_tolerance = 1e-8;
  /// ... and the last Newton step has |delta r|_inf <= increment_tolerance x the structure's
  /// size (m) and |delta pi|_inf <= increment_tolerance (rad).
  double increment_tolerance = 1e-8;
};

/// Options of natural_frequencies().
struct ModalOptions {
  int count = 6;                    ///< number of modes, 1 <= count < number of free coordinates
  /// Spectra's shift sigma [rad^2/s^2]; NaN (default) chooses -1e-6 min_i K_ii / M_ii over
  /// the free coordinates: below the lowest eigenvalue (Rayleigh: lambda_1 <= K_ii / M_ii), so
  /// K - sigma M is non-singular even for a free-floating structure with rigid modes at 0.
  /// With modes at 0 (a free-floating structure) this small |sigma| makes them dominate the
  /// shift-inverted spectrum nu = 1 / (lambda - sigma), and the other eigenvalues lose about
  /// eps (lambda / sigma)^2 of relative accuracy (3e-8 on a free-free plate: irrelevant to
  /// engineering; set sigma nearer the lowest elastic eigenvalue for more digits, at the risk
  /// that single-vector Lanczos misses a copy of the six-fold zero eigenvalue, as it did on
  /// that plate with sigma = -lambda_7 / 2).
  double shift = std::numeric_limits<double>::quiet_NaN();
  int max_iterations = 1000;        ///< Spectra restarts
  double tolerance = 1e-10;         ///< Spectra's relative tolerance on the eigenvalues
};

/// Result of natural_frequencies().
struct ModalResult {
  VectorX eigenvalues;      ///< omega^2 [rad^2/s^2], ascending
  VectorX frequencies_hz;   ///< sign(omega^2) sqrt(|omega^2|) / (2 pi) [Hz]; negative only for a negative eigenvalue
  MatrixX shapes;           ///< columns: mode shapes over all coordinates (fixed ones 0), M-normalised
  double shift = 0.0;       ///< the sigma used, rad^2/s^2
  long long operations = 0; ///< shift-invert solves Spectra took
};

/// An element policy the structure can build (element::PlaceableElement).
template <typename E>
concept ShellElement = element::PlaceableElement<E>;

/// The immutable part of a shell structure of element policy E.
template <ShellElement E>
struct ShellModel {
  using Element = E;  ///< the element policy

  /// Checks the description and builds every element model, the DOF map and the sparse
  /// pattern (analysed once; every assembled matrix has it).
  /// \throws ArgumentError naming the node, element, support or load at fault
  explicit ShellModel(const ShellDescription& description);

  std::size_t node_count = 0;                        ///< number of nodes
  Eigen::Index coordinate_count = 0;                 ///< 6 x node_count
  std::vector<std::array<std::size_t, 4>> connectivity;  ///< 4 node indices per element, as given
  std::vector<ElementGeometry> geometry;             ///< reference frames of the elements
  std::vector<typename E::Model> elements;           ///< the element models (reference shared by identical shapes)
  std::size_t reference_count = 0;                   ///< distinct ElementReference objects
  std::vector<std::array<Eigen::Index, 24>> element_coordinates;  ///< global index of each element coordinate
  VectorX reference_coordinates;                     ///< q_ref: node positions, zero angles
  std::vector<bool> fixed;                           ///< per coordinate
  std::vector<Eigen::Index> free_index;              ///< per coordinate: index among the free ones, -1 if fixed
  Eigen::Index free_count = 0;                       ///< number of free coordinates
  VectorX nodal_forces;                              ///< forces on the position coordinates, N (zero on angles)
  std::vector<Vector3> nodal_moments;                ///< per node, N m, global
  std::vector<std::size_t> loaded_nodes;             ///< nodes with a non-zero moment
  double pressure = 0.0;                             ///< Pa
  double size = 0.0;                                 ///< diagonal of the nodes' bounding box, m
  /// Structural non-zeros of every assembled matrix: the 24 x 24 blocks of the elements.
  SparseMatrix pattern;
  /// Per element, the position in pattern.valuePtr() of its entry (i, j), at i + 24 j.
  std::vector<std::array<int, 576>> element_entries;
  /// Per node, one element that contains it and the node's place (0..3) in that element.
  std::vector<std::pair<std::size_t, int>> node_element;
  /// The free-free block of the pattern, and for each of its values the position in pattern.valuePtr().
  SparseMatrix free_pattern;
  std::vector<int> free_entries;
};

/// The mutable part: states, assembled vectors and matrices, results.
template <ShellElement E>
struct ShellData {
  /// Allocates everything with the model's sizes and pattern; starts at the reference state.
  explicit ShellData(const ShellModel<E>& model)
      : q(model.reference_coordinates), q_dot(VectorX::Zero(model.coordinate_count)),
        internal_force(VectorX::Zero(model.coordinate_count)), external_force(VectorX::Zero(model.coordinate_count)),
        residual(VectorX::Zero(model.coordinate_count)), mass(model.pattern), stiffness(model.pattern),
        damping(model.pattern), load_stiffness(model.pattern), tangent(model.pattern),
        linear_displacement(VectorX::Zero(model.coordinate_count)) {
    elements.reserve(model.elements.size());
    for (const auto& element_model : model.elements) elements.emplace_back(element_model);
  }

  std::vector<typename E::Data> elements;  ///< per element (warm-started frames)
  VectorX q;                    ///< coordinates of the last assembly (after nonlinear_static: the last converged state)
  VectorX q_dot;                ///< their rates (zero in statics)
  VectorX internal_force;       ///< k(q, q_dot) = sum_e k_e, N / N m
  VectorX external_force;       ///< Q(q) at load factor 1, N / N m
  VectorX residual;             ///< r = k - lambda Q; at fixed coordinates: the support reactions
  SparseMatrix mass;            ///< M = sum_e M_e, kg, kg m, kg m^2
  SparseMatrix stiffness;       ///< sum_e dk_e/dq (with tangents)
  SparseMatrix damping;         ///< sum_e dk_e/dq_dot (with tangents)
  SparseMatrix load_stiffness;  ///< dQ/dq at load factor 1
  SparseMatrix tangent;         ///< dr/dq = stiffness - lambda load_stiffness
  VectorX linear_displacement;  ///< u of linear_static(): positions m, angles rad
  std::vector<LoadIncrement> increments;  ///< converged increments of nonlinear_static()
  ModalResult modes;            ///< natural_frequencies()
};

// ---- construction ---------------------------------------------------------------------

namespace detail {

inline std::string element_name(std::size_t e, const std::array<std::size_t, 4>& nodes) {
  return "element " + std::to_string(e) + " (nodes " + std::to_string(nodes[0]) + ", " + std::to_string(nodes[1]) +
         ", " + std::to_string(nodes[2]) + ", " + std::to_string(nodes[3]) + ")";
}

/// The laminate's numbers, to find identical laminates.
inline std::vector<double> laminate_key(const material::Laminate& l) {
  std::vector<double> key;
  for (const Matrix3* m : {&l.A, &l.B, &l.D}) key.insert(key.end(), m->data(), m->data() + 9);
  key.insert(key.end(), l.transverse_shear.data(), l.transverse_shear.data() + 4);
  key.insert(key.end(), {l.thickness, l.mass_per_area, l.first_mass_moment_per_area, l.rotary_inertia_per_area});
  return key;
}

/// Sets `out` to the rows and columns of `full` at the free coordinates (the pattern is the model's).
template <ShellElement E>
void free_block(const ShellModel<E>& model, const SparseMatrix& full, SparseMatrix& out) {
  out = model.free_pattern;
  const double* source = full.valuePtr();
  double* target = out.valuePtr();
  for (std::size_t k = 0; k < model.free_entries.size(); ++k) target[k] = source[model.free_entries[k]];
}

/// The free entries of a full vector.
template <ShellElement E>
VectorX free_part(const ShellModel<E>& model, const VectorX& full) {
  VectorX out(model.free_count);
  for (Eigen::Index i = 0; i < model.coordinate_count; ++i)
    if (model.free_index[i] >= 0) out[model.free_index[i]] = full[i];
  return out;
}

inline double max_norm(const VectorX& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

} // namespace detail

template <ShellElement E>
ShellModel<E>::ShellModel(const ShellDescription& d) {
  node_count = d.nodes.size();
  require_argument(node_count >= 4, "ShellDescription.nodes: count", node_count, "at least 4 nodes");
  require_argument(!d.elements.empty(), "ShellDescription.elements: count", 0, "at least one element");
  require_argument(d.laminates.size() == 1 || d.laminates.size() == d.elements.size(),
                   "ShellDescription.laminates: count", d.laminates.size(),
                   "1 (for all elements) or one per element (" + std::to_string(d.elements.size()) + ")");
  require_argument(std::isfinite(d.pressure), "ShellDescription.pressure [Pa]", d.pressure, "a finite number");
  require_argument(d.frame_tolerance > 0.0, "ShellDescription.frame_tolerance", d.frame_tolerance, "> 0");
  require_argument(d.frame_max_iterations > 0, "ShellDescription.frame_max_iterations", d.frame_max_iterations, "> 0");
  coordinate_count = static_cast<Eigen::Index>(coordinates_per_node * node_count);
  connectivity = d.elements;
  pressure = d.pressure;

  Vector3 low = Vector3::Constant(std::numeric_limits<double>::infinity()), high = -low;
  reference_coordinates = VectorX::Zero(coordinate_count);
  for (std::size_t n = 0; n < node_count; ++n) {
    require_argument(d.nodes[n].allFinite(), "ShellDescription.nodes[" + std::to_string(n) + "] [m]", "non-finite",
                     "finite coordinates");
    reference_coordinates.segment<3>(6 * static_cast<Eigen::Index>(n)) = d.nodes[n];
    low = low.cwiseMin(d.nodes[n]);
    high = high.cwiseMax(d.nodes[n]);
  }
  size = (high - low).norm();

  // Elements: geometry, shared references, models.
  constexpr std::size_t unset = std::numeric_limits<std::size_t>::max();
  node_element.assign(node_count, {unset, 0});
  std::map<std::vector<double>, std::size_t> laminate_ids;
  std::map<std::array<long long, 9>, std::shared_ptr<const element::ElementReference>> references;
  const double quantum = 1e-12 * size;
  elements.reserve(connectivity.size());
  geometry.reserve(connectivity.size());
  for (std::size_t e = 0; e < connectivity.size(); ++e) {
    const auto& nodes = connectivity[e];
    const std::string name = detail::element_name(e, nodes);
    std::array<Vector3, 4> p;
    for (int i = 0; i < 4; ++i) {
      require_argument(nodes[i] < node_count, name + ": node index", nodes[i],
                       "a node index below " + std::to_string(node_count));
      for (int j = 0; j < i; ++j)
        require_argument(nodes[i] != nodes[j], name + ": node index", nodes[i], "4 distinct nodes");
      p[i] = d.nodes[nodes[i]];
      if (node_element[nodes[i]].first == unset) node_element[nodes[i]] = {e, i};
    }
    geometry.push_back(element_geometry(p, name));
    const ElementGeometry& g = geometry.back();
    const material::Laminate& laminate = d.laminates[d.laminates.size() == 1 ? 0 : e];
    std::shared_ptr<const element::ElementReference> reference;
    std::array<long long, 9> key{};
    if (d.share_references) {
      key[0] = static_cast<long long>(
          laminate_ids.emplace(detail::laminate_key(laminate), laminate_ids.size()).first->second);
      for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 2; ++k) key[1 + 2 * i + k] = std::llround(g.local_nodes[i][k] / quantum);
      const auto found = references.find(key);
      if (found != references.end()) reference = found->second;
    }
    if (!reference) {
      try {
        reference = element::make_element_reference(g.local_nodes, laminate, d.drilling, d.damping);
      } catch (const ArgumentError& error) {
        throw ArgumentError(name + ": " + error.what());
      } catch (const NumericalError& error) {
        throw NumericalError(name + ": " + error.what());
      }
      ++reference_count;
      if (d.share_references) references.emplace(key, reference);
    }
    element::FloatingFrameModel frame_model;
    frame_model.reference = std::move(reference);
    frame_model.placement = element::ElementPlacement::with_aligned_nodes(g.frame, g.origin);
    frame_model.tolerance = d.frame_tolerance;
    frame_model.max_iterations = d.frame_max_iterations;
    elements.emplace_back(frame_model);

    std::array<Eigen::Index, 24> coordinates;
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 6; ++k) coordinates[6 * i + k] = static_cast<Eigen::Index>(6 * nodes[i] + k);
    element_coordinates.push_back(coordinates);
  }
  for (std::size_t n = 0; n < node_count; ++n)
    require_argument(node_element[n].first != unset, "ShellDescription.nodes[" + std::to_string(n) + "]",
                     "(in no element)", "a node of at least one element (a free node has no stiffness)");

  // The pattern, and where each element entry sits in it.
  {
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(576 * element_coordinates.size());
    for (const auto& c : element_coordinates)
      for (int j = 0; j < 24; ++j)
        for (int i = 0; i < 24; ++i) triplets.emplace_back(static_cast<int>(c[i]), static_cast<int>(c[j]), 0.0);
    pattern.resize(coordinate_count, coordinate_count);
    pattern.setFromTriplets(triplets.begin(), triplets.end());
    pattern.makeCompressed();
  }
  const int* outer = pattern.outerIndexPtr();
  const int* inner = pattern.innerIndexPtr();
  element_entries.resize(element_coordinates.size());
  for (std::size_t e = 0; e < element_coordinates.size(); ++e) {
    const auto& c = element_coordinates[e];
    for (int j = 0; j < 24; ++j)
      for (int i = 0; i < 24; ++i) {
        const int* begin = inner + outer[c[j]];
        const int* end = inner + outer[c[j] + 1];
        const int* at = std::lower_bound(begin, end, static_cast<int>(c[i]));
        assert(at != end && *at == c[i]);
        element_entries[e][i + 24 * j] = static_cast<int>(at - inner);
      }
  }

  // Supports.
  fixed.assign(static_cast<std::size_t>(coordinate_count), false);
  for (std::size_t s = 0; s < d.supports.size(); ++s) {
    const std::string name = "ShellDescription.supports[" + std::to_string(s) + "]";
    require_argument(d.supports[s].node < node_count, name + ".node", d.supports[s].node,
                     "a node index below " + std::to_string(node_count));
    const auto mask = coordinate_mask(d.supports[s].coordinates, name + ".coordinates");
    for (int k = 0; k < 6; ++k)
      if (mask[k]) fixed[6 * d.supports[s].node + k] = true;
  }
  free_index.assign(static_cast<std::size_t>(coordinate_count), -1);
  free_count = 0;
  for (Eigen::Index i = 0; i < coordinate_count; ++i)
    if (!fixed[i]) free_index[i] = free_count++;
  require_argument(free_count > 0, "ShellDescription.supports", "every coordinate fixed", "at least one free coordinate");
  {
    std::vector<Eigen::Triplet<double>> triplets;
    for (Eigen::Index col = 0; col < coordinate_count; ++col)
      for (int k = outer[col]; k < outer[col + 1]; ++k)
        if (free_index[col] >= 0 && free_index[inner[k]] >= 0)
          triplets.emplace_back(static_cast<int>(free_index[inner[k]]), static_cast<int>(free_index[col]),
                                static_cast<double>(k));
    free_pattern.resize(free_count, free_count);
    free_pattern.setFromTriplets(triplets.begin(), triplets.end());
    free_pattern.makeCompressed();
    free_entries.resize(static_cast<std::size_t>(free_pattern.nonZeros()));
    for (Eigen::Index k = 0; k < free_pattern.nonZeros(); ++k)
      free_entries[k] = static_cast<int>(free_pattern.valuePtr()[k]);
    std::fill(free_pattern.valuePtr(), free_pattern.valuePtr() + free_pattern.nonZeros(), 0.0);
  }

  // Loads.
  nodal_forces = VectorX::Zero(coordinate_count);
  nodal_moments.assign(node_count, Vector3::Zero());
  for (std::size_t l = 0; l < d.loads.size(); ++l) {
    const NodalLoad& load = d.loads[l];
    const std::string name = "ShellDescription.loads[" + std::to_string(l) + "]";
    require_argument(load.node < node_count, name + ".node", load.node,
                     "a node index below " + std::to_string(node_count));
    require_argument(load.force.allFinite(), name + ".force [N]", "non-finite", "finite components");
    require_argument(load.moment.allFinite(), name + ".moment [N m]", "non-finite", "finite components");
    nodal_forces.segment<3>(6 * static_cast<Eigen::Index>(load.node)) += load.force;
    nodal_moments[load.node] += load.moment;
  }
  for (std::size_t n = 0; n < node_count; ++n)
    if (nodal_moments[n].squaredNorm() > 0.0) loaded_nodes.push_back(n);
}

// ---- assembly -------------------------------------------------------------------------

/// Evaluates every element at (q, q_dot) (33.3) and assembles k = sum k_e into
/// data.internal_force and M = sum M_e into data.mass; with `tangents` also
/// data.stiffness = sum dk_e/dq and data.damping = sum dk_e/dq_dot (costly: about 80 times
/// an evaluation without tangents). Sets data.q, data.q_dot.
/// \param q absolute coordinates (m, rad), size 6 x nodes; \param q_dot their rates (m/s, rad/s)
/// \throws NumericalError naming the element whose frame solve (33.2) failed
template <ShellElement E>
void assemble_elements(const ShellModel<E>& model, ShellData<E>& data, const VectorX& q, const VectorX& q_dot, bool tangents) {
  require_argument(q.size() == model.coordinate_count && q_dot.size() == model.coordinate_count,
                   "assemble_elements: q, q_dot size", q.size(), std::to_string(model.coordinate_count));
  if (&q != &data.q) data.q = q;
  if (&q_dot != &data.q_dot) data.q_dot = q_dot;
  data.internal_force.setZero();
  const auto zero = [](SparseMatrix& m) { std::fill(m.valuePtr(), m.valuePtr() + m.nonZeros(), 0.0); };
  zero(data.mass);
  if (tangents) {
    zero(data.stiffness);
    zero(data.damping);
  }
  element::Vector24 q_e, q_dot_e;
  for (std::size_t e = 0; e < model.elements.size(); ++e) {
    const auto& c = model.element_coordinates[e];
    for (int k = 0; k < 24; ++k) {
      q_e[k] = q[c[k]];
      q_dot_e[k] = q_dot[c[k]];
    }
    auto& element_data = data.elements[e];
    try {
      E::evaluate(model.elements[e], element_data, q_e, q_dot_e, tangents);
    } catch (const NumericalError& error) {
      throw NumericalError(detail::element_name(e, model.connectivity[e]) + ": " + error.what());
    }
    for (int k = 0; k < 24; ++k) data.internal_force[c[k]] += element_data.force[k];
    const auto& entries = model.element_entries[e];
    const auto add = [&entries](SparseMatrix& global, const element::Matrix24x24& local) {
      double* values = global.valuePtr();
      const double* source = local.data();  // column-major: (i, j) at i + 24 j
      for (int k = 0; k < 576; ++k) values[entries[k]] += source[k];
    };
    add(data.mass, element_data.mass);
    if (tangents) {
      add(data.stiffness, element_data.force_q);
      add(data.damping, element_data.force_qdot);
    }
  }
}

/// The external load Q(q) at load factor 1 into data.external_force: nodal forces, the
/// moments' generalised forces G(pi)^T m and the follower pressure (see the file comment);
/// with `tangents` also dQ/dq into data.load_stiffness.
/// \param q absolute coordinates (m, rad)
template <ShellElement E>
void assemble_external_force(const ShellModel<E>& model, ShellData<E>& data, const VectorX& q, bool tangents) {
  VectorX& f = data.external_force;
  f = model.nodal_forces;
  double* values = data.load_stiffness.valuePtr();
  if (tangents) std::fill(values, values + data.load_stiffness.nonZeros(), 0.0);
  for (const std::size_t n : model.loaded_nodes) {
    const Eigen::Index at = 6 * static_cast<Eigen::Index>(n) + 3;
    const Vector3 angles = q.segment<3>(at);
    const Vector3& m = model.nodal_moments[n];
    f.segment<3>(at) += angular_velocity_matrix_fixed(angles).transpose() * m;
    if (!tangents) continue;
    // d(G^T m)/dpi_k = (dG/dpi_k)^T m; dG/dpi_k is G's rate along pi_dot = e_k.
    const auto [e, place] = model.node_element[n];
    const auto& entries = model.element_entries[e];
    for (int k = 0; k < 3; ++k) {
      const Vector3 column = angular_velocity_matrix_fixed_derivative(angles, Vector3(Vector3::Unit(k))).transpose() * m;
      for (int i = 0; i < 3; ++i) values[entries[(6 * place + 3 + i) + 24 * (6 * place + 3 + k)]] += column[i];
    }
  }
  if (model.pressure == 0.0) return;
  const double share = 0.25 * model.pressure;
  for (std::size_t e = 0; e < model.connectivity.size(); ++e) {
    const auto& c = model.element_coordinates[e];
    std::array<Vector3, 4> r;
    for (int i = 0; i < 4; ++i) r[i] = q.segment<3>(c[6 * i]);
    const Vector3 d1 = r[2] - r[0], d2 = r[3] - r[1];
    const Vector3 force = share * 0.5 * d1.cross(d2);  // p a_e / 4, a_e = 1/2 d1 x d2
    for (int i = 0; i < 4; ++i) f.segment<3>(c[6 * i]) += force;
    if (!tangents) continue;
    // d(d1 x d2) = -skew(d2) d(d1) + skew(d1) d(d2), d1 = r2 - r0, d2 = r3 - r1.
    const std::array<Matrix3, 4> derivative{share * 0.5 * skew(d2), -share * 0.5 * skew(d1), -share * 0.5 * skew(d2),
                                            share * 0.5 * skew(d1)};
    const auto& entries = model.element_entries[e];
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        for (int j = 0; j < 3; ++j)
          for (int i = 0; i < 3; ++i) values[entries[(6 * a + i) + 24 * (6 * b + j)]] += derivative[b](i, j);
  }
}

/// The static residual r(q) = k(q, 0) - lambda Q(q) into data.residual (all coordinates; at
/// the fixed ones it is the support reaction), and with `tangents` dr/dq = sum dk_e/dq -
/// lambda dQ/dq into data.tangent.
/// \param q absolute coordinates (m, rad); \param load_factor lambda [-]
/// \return data.residual
template <ShellElement E>
const VectorX& assemble_residual(const ShellModel<E>& model, ShellData<E>& data, const VectorX& q, double load_factor,
                                 bool tangents) {
  data.q_dot.setZero();
  assemble_elements(model, data, q, data.q_dot, tangents);
  assemble_external_force(model, data, q, tangents);
  data.residual = data.internal_force - load_factor * data.external_force;
  if (tangents) {
    const double* k = data.stiffness.valuePtr();
    const double* l = data.load_stiffness.valuePtr();
    double* t = data.tangent.valuePtr();
    for (Eigen::Index i = 0; i < data.tangent.nonZeros(); ++i) t[i] = k[i] - load_factor * l[i];
  }
  return data.residual;
}

/// Node displacements of a state: per node (u_x, u_y, u_z, r_x, r_y, r_z) with u = r - r_ref
/// [m] and r the rotation vector of the node [rad] (rotation_vector(); angle in [0, pi]).
/// \param q absolute coordinates (m, rad)
template <ShellElement E>
std::vector<Vector6> node_displacements(const ShellModel<E>& model, const VectorX& q) {
  std::vector<Vector6> out(model.node_count);
  for (std::size_t n = 0; n < model.node_count; ++n) {
    const Eigen::Index at = 6 * static_cast<Eigen::Index>(n);
    out[n].head<3>() = q.segment<3>(at) - model.reference_coordinates.template segment<3>(at);
    out[n].tail<3>() = rotation_vector(Vector3(q.segment<3>(at + 3)));
  }
  return out;
}

/// Node displacements of a linear solution u (q = q_ref + u): per node (u, angle increments),
/// which are the linearised rotation vector because G(0) = I.
template <ShellElement E>
std::vector<Vector6> linear_node_displacements(const ShellModel<E>& model, const VectorX& u) {
  std::vector<Vector6> out(model.node_count);
  for (std::size_t n = 0; n < model.node_count; ++n) out[n] = u.segment<6>(6 * static_cast<Eigen::Index>(n));
  return out;
}

// ---- solves ---------------------------------------------------------------------------

namespace detail {

using SparseLU = Eigen::SparseLU<SparseMatrix, Eigen::COLAMDOrdering<int>>;

/// Factorises the free block of `full` (pattern analysed by the caller).
template <ShellElement E>
void factorise_free_block(const ShellModel<E>& model, const SparseMatrix& full, SparseMatrix& block, SparseLU& solver,
                          const std::string& where) {
  free_block(model, full, block);
  solver.factorize(block);
  if (solver.info() != Eigen::Success)
    throw NumericalError(where + ": the tangent on the free coordinates is singular (" + solver.lastErrorMessage() +
                         "); is the structure supported against every rigid motion?");
}

} // namespace detail

/// Linear statics at the reference state: K(q_ref) u = Q(q_ref) on the free coordinates,
/// u = 0 on the fixed ones, K = sum dk_e/dq at q_ref, q_dot = 0 (Eigen::SparseLU).
/// \return data.linear_displacement: u over all coordinates (positions m, angles rad)
/// \throws NumericalError when K is singular on the free coordinates
template <ShellElement E>
const VectorX& linear_static(const ShellModel<E>& model, ShellData<E>& data) {
  assemble_residual(model, data, model.reference_coordinates, 0.0, true);
  SparseMatrix block;
  detail::SparseLU solver;
  solver.analyzePattern(model.free_pattern);
  detail::factorise_free_block(model, data.stiffness, block, solver, "linear_static");
  const VectorX rhs = detail::free_part(model, VectorX(data.external_force - data.internal_force));
  const VectorX u = solver.solve(rhs);
  if (!u.allFinite()) throw NumericalError("linear_static: non-finite solution (singular stiffness?)");
  data.linear_displacement.setZero();
  for (Eigen::Index i = 0; i < model.coordinate_count; ++i)
    if (model.free_index[i] >= 0) data.linear_displacement[i] = u[model.free_index[i]];
  return data.linear_displacement;
}

/// Geometrically nonlinear statics: for lambda = 1/n, 2/n, ..., 1 solves r(q) = k(q, 0) -
/// lambda Q(q) = 0 on the free coordinates by Newton (tangent dr/dq, Eigen::SparseLU, pattern
/// analysed once), starting each increment from the last converged state; converged when
/// both the residual and the last step are within the tolerances of NewtonOptions (at least
/// one Newton step per increment).
/// \param observer called after every converged increment (progress reports)
/// \return data.increments: every converged increment; data.q is the final state
/// \throws NumericalError naming the increment, the iteration, the residual norm and the
///         cause (no convergence, singular tangent, an element's frame solve); data.q,
///         data.residual and data.increments then hold the last converged state
template <ShellElement E>
const std::vector<LoadIncrement>& nonlinear_static(const ShellModel<E>& model, ShellData<E>& data,
                                                   const NewtonOptions& options = {},
                                                   const std::function<void(const LoadIncrement&)>& observer = {}) {
  require_argument(options.increments >= 1, "NewtonOptions.increments", options.increments, ">= 1");
  require_argument(options.max_iterations >= 1, "NewtonOptions.max_iterations", options.max_iterations, ">= 1");
  require_argument(options.residual_tolerance > 0.0, "NewtonOptions.residual_tolerance", options.residual_tolerance, "> 0");
  require_argument(options.increment_tolerance > 0.0, "NewtonOptions.increment_tolerance", options.increment_tolerance,
                   "> 0");
  data.increments.clear();
  VectorX converged = model.reference_coordinates;
  double converged_factor = 0.0;
  SparseMatrix block;
  detail::SparseLU solver;
  solver.analyzePattern(model.free_pattern);
  double largest_position = 0.0;
  for (std::size_t n = 0; n < model.node_count; ++n)
    largest_position =
        std::max(largest_position, model.reference_coordinates.template segment<3>(6 * static_cast<Eigen::Index>(n)).norm());
  largest_position += model.size;  // the structure may move by about its size
  double residual_floor = -1.0;     // from the first tangent: 4 eps max |K_ii| max |r|

  for (int increment = 1; increment <= options.increments; ++increment) {
    const double lambda = static_cast<double>(increment) / options.increments;
    VectorX q = converged;
    int iteration = 0;
    double residual_norm = std::numeric_limits<double>::quiet_NaN();
    const auto fail = [&](const std::string& cause) {
      data.q = converged;
      try {
        assemble_residual(model, data, converged, converged_factor, false);
      } catch (const Error&) {
        // the converged state was evaluated before; keep data.q at least
      }
      std::ostringstream message;
      message << "nonlinear_static: increment " << increment << " of " << options.increments << " (load factor "
              << lambda << "), Newton iteration " << iteration << ": " << cause << "; residual norm " << residual_norm
              << " (max over the free coordinates, N or N m); the last converged state (load factor "
              << converged_factor << ", " << data.increments.size() << " increments) is kept in data.q";
      throw NumericalError(message.str());
    };
    const auto converged_now = [&](const VectorX& step) {
      const double scale = std::max(detail::max_norm(lambda * data.external_force), detail::max_norm(data.internal_force));
      if (!(residual_norm <= std::max(options.residual_tolerance * scale, residual_floor))) return false;
      for (Eigen::Index i = 0; i < step.size(); ++i) {
        const bool angle = (i % 6) >= 3;
        const double limit = options.increment_tolerance * (angle ? 1.0 : model.size);
        if (!(std::abs(step[i]) <= limit)) return false;
      }
      return true;
    };
    try {
      assemble_residual(model, data, q, lambda, true);
      if (residual_floor < 0.0) {
        double largest_diagonal = 0.0;
        for (Eigen::Index i = 0; i < model.coordinate_count; ++i)
          largest_diagonal = std::max(largest_diagonal, std::abs(data.stiffness.coeff(i, i)));
        residual_floor = 4.0 * std::numeric_limits<double>::epsilon() * largest_diagonal * largest_position;
      }
      residual_norm = detail::max_norm(detail::free_part(model, data.residual));
      bool done = false;  // at least one Newton step: a residual below the floor may still be the whole load
      while (!done) {
        if (iteration == options.max_iterations)
          fail("no convergence in " + std::to_string(options.max_iterations) + " iterations");
        ++iteration;
        detail::factorise_free_block(model, data.tangent, block, solver, "nonlinear_static");
        const VectorX step_free = solver.solve(VectorX(-detail::free_part(model, data.residual)));
        if (!step_free.allFinite()) fail("non-finite Newton step");
        VectorX step = VectorX::Zero(model.coordinate_count);
        for (Eigen::Index i = 0; i < model.coordinate_count; ++i)
          if (model.free_index[i] >= 0) step[i] = step_free[model.free_index[i]];
        q += step;
        assemble_residual(model, data, q, lambda, false);
        residual_norm = detail::max_norm(detail::free_part(model, data.residual));
        if (!std::isfinite(residual_norm)) fail("non-finite residual");
        done = converged_now(step);
        if (!done) assemble_residual(model, data, q, lambda, true);
      }
    } catch (const NumericalError& error) {
      const std::string what = error.what();
      if (what.rfind("nonlinear_static: increment", 0) == 0) throw;
      fail(what);
    }
    converged = q;
    converged_factor = lambda;
    LoadIncrement record;
    record.increment = increment;
    record.load_factor = lambda;
    record.iterations = iteration;
    record.residual_norm = residual_norm;
    record.coordinates = q;
    record.displacements = node_displacements(model, q);
    data.increments.push_back(std::move(record));
    if (observer) observer(data.increments.back());
  }
  return data.increments;
}

/// The lowest natural frequencies at the reference state (q_ref, q_dot = 0): K x = omega^2 M
/// x on the free coordinates with K = sum dk_e/dq (symmetrised, 1/2 (K + K^T): the automatic
/// derivatives are symmetric only to round-off) and M = sum M_e; loads and damping play no
/// part. Solved by solve::natural_modes (solve/modal.hpp): Spectra's shift-invert Lanczos,
/// the shift chosen there when options.shift is NaN (see ModalOptions::shift).
/// \return data.modes: omega^2 ascending, frequencies in Hz, M-normalised shapes over all
///         coordinates (fixed ones 0), each with its largest entry positive
/// \throws ArgumentError on a bad count; NumericalError when Spectra does not converge
template <ShellElement E>
const ModalResult& natural_frequencies(const ShellModel<E>& model, ShellData<E>& data, const ModalOptions& options = {}) {
  require_argument(options.count >= 1 && options.count < model.free_count, "ModalOptions.count", options.count,
                   "1 <= count < free coordinates (" + std::to_string(model.free_count) + ")");
  assemble_residual(model, data, model.reference_coordinates, 0.0, true);
  SparseMatrix k, m;
  detail::free_block(model, data.stiffness, k);
  detail::free_block(model, data.mass, m);
  solve::NaturalModeOptions modal;
  modal.count = options.count;
  modal.shift = options.shift;
  modal.max_iterations = options.max_iterations;
  modal.tolerance = options.tolerance;
  modal.method = solve::EigenMethod::shift_invert_lanczos;
  const solve::NaturalModes modes = solve::natural_modes(k, m, modal);
  ModalResult& out = data.modes;
  out.shift = modes.shift;
  out.operations = modes.operations;
  out.eigenvalues = modes.eigenvalues;
  out.frequencies_hz = modes.frequencies_hz;
  out.shapes = MatrixX::Zero(model.coordinate_count, modes.eigenvalues.size());
  for (Eigen::Index j = 0; j < modes.eigenvalues.size(); ++j)
    for (Eigen::Index i = 0; i < model.coordinate_count; ++i)
      if (model.free_index[i] >= 0) out.shapes(i, j) = modes.shapes(model.free_index[i], j);
  return out;
}

} // namespace fetire::shell
