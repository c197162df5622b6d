// fetire info: the summary of a tire file (mesh, DOF, masses, the section properties of every
// material zone) and, with --vtu, a ParaView file of its mesh. Its own unit, so that the
// program's option parsing (fetire.cpp) does not compile the material's checks.

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <string>
#include <variant>

#include "fetire/io/tire_file.hpp"
#include "fetire/io/vtk.hpp"
#include "fetire/material/laminate.hpp"
#include "fetire/material/zone_material.hpp"
#include "fetire/tire/shell_properties.hpp"

#include "commands.hpp"

namespace {

void print_matrix(std::ostream& out, const std::string& name, const std::string& unit, const Eigen::MatrixXd& m) {
  out << "    " << name << " [" << unit << "]\n";
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    out << "      ";
    for (Eigen::Index j = 0; j < m.cols(); ++j) out << std::setw(13) << std::scientific << std::setprecision(4) << m(i, j);
    out << '\n';
  }
  out << std::defaultfloat;
}

} // namespace

namespace fetire::cli {

int run_info(const std::string& tire_file, const std::string& vtu_file) {
  using namespace fetire;
  const TireDescription tire = io::read_tire_file(tire_file);
  const mesh::TireMesh mesh = tire_mesh(tire);
  const auto laminates = zone_laminates(tire);
  const auto masses = zone_masses(mesh, laminates);
  std::cout << std::setprecision(6);

  std::cout << "tire: " << tire.name << "\n  file: " << tire_file << "\n"
            << "  inflation pressure: " << tire.inflation_pressure / 1e5 << " bar\n"
            << "  overall diameter: " << tire.tread.overall_diameter * 1e3 << " mm\n\n";

  double shortest = 1e300, longest = 0.0;
  for (std::size_t j = 0; j < mesh.segment_count; ++j) {
    const double length = (mesh.profile.points[j + 1] - mesh.profile.points[j]).norm();
    shortest = std::min(shortest, length);
    longest = std::max(longest, length);
  }
  std::size_t fixed = 0;
  for (std::size_t n = 0; n < mesh.node_count(); ++n) fixed += mesh.is_fixed(n) ? 1 : 0;
  std::cout << "mesh (33.2.4):\n"
            << "  profile segments n_s = " << mesh.segment_count << ", sections n_alpha = " << mesh.section_count << "\n"
            << "  nodes: " << mesh.node_count() << " (" << mesh.node_count() - fixed << " free, " << fixed
            << " bead nodes fixed to the rim)\n"
            << "  elements: " << mesh.element_count() << " flat isosceles trapezoids\n"
            << "  coordinates (DOF): " << mesh.coordinate_count << " = 6 (n_s - 1) n_alpha + 6, rim coordinates "
            << mesh.rim_first_coordinate << ".." << mesh.coordinate_count - 1 << " last\n"
            << "  profile length: " << mesh::polyline_length(mesh.profile.points) * 1e3 << " mm, segments "
            << shortest * 1e3 << " to " << longest * 1e3 << " mm\n"
            << "  shell area: " << mesh_area(mesh) << " m^2 (surface of revolution "
            << mesh::revolved_area(mesh.profile.points) << " m^2)\n\n";

  const double shell = shell_mass(mesh, laminates);
  std::cout << "masses:\n";
  for (std::size_t z = 0; z < tire.zones.size(); ++z)
    std::cout << "  zone " << std::left << std::setw(10) << tire.zones[z].name << std::right << masses[z] << " kg ("
              << laminates[z].mass_per_area << " kg/m^2)\n";
  std::cout << "  tire (shell): " << shell << " kg\n  rim: " << tire.rim.mass << " kg\n"
            << "  wheel: " << shell + tire.rim.mass << " kg\n\n";

  std::cout << "material zones: A, B, D about the reference surface (Voigt xx, yy, xy; x circumferential, "
               "y along the profile)\n";
  for (std::size_t z = 0; z < tire.zones.size(); ++z) {
    const auto& zone = tire.zones[z];
    const auto& l = laminates[z];
    if (const auto* stack = std::get_if<material::LayerStack>(&zone.material)) {
      std::cout << "  zone " << zone.name << ": " << stack->layers.size() << " layers, thickness " << l.thickness * 1e3
                << " mm, reference " << stack->reference_from_inner_face * 1e3 << " mm from the inner face\n";
      for (const auto& layer : stack->layers) std::cout << "    - " << material::layer_name(layer) << ", "
                                                        << material::layer_thickness(layer) * 1e3 << " mm\n";
    } else {
      std::cout << "  zone " << zone.name << ": given section stiffness, thickness " << l.thickness * 1e3 << " mm\n";
    }
    print_matrix(std::cout, "A", "N/m", l.A);
    print_matrix(std::cout, "B", "N", l.B);
    print_matrix(std::cout, "D", "N m", l.D);
    print_matrix(std::cout, "transverse shear", "N/m", l.transverse_shear);
    std::cout << "    mass " << l.mass_per_area << " kg/m^2, first moment " << l.first_mass_moment_per_area
              << " kg/m, rotary inertia " << l.rotary_inertia_per_area << " kg\n";
  }

  if (!vtu_file.empty()) {
    io::write_vtu(vtu_file, mesh);
    std::cout << "\nParaView file of the mesh: " << vtu_file << "\n";
  }
  return 0;
}

} // namespace fetire::cli
