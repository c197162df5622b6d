#pragma once
/// \file
/// ParaView export: the tire mesh as a VTK XML UnstructuredGrid (.vtu, ASCII), with the
/// material zone and profile segment per element and the bead (fixed) flag and section per
/// node; and a small reader of such files' counts and arrays, for tests and tools.

#include <cstddef>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "fetire/core/error.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/mesh/tire_mesh.hpp"

namespace fetire::io {

namespace detail {
inline void write_int_array(std::ostream& out, const std::string& name, const std::vector<long long>& values) {
  out << "        <DataArray type=\"Int32\" Name=\"" << name << "\" format=\"ascii\">\n          ";
  for (std::size_t k = 0; k < values.size(); ++k) out << values[k] << ((k + 1) % 20 == 0 ? "\n          " : " ");
  out << "\n        </DataArray>\n";
}

/// A Float64 DataArray of `components` numbers per tuple, one tuple a line, in the
/// stream's precision.
inline void write_float_array(std::ostream& out, const std::string& name, const std::vector<double>& values,
                              int components = 1) {
  out << "        <DataArray type=\"Float64\" Name=\"" << name << "\" NumberOfComponents=\"" << components
      << "\" format=\"ascii\">\n";
  for (std::size_t k = 0; k < values.size(); ++k)
    out << (k % static_cast<std::size_t>(components) == 0 ? "          " : " ") << values[k]
        << ((k + 1) % static_cast<std::size_t>(components) == 0 ? "\n" : "");
  out << "        </DataArray>\n";
}
} // namespace detail

/// Writes the undeformed mesh to `file` (.vtu). Positions are rim-frame, m.
/// \param displacements optional node displacements (rim frame, m), written as a point vector.
inline void write_vtu(const std::string& file, const mesh::TireMesh& mesh,
                      const std::vector<Vector3>& displacements = {}) {
  require_argument(displacements.empty() || displacements.size() == mesh.node_count(), "displacement count",
                   displacements.size(), "0 or the node count " + std::to_string(mesh.node_count()));
  std::ofstream out(file);
  if (!out) throw FileError(file, "(file)", "'" + file + "'", "a writable file");
  out << std::setprecision(12);
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <UnstructuredGrid>\n"
      << "    <Piece NumberOfPoints=\"" << mesh.node_count() << "\" NumberOfCells=\"" << mesh.element_count() << "\">\n";
  out << "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& p : mesh.node_positions) out << "          " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  out << "        </DataArray>\n      </Points>\n";

  out << "      <Cells>\n";
  std::vector<long long> connectivity, offsets, types;
  for (const auto& element : mesh.elements) {
    for (auto node : element) connectivity.push_back(static_cast<long long>(node));
    offsets.push_back(static_cast<long long>(connectivity.size()));
    types.push_back(9); // VTK_QUAD
  }
  detail::write_int_array(out, "connectivity", connectivity);
  detail::write_int_array(out, "offsets", offsets);
  out << "        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n          ";
  for (std::size_t k = 0; k < types.size(); ++k) out << types[k] << ((k + 1) % 20 == 0 ? "\n          " : " ");
  out << "\n        </DataArray>\n      </Cells>\n";

  out << "      <CellData Scalars=\"zone\">\n";
  std::vector<long long> zone, segment;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    zone.push_back(static_cast<long long>(mesh.element_zone[e]));
    segment.push_back(static_cast<long long>(mesh.element_segment(e)));
  }
  detail::write_int_array(out, "zone", zone);
  detail::write_int_array(out, "segment", segment);
  out << "      </CellData>\n";

