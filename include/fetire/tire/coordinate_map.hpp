#pragma once
/// \file
/// The tire's coordinate map: for each element, the wheel coordinate that each of its 30
/// generalised slots reads (6 per node, then the rim's 6); the sparse pattern of the wheel's
/// Jacobians that follows (every pair of an element's slots); and where each element's and
/// each node's entries sit in that pattern's values. The full model (reduction/full.hpp)
/// builds it from the mesh's node coordinates (mesh/tire_mesh.hpp, node_first_coordinate):
/// a free node owns six coordinates, a bead node none. This is the one place that a
/// reduction replaces (the reduced models map q_wheel = q_ref + T (q - q_ref), 33.8-33.9).

#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

#include "fetire/core/sparse.hpp"
#include "fetire/mesh/tire_mesh.hpp"

namespace fetire::tire {

/// Which coordinates an element's and a node's slots read, and the Jacobians' pattern.
struct CoordinateMap {
  /// Global coordinate of each of an element's 30 generalised slots (6 per node, then the
  /// rim's 6), -1 where a bead node has none.
  std::vector<std::array<int, 30>> element_coordinates;
  /// Index into the values of `pattern` of entry (slot a, slot b) = [a + 30 b], -1 if none.
  std::vector<std::array<int, 900>> element_entries;
  /// For each node, the entries of its 12 slots (own 6, rim 6): [a + 12 b], -1 if none.
  std::vector<std::array<int, 144>> node_entries;
  SparseMatrix pattern;  ///< the structure of dF/dq, dF/dq_dot and M (values zero)
};

namespace detail {

/// Index of entry (row, column) in the values of a compressed column-major matrix, -1 if absent.
inline int entry_index(const SparseMatrix& m, int row, int column) {
  const int* begin = m.innerIndexPtr() + m.outerIndexPtr()[column];
  const int* end = m.innerIndexPtr() + m.outerIndexPtr()[column + 1];
  const int* it = std::lower_bound(begin, end, row);
  return (it != end && *it == row) ? static_cast<int>(it - m.innerIndexPtr()) : -1;
}

} // namespace detail

/// The coordinate map of the full model: every free node's six coordinates, the rim's six last.
inline CoordinateMap full_coordinate_map(const mesh::TireMesh& mesh) {
  CoordinateMap map;
  const int rim = static_cast<int>(mesh.rim_first_coordinate);
  map.element_coordinates.resize(mesh.element_count());
  std::vector<Eigen::Triplet<double, int>> triplets;
  triplets.reserve(mesh.element_count() * 900);
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    auto& slots = map.element_coordinates[e];
    for (int a = 0; a < 4; ++a) {
      const std::ptrdiff_t first = mesh.node_first_coordinate[mesh.elements[e][a]];
      for (int k = 0; k < 6; ++k) slots[6 * a + k] = first == mesh::no_coordinate ? -1 : static_cast<int>(first) + k;
    }
    for (int k = 0; k < 6; ++k) slots[24 + k] = rim + k;
    for (int b = 0; b < 30; ++b)
      for (int a = 0; a < 30; ++a)
        if (slots[a] >= 0 && slots[b] >= 0) triplets.emplace_back(slots[a], slots[b], 0.0);
  }
  const int n = static_cast<int>(mesh.coordinate_count);
  map.pattern.resize(n, n);
  map.pattern.setFromTriplets(triplets.begin(), triplets.end());
  map.pattern.makeCompressed();
  map.pattern.coeffs().setZero();

  map.element_entries.resize(mesh.element_count());
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const auto& slots = map.element_coordinates[e];
    for (int b = 0; b < 30; ++b)
      for (int a = 0; a < 30; ++a)
        map.element_entries[e][a + 30 * b] =
            (slots[a] >= 0 && slots[b] >= 0) ? detail::entry_index(map.pattern, slots[a], slots[b]) : -1;
  }
  map.node_entries.resize(mesh.node_count());
  for (std::size_t node = 0; node < mesh.node_count(); ++node) {
    std::array<int, 12> slots;
    const std::ptrdiff_t first = mesh.node_first_coordinate[node];
    for (int k = 0; k < 6; ++k) {
      slots[k] = first == mesh::no_coordinate ? -1 : static_cast<int>(first) + k;
      slots[6 + k] = rim + k;
    }
    for (int b = 0; b < 12; ++b)
      for (int a = 0; a < 12; ++a)
        map.node_entries[node][a + 12 * b] =
            (slots[a] >= 0 && slots[b] >= 0) ? detail::entry_index(map.pattern, slots[a], slots[b]) : -1;
  }
  return map;
}

} // namespace fetire::tire
