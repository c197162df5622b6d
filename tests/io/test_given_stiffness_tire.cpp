// A tire file whose every zone is a given stiffness (`section_stiffness`) equal to the laminate
// of the bundled tire's layer stacks gives the same tire: the same masses, and the same mass
// matrix, residual and Jacobians at a deformed, moving state. The tire models come from the
// explicit instances (instances/, FETIRE_EXTERN_TEMPLATES): this file compiles no element code.
#include "fetire/io/tire_file.hpp"

#include <catch2/catch.hpp>

#include <fstream>
#include <random>
#include <string>
#include <variant>

#include "fetire/element/craig_bampton.hpp"
#include "fetire/material/given_stiffness.hpp"
#include "fetire/tire/assembly.hpp"
#include "fetire/tire/shell_properties.hpp"
#include "fetire/tire/tire_model.hpp"

using namespace fetire;
using nlohmann::json;
using Element = element::CraigBamptonTrapezoid;

namespace {

const std::string bundled_tire = std::string(FETIRE_DATA_DIR) + "/tires/195_70R15.json";

/// The bundled tire file with every zone's layer stack replaced by `section_stiffness` holding
/// that zone's laminate, written to a file of its own; `scale_d` multiplies one zone's D.
std::string given_stiffness_file(const std::string& name, const std::string& scaled_zone = "", double scale_d = 1.0) {
  const TireDescription layered = io::read_tire_file(bundled_tire);
  const auto laminates = zone_laminates(layered);
  json document = io::parse_json_file(bundled_tire);
  for (std::size_t z = 0; z < layered.zones.size(); ++z) {
    material::GivenStiffness given = material::given_stiffness(laminates[z]);
    if (layered.zones[z].name == scaled_zone) given.D *= scale_d;
    document["zones"][layered.zones[z].name] = {{"section_stiffness", io::section_stiffness_json(given)}};
  }
  const std::string path = std::string(FETIRE_TEST_OUTPUT_DIR) + "/given_stiffness_" + name + ".json";
  std::ofstream(path) << document.dump(1);
  return path;
}

/// The coarse mesh of tests/tire/test_tire.cpp (8 x 12: 510 coordinates).
TireDescription coarse(TireDescription tire) {
  tire.mesh.segments = 8;
  tire.mesh.sections = 12;
  return tire;
}

/// The evaluated equations of a tire at one deformed, moving state (relative displacements
/// ~1 mm and angles ~0.01 rad, rates ~0.1 m/s and ~1 rad/s, the rim displaced, turned and
/// spinning at 30 rad/s, an acceleration of every coordinate).
struct Evaluated {
  double shell_mass;
  std::vector<double> node_mass;
  VectorX residual;
  Eigen::MatrixXd mass, jacobian_q, jacobian_qdot;
};

Evaluated evaluate(const TireDescription& description) {
  const auto model = tire::make_tire_model<Element>(description);
  tire::TireData<Element> data(model);
  std::mt19937 generator(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  VectorX q = tire::undeformed_coordinates(model, Vector3(0.3, 0.1, 0.35), Vector3(0.04, 0.7, -0.1));
  for (int k = 0; k < model.rim_first(); ++k) q[k] = unit(generator) * ((k % 6) < 3 ? 1e-3 : 1e-2);
  VectorX q_dot(q.size()), q_ddot(q.size());
  for (Eigen::Index k = 0; k < q.size(); ++k) {
    q_dot[k] = unit(generator) * ((k % 6) < 3 ? 0.1 : 1.0);
    q_ddot[k] = unit(generator) * ((k % 6) < 3 ? 1.0 : 10.0);
  }
  q_dot.segment<3>(model.rim_first() + 3) += Vector3(0.0, 30.0, 0.0);
  tire::reset_element_frames(model, data, q);
  tire::evaluate_tire(model, data, q, q_dot, q_ddot, tire::Evaluate::residual_and_jacobians);
  return {model.shell_mass, model.node_mass, data.residual, Eigen::MatrixXd(data.mass),
          Eigen::MatrixXd(data.jacobian_q), Eigen::MatrixXd(data.jacobian_qdot)};
}

/// max |a - b| / max |a|.
double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  REQUIRE(a.rows() == b.rows());
  REQUIRE(a.cols() == b.cols());
  return (a - b).cwiseAbs().maxCoeff() / a.cwiseAbs().maxCoeff();
}

} // namespace

TEST_CASE("a tire file of given stiffnesses equal to the laminates of the bundled tire gives the same tire to round-off",
          "[io][fast]") {
  const TireDescription layered = io::read_tire_file(bundled_tire);
  const TireDescription given = io::read_tire_file(given_stiffness_file("equal"));
  REQUIRE(given.zones.size() == layered.zones.size());
  for (std::size_t z = 0; z < given.zones.size(); ++z) {
    CHECK(given.zones[z].name == layered.zones[z].name);
    CHECK(std::holds_alternative<material::GivenStiffness>(given.zones[z].material));
    CHECK(std::holds_alternative<material::LayerStack>(layered.zones[z].material));
  }

  const Evaluated a = evaluate(coarse(layered)), b = evaluate(coarse(given));
  CHECK(b.shell_mass == Approx(a.shell_mass).epsilon(1e-12));
  CHECK(relative_difference(Eigen::Map<const VectorX>(a.node_mass.data(), static_cast<Eigen::Index>(a.node_mass.size())),
                            Eigen::Map<const VectorX>(b.node_mass.data(), static_cast<Eigen::Index>(b.node_mass.size()))) <=
        1e-12);
  CHECK(relative_difference(a.mass, b.mass) <= 1e-12);
  CHECK(relative_difference(a.residual, b.residual) <= 1e-12);
  CHECK(relative_difference(a.jacobian_q, b.jacobian_q) <= 1e-12);
  CHECK(relative_difference(a.jacobian_qdot, b.jacobian_qdot) <= 1e-12);
  // The bundled tire at its own mesh weighs the same either way (tests/io/test_bundled_tire.cpp: 7-10 kg).
  const double layered_mass = shell_mass(tire_mesh(layered), zone_laminates(layered));
  CHECK(shell_mass(tire_mesh(given), zone_laminates(given)) == Approx(layered_mass).epsilon(1e-12));

  // The comparison sees a change of one zone's bending stiffness by 0.1 %: the residual and the
  // stiffness move (by ~3e-8 and ~2e-8 of their largest entries, which the rim's terms set),
  // far above the 1e-12 above; the mass matrix does not move.
  const Evaluated c = evaluate(coarse(io::read_tire_file(given_stiffness_file("stiffer_sidewall", "sidewall", 1.001))));
  CHECK(relative_difference(a.residual, c.residual) > 1e-9);
  CHECK(relative_difference(a.jacobian_q, c.jacobian_q) > 1e-9);
  CHECK(relative_difference(a.mass, c.mass) <= 1e-12);
}