  out << "      <PointData Scalars=\"fixed\">\n";
  std::vector<long long> fixed, section;
  for (std::size_t n = 0; n < mesh.node_count(); ++n) {
    fixed.push_back(mesh.is_fixed(n) ? 1 : 0);
    section.push_back(static_cast<long long>(n / (mesh.segment_count + 1)));
  }
  detail::write_int_array(out, "fixed", fixed);
  detail::write_int_array(out, "section", section);
  if (!displacements.empty()) {
    out << "        <DataArray type=\"Float64\" Name=\"displacement\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const auto& u : displacements) out << "          " << u.x() << ' ' << u.y() << ' ' << u.z() << '\n';
    out << "        </DataArray>\n";
  }
  out << "      </PointData>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n";
  if (!out) throw FileError(file, "(file)", "'" + file + "'", "a file that can be written completely");
}

/// The nodes' displacements Delta r in the rim frame (33.2.2) from all wheel coordinates
/// `wheel_q` (the mesh's coordinate numbering; bead nodes, fixed to the rim, get zero): with
/// write_vtu, the deformed tire as seen from the rim.
/// \throws ArgumentError if `wheel_q` does not have the mesh's coordinate count
inline std::vector<Vector3> node_displacements(const mesh::TireMesh& mesh, const VectorX& wheel_q) {
  require_argument(static_cast<std::size_t>(wheel_q.size()) == mesh.coordinate_count, "wheel coordinate count",
                   wheel_q.size(), std::to_string(mesh.coordinate_count) + " (the mesh's)");
  std::vector<Vector3> displacements(mesh.node_count(), Vector3::Zero());
  for (std::size_t node = 0; node < mesh.node_count(); ++node) {
    const std::ptrdiff_t first = mesh.node_first_coordinate[node];
    if (first != mesh::no_coordinate) displacements[node] = wheel_q.segment<3>(first);
  }
  return displacements;
}

/// What a .vtu file holds: its counts and every named DataArray's values (as doubles).
struct VtuContents {
  std::size_t point_count = 0;
  std::size_t cell_count = 0;
  std::vector<double> points;                         ///< 3 per point
  std::map<std::string, std::vector<double>> arrays;  ///< by Name attribute
};

/// Reads back an ASCII .vtu file written by write_vtu (or any ASCII one-piece file).
inline VtuContents read_vtu(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw FileError(file, "(file)", "'" + file + "'", "a readable .vtu file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  auto attribute = [&](const std::string& tag, std::size_t from, const std::string& name) -> std::string {
    const std::size_t end = text.find('>', from);
    const std::size_t at = text.find(name + "=\"", from);
    if (at == std::string::npos || at > end) throw FileError(file, tag + "." + name, "(missing)", "the attribute " + name);
    const std::size_t start = at + name.size() + 2;
    return text.substr(start, text.find('"', start) - start);
  };
  VtuContents contents;
  const std::size_t piece = text.find("<Piece");
  if (piece == std::string::npos) throw FileError(file, "Piece", "(missing)", "a <Piece> element");
  contents.point_count = std::stoul(attribute("Piece", piece, "NumberOfPoints"));
  contents.cell_count = std::stoul(attribute("Piece", piece, "NumberOfCells"));
  std::size_t at = 0;
  bool in_points = false;
  while ((at = text.find("<DataArray", at)) != std::string::npos) {
    const std::size_t open_end = text.find('>', at);
    const std::size_t close = text.find("</DataArray>", open_end);
    if (open_end == std::string::npos || close == std::string::npos)
      throw FileError(file, "DataArray", "(unterminated)", "a closed <DataArray> element");
    std::istringstream values(text.substr(open_end + 1, close - open_end - 1));
    std::vector<double> data;
    for (double x; values >> x;) data.push_back(x);
    const std::size_t points_tag = text.rfind("<Points>", at);
    const std::size_t points_close = text.rfind("</Points>", at);
    in_points = points_tag != std::string::npos && (points_close == std::string::npos || points_close < points_tag);
    const std::string header = text.substr(at, open_end - at);
    if (in_points && header.find("Name=") == std::string::npos) contents.points = std::move(data);
    else contents.arrays[attribute("DataArray", at, "Name")] = std::move(data);
    at = close;
  }
  return contents;
}

} // namespace fetire::io
