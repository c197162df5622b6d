#include "fetire/tire/shell_properties.hpp"

#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>

#include "fetire/io/tire_file.hpp"
#include "fetire/io/vtk.hpp"

using namespace fetire;

namespace {
const std::string bundled_tire = std::string(FETIRE_DATA_DIR) + "/tires/195_70R15.json";
}

TEST_CASE("the bundled 195/70 R15 tire has a realistic mass (7-10 kg) and geometry", "[tire][fast]") {
  const auto tire = io::read_tire_file(bundled_tire);
  const auto mesh = tire_mesh(tire);
  const auto laminates = zone_laminates(tire);
  const double mass = shell_mass(mesh, laminates);
  CHECK(mass > 7.0);
  CHECK(mass < 10.0);
  // Section width 195 mm: the shell's widest point plus the sidewall stack outside it.
  double widest = 0.0, outermost = 0.0, innermost = 1.0;
  for (const auto& p : mesh.profile.points) {
    widest = std::max(widest, std::abs(p[mesh::axial]));
    outermost = std::max(outermost, p[mesh::radial]);
    innermost = std::min(innermost, p[mesh::radial]);
  }
  const std::size_t sidewall = tire.zone_index("sidewall");
  const double outside = laminates[sidewall].thickness -
                         std::get<material::LayerStack>(tire.zones[sidewall].material).reference_from_inner_face;
  CHECK(2.0 * (widest + outside) == Approx(0.195).epsilon(0.03));
  // Rim 15 in: beads just above the 190.5 mm bead seat; tread outside the crown.
  CHECK(innermost > 0.1905);
  CHECK(innermost < 0.21);
  CHECK(tire.tread.overall_diameter / 2.0 - outermost == Approx(0.012).margin(0.003));
}

TEST_CASE("the tire stacks are unsymmetric (B != 0) with positive definite A and D", "[tire][fast]") {
  const auto tire = io::read_tire_file(bundled_tire);
  const auto laminates = zone_laminates(tire);
  for (std::size_t z = 0; z < laminates.size(); ++z) {
    INFO("zone " << tire.zones[z].name);
    const auto& l = laminates[z];
    CHECK(l.B.norm() > 1e-3 * std::sqrt(l.A.norm() * l.D.norm()));
    CHECK(Eigen::SelfAdjointEigenSolver<Matrix3>(l.A).eigenvalues().minCoeff() > 0.0);
    CHECK(Eigen::SelfAdjointEigenSolver<Matrix3>(l.D).eigenvalues().minCoeff() > 0.0);
  }
}

TEST_CASE("the ParaView file of the mesh reads back with its counts and fields", "[io][fast]") {
  const auto tire = io::read_tire_file(bundled_tire);
  const auto mesh = tire_mesh(tire);
  const std::string path = std::string(FETIRE_TEST_OUTPUT_DIR) + "/195_70R15.vtu";
  io::write_vtu(path, mesh);
  const auto vtu = io::read_vtu(path);
  CHECK(vtu.point_count == mesh.node_count());
  CHECK(vtu.cell_count == mesh.element_count());
  CHECK(vtu.points.size() == 3 * mesh.node_count());
  CHECK(vtu.arrays.at("connectivity").size() == 4 * mesh.element_count());
  CHECK(vtu.arrays.at("zone").size() == mesh.element_count());
  CHECK(vtu.arrays.at("fixed").size() == mesh.node_count());
  double fixed = 0.0;
  for (double f : vtu.arrays.at("fixed")) fixed += f;
  CHECK(fixed == Approx(2.0 * static_cast<double>(mesh.section_count)));
  CHECK(vtu.points[3 * 5 + 1] == Approx(mesh.node_positions[5].y()));
  const double crown = static_cast<double>(tire.zone_index("crown"));
  CHECK(vtu.arrays.at("zone")[mesh.element_index(3, mesh.segment_count / 2)] == Approx(crown));
}

TEST_CASE("node displacements: a free node's first three coordinates, zero at the beads", "[io][fast]") {
  const auto mesh = tire_mesh(io::read_tire_file(bundled_tire));
  VectorX q = VectorX::LinSpaced(static_cast<Eigen::Index>(mesh.coordinate_count), 1.0,
                                 static_cast<double>(mesh.coordinate_count));
  const std::vector<Vector3> u = io::node_displacements(mesh, q);
  REQUIRE(u.size() == mesh.node_count());
  for (std::size_t node = 0; node < mesh.node_count(); ++node) {
    if (mesh.is_fixed(node)) {
      CHECK(u[node].isZero());
    } else {
      const auto first = static_cast<Eigen::Index>(mesh.node_first_coordinate[node]);
      CHECK(u[node] == Vector3(q[first], q[first + 1], q[first + 2]));
    }
  }
  CHECK_THROWS_AS(io::node_displacements(mesh, VectorX::Zero(5)), ArgumentError);
}
