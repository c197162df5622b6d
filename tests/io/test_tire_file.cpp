#include "fetire/io/tire_file.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <functional>
#include <string>
#include <variant>

#include "fetire/material/given_stiffness.hpp"
#include "fetire/tire/shell_properties.hpp"

using namespace fetire;
using nlohmann::json;

namespace {
const std::string bundled_tire = std::string(FETIRE_DATA_DIR) + "/tires/195_70R15.json";

json bundled_json() { return io::parse_json_file(bundled_tire); }

/// Writes `document` to a file of its own and returns the path.
std::string write_case(const std::string& name, const json& document) {
  const std::string path = std::string(FETIRE_TEST_OUTPUT_DIR) + "/bad_tire_" + name + ".json";
  std::ofstream(path) << document.dump(1);
  return path;
}

/// Reads the mutated bundled tire and returns the FileError it must raise.
FileError error_of(const std::string& name, const std::function<void(json&)>& mutate) {
  json document = bundled_json();
  mutate(document);
  const std::string path = write_case(name, document);
  try {
    (void)io::read_tire_file(path);
  } catch (const FileError& e) {
    CHECK(e.file() == path);
    CHECK(std::string(e.what()).find(path) != std::string::npos);
    return e;
  }
  FAIL("no FileError for case " << name);
  throw;
}
} // namespace

TEST_CASE("the bundled 195/70 R15 tire file reads with the expected values", "[io][fast]") {
  const auto tire = io::read_tire_file(bundled_tire);
  CHECK(tire.name.find("195/70 R15") != std::string::npos);
  CHECK(tire.inflation_pressure == Approx(2.2e5));
  CHECK(tire.tread.overall_diameter == Approx(0.654));
  CHECK(tire.zones.size() == 4);
  CHECK(tire.profile.pieces.size() == 7);
  CHECK(tire.contact.tread_young_modulus == Approx(3.16e6));
  CHECK(tire.contact.f0 == Approx(0.8));
  CHECK(tire.contact.f_inf == Approx(0.55));
  CHECK(tire.contact.nx == 5);
  CHECK(tire.tread.pattern.style == TreadPattern::Style::circumferential);
  CHECK(tire.tread.pattern.ribs.size() == 5);
  CHECK(tire.mesh.sections == 60);
}

TEST_CASE("a missing key is named with its path", "[io][fast]") {
  const auto e = error_of("missing_key", [](json& d) { d["contact"].erase("f0"); });
  CHECK(e.key() == "contact.f0");
  CHECK(e.value() == "(missing)");
}

TEST_CASE("a value of the wrong type is named with its key and value", "[io][fast]") {
  const auto e = error_of("wrong_type", [](json& d) { d["mesh"]["n_s"] = "twenty"; });
  CHECK(e.key() == "mesh.n_s");
  CHECK(e.value() == "\"twenty\"");
  CHECK(e.expected().find("integer") != std::string::npos);
}

TEST_CASE("a negative layer thickness is refused at its layer", "[io][fast]") {
  const auto e = error_of("negative_thickness", [](json& d) { d["zones"]["crown"]["layers"][2]["thickness_m"] = -0.001; });
  CHECK(e.key() == "zones.crown.layers[2].thickness_m");
  CHECK(e.value() == "-0.001");
  CHECK(e.expected().find("> 0") != std::string::npos);
}

TEST_CASE("a profile that turns back on itself is refused as non-monotonic", "[io][fast]") {
  const auto e = error_of("non_monotonic", [](json& d) {
    auto& points = d["profile"][1]["points_m"];
    // The third sidewall point goes back below the second one.
    points[2] = json::array({points[1][0].get<double>() + 0.001, points[1][1].get<double>() - 0.008});
  });
  CHECK(e.key() == "profile[1].points_m[2]");
  CHECK(e.expected().find("monoton") != std::string::npos);
}

TEST_CASE("a repeated profile point is refused", "[io][fast]") {
  const auto e = error_of("repeated_point", [](json& d) {
    auto& points = d["profile"][1]["points_m"];
    points[2] = points[1];
  });
  CHECK(e.key() == "profile[1].points_m[2]");
}

TEST_CASE("a self-intersecting profile is refused", "[io][fast]") {
  const auto e = error_of("self_intersecting", [](json& d) {
    // The last bead point on the left moved across the right half of the profile.
    auto& points = d["profile"][6]["points_m"];
    points[points.size() - 1] = json::array({-0.085, 0.24});
  });
  CHECK(e.key().find("profile[6].points_m") == 0);
  CHECK(e.expected().find("does not cross itself") != std::string::npos);
}

TEST_CASE("n_alpha below 3 is refused", "[io][fast]") {
  const auto e = error_of("n_alpha", [](json& d) { d["mesh"]["n_alpha"] = 2; });
  CHECK(e.key() == "mesh.n_alpha");
  CHECK(e.value() == "2");
  CHECK(e.expected().find("at least 3") != std::string::npos);
}

TEST_CASE("a profile piece of an unknown zone is refused, listing the known zones", "[io][fast]") {
  const auto e = error_of("unknown_zone", [](json& d) { d["profile"][3]["zone"] = "belt"; });
  CHECK(e.key() == "profile[3].zone");
  CHECK(e.value() == "\"belt\"");
  CHECK(e.expected().find("crown") != std::string::npos);
}

TEST_CASE("a negative pressure is refused", "[io][fast]") {
  const auto e = error_of("negative_pressure", [](json& d) { d["inflation_pressure_Pa"] = -1.0e5; });
  CHECK(e.key() == "inflation_pressure_Pa");
  CHECK(e.expected().find(">= 0") != std::string::npos);
}

TEST_CASE("a misspelt key is refused instead of ignored", "[io][fast]") {
  const auto e = error_of("unknown_key", [](json& d) { d["profile"][2]["mesh_densty"] = 2.0; });
  CHECK(e.key() == "profile[2].mesh_densty");
  CHECK(e.expected().find("mesh_density") != std::string::npos);
}

TEST_CASE("more file errors: Poisson ratio, Stribeck exponent, pieces that do not join, tread inside the shell",
          "[io][fast]") {
  CHECK(error_of("poisson", [](json& d) { d["zones"]["sidewall"]["layers"][2]["poisson_ratio"] = 0.6; }).key() ==
        "zones.sidewall.layers[2].poisson_ratio");
  CHECK(error_of("stribeck", [](json& d) { d["contact"]["stribeck_exponent"] = 2.0; }).key() ==
        "contact.stribeck_exponent");
  CHECK(error_of("gap", [](json& d) { d["profile"][2]["points_m"][0][1] = 0.2995; }).key() == "profile[2].points_m[0]");
  CHECK(error_of("diameter", [](json& d) { d["tread"]["overall_diameter_m"] = 0.6; }).key() == "tread.overall_diameter_m");
  CHECK(error_of("reference", [](json& d) { d["zones"]["crown"]["reference_from_inner_face_m"] = 0.5; }).key() ==
        "zones.crown.reference_from_inner_face_m");
  CHECK(error_of("cords", [](json& d) { d["zones"]["crown"]["layers"][1]["cord"]["ends_per_m"] = 5000.0; }).key() ==
        "zones.crown.layers[1].cord");
  CHECK(error_of("ribs", [](json& d) { d["tread"]["pattern"]["ribs_m"][1] = json::array({-0.05, -0.06}); }).key() ==
        "tread.pattern.ribs_m[1]");
  CHECK(error_of("tread_curve", [](json& d) { d["tread"]["contact_curve_m"][3][0] = -0.09; }).key() ==
        "tread.contact_curve_m[3]");
  CHECK(error_of("format", [](json& d) { d["format"] = "tire"; }).key() == "format");
}

TEST_CASE("a missing file and a syntax error are named", "[io][fast]") {
  CHECK_THROWS_WITH(io::read_tire_file("/nonexistent/tire.json"), Catch::Contains("/nonexistent/tire.json"));
  const std::string path = std::string(FETIRE_TEST_OUTPUT_DIR) + "/bad_tire_syntax.json";
  std::ofstream(path) << "{ \"name\": ";
  CHECK_THROWS_WITH(io::read_tire_file(path), Catch::Contains(path) && Catch::Contains("valid JSON"));
}

TEST_CASE("the periodic tread pattern (second style) reads with its instances", "[io][fast]") {
  json document = bundled_json();
  document["tread"]["pattern"] = {{"style", "periodic"}, {"instances", 29},
                                  {"groove_polygons_m", json::array({json::array({{-0.06, 0.0}, {-0.05, 0.0}, {-0.05, 0.02}, {-0.06, 0.02}})})}};
  const auto tire = io::read_tire_file(write_case("periodic_ok", document));
  CHECK(tire.tread.pattern.style == TreadPattern::Style::periodic);
  CHECK(tire.tread.pattern.instances == 29);
  CHECK(tire.tread.pattern.groove_polygons.at(0).size() == 4);
  document["tread"]["pattern"]["instances"] = 0;
  CHECK_THROWS_AS(io::read_tire_file(write_case("periodic_zero", document)), FileError);
}

namespace {

/// The crown of the bundled tire as its laminate, the numbers a given stiffness of it holds.
const material::Laminate& crown_laminate() {
  static const material::Laminate crown = [] {
    const auto tire = io::read_tire_file(bundled_tire);
    return zone_laminates(tire).at(tire.zone_index("crown"));
  }();
  return crown;
}

/// Replaces the crown's layer stack by its laminate as `section_stiffness`.
void give_crown_stiffness(json& document) {
  document["zones"]["crown"] = {{"section_stiffness", io::section_stiffness_json(material::given_stiffness(crown_laminate()))}};
}

/// The FileError of the bundled tire with a given-stiffness crown mutated by `mutate`, which
/// receives the crown's `section_stiffness` object.
FileError section_error_of(const std::string& name, const std::function<void(json&)>& mutate) {
  return error_of("section_" + name, [&](json& d) {
    give_crown_stiffness(d);
    mutate(d["zones"]["crown"]["section_stiffness"]);
  });
}

const std::string section = "zones.crown.section_stiffness";

} // namespace

TEST_CASE("a zone given by section_stiffness reads back the laminate's numbers exactly", "[io][fast]") {
  json document = bundled_json();
  give_crown_stiffness(document);
  const auto tire = io::read_tire_file(write_case("section_ok", document));
  const auto& zone = tire.zones.at(tire.zone_index("crown"));
  REQUIRE(std::holds_alternative<material::GivenStiffness>(zone.material));
  const auto& given = std::get<material::GivenStiffness>(zone.material);
  const material::Laminate& crown = crown_laminate();
  CHECK(given.A == crown.A);
  CHECK(given.B == crown.B);
  CHECK(given.D == crown.D);
  CHECK(given.transverse_shear == crown.transverse_shear);
  CHECK(given.thickness == crown.thickness);
  CHECK(given.mass_per_area == crown.mass_per_area);
  CHECK(given.first_mass_moment_per_area == crown.first_mass_moment_per_area);
  CHECK(given.rotary_inertia_per_area == crown.rotary_inertia_per_area);
  // The other zones keep their layer stacks.
  CHECK(std::holds_alternative<material::LayerStack>(tire.zones.at(tire.zone_index("sidewall")).material));
}

TEST_CASE("a zone with both layers and section_stiffness, with neither, or with a reference beside section_stiffness "
          "is refused",
          "[io][fast]") {
  auto e = error_of("zone_both", [](json& d) {
    const json layers = d["zones"]["crown"]["layers"];
    give_crown_stiffness(d);
    d["zones"]["crown"]["layers"] = layers;
  });
  CHECK(e.key() == "zones.crown");
  CHECK(e.expected().find("layers") != std::string::npos);
  CHECK(e.expected().find("section_stiffness") != std::string::npos);
  CHECK(e.expected().find("not both") != std::string::npos);

  e = error_of("zone_neither", [](json& d) { d["zones"]["crown"].erase("layers"); });
  CHECK(e.key() == "zones.crown");
  CHECK(e.value().find("reference_from_inner_face_m") != std::string::npos);
  CHECK(e.expected().find("a layer stack") != std::string::npos);
  CHECK(e.expected().find("a given stiffness ('section_stiffness')") != std::string::npos);

  e = error_of("zone_reference", [](json& d) {
    give_crown_stiffness(d);
    d["zones"]["crown"]["reference_from_inner_face_m"] = 0.002;
  });
  CHECK(e.key() == "zones.crown.reference_from_inner_face_m");
  CHECK(e.value() == "0.002");
  CHECK(e.expected().find("section_stiffness") != std::string::npos);
}

TEST_CASE("a section_stiffness matrix of the wrong shape or with a non-number is refused at its key", "[io][fast]") {
  auto e = section_error_of("A_rows", [](json& s) { s["A_N_per_m"].erase(2); });
  CHECK(e.key() == section + ".A_N_per_m");
  CHECK(e.expected().find("3 x 3 matrix") != std::string::npos);
  CHECK(e.expected().find("N/m") != std::string::npos);

  e = section_error_of("B_row", [](json& s) { s["B_N"][1] = json::array({1.0, 2.0}); });
  CHECK(e.key() == section + ".B_N[1]");
  CHECK(e.value() == "[1.0,2.0]");
  CHECK(e.expected().find("a row of 3 numbers") != std::string::npos);

  e = section_error_of("D_entry", [](json& s) { s["D_N_m"][0][0] = "stiff"; });
  CHECK(e.key() == section + ".D_N_m[0][0]");
  CHECK(e.value() == "\"stiff\"");
  CHECK(e.expected() == "a number");

  e = section_error_of("shear_shape", [](json& s) { s["transverse_shear_N_per_m"] = s["A_N_per_m"]; });
  CHECK(e.key() == section + ".transverse_shear_N_per_m");
  CHECK(e.expected().find("2 x 2 matrix") != std::string::npos);

  e = section_error_of("A_scalar", [](json& s) { s["A_N_per_m"] = 1.0e7; });
  CHECK(e.key() == section + ".A_N_per_m");
  CHECK(e.value() == "10000000.0");

  e = section_error_of("unknown_key", [](json& s) { s["E_Pa"] = 1.0e9; });
  CHECK(e.key() == section + ".E_Pa");
  CHECK(e.expected().find("A_N_per_m") != std::string::npos);
}

TEST_CASE("a non-symmetric section_stiffness matrix is refused at the entry above the diagonal", "[io][fast]") {
  auto e = section_error_of("A_unsymmetric", [](json& s) { s["A_N_per_m"][0][1] = 2.0 * s["A_N_per_m"][1][0].get<double>(); });
  CHECK(e.key() == section + ".A_N_per_m[0][1]");
  CHECK(e.value() == json(2.0 * crown_laminate().A(1, 0)).dump());
  CHECK(e.expected().find(section + ".A_N_per_m[1][0]") != std::string::npos);
  CHECK(e.expected().find("symmetric") != std::string::npos);

  e = section_error_of("B_unsymmetric", [](json& s) { s["B_N"][2][0] = s["B_N"][2][0].get<double>() + 1.0; });
  CHECK(e.key() == section + ".B_N[0][2]");
  CHECK(e.expected().find("symmetric") != std::string::npos);

  e = section_error_of("shear_unsymmetric", [](json& s) { s["transverse_shear_N_per_m"][1][0] = 1.0e4; });
  CHECK(e.key() == section + ".transverse_shear_N_per_m[0][1]");
}

TEST_CASE("a section_stiffness that is not positive definite is refused, with the scaled smallest eigenvalue",
          "[io][fast]") {
  const material::Laminate& crown = crown_laminate();
  auto e = section_error_of("ABD_indefinite", [&](json& s) { s["B_N"][0][0] = 1.5 * std::sqrt(crown.A(0, 0) * crown.D(0, 0)); });
  CHECK(e.key() == section);
  CHECK(e.expected().find("a positive definite [[A, B], [B, D]]") != std::string::npos);
  CHECK(e.expected().find("smallest eigenvalue scaled to unit diagonal is -") != std::string::npos);

  e = section_error_of("D_negative", [](json& s) { s["D_N_m"][1][1] = -1.0; });
  CHECK(e.key() == section + ".D_N_m[1][1]");
  CHECK(e.value() == "-1.0");
  CHECK(e.expected().find("> 0") != std::string::npos);

  e = section_error_of("shear_indefinite", [&](json& s) {
    const double off = 1.1 * std::sqrt(crown.transverse_shear(0, 0) * crown.transverse_shear(1, 1));
    s["transverse_shear_N_per_m"][0][1] = off;
    s["transverse_shear_N_per_m"][1][0] = off;
  });
  CHECK(e.key() == section + ".transverse_shear_N_per_m");
  CHECK(e.expected().find("positive definite transverse-shear") != std::string::npos);
}

TEST_CASE("a section_stiffness without its mass, rotary inertia or thickness, or with an impossible mass moment, is "
          "refused",
          "[io][fast]") {
  auto e = section_error_of("mass_missing", [](json& s) { s.erase("mass_per_area_kg_per_m2"); });
  CHECK(e.key() == section + ".mass_per_area_kg_per_m2");
  CHECK(e.value() == "(missing)");

  e = section_error_of("mass_zero", [](json& s) { s["mass_per_area_kg_per_m2"] = 0.0; });
  CHECK(e.key() == section + ".mass_per_area_kg_per_m2");
  CHECK(e.value() == "0.0");
  CHECK(e.expected().find("> 0") != std::string::npos);

  e = section_error_of("rotary_missing", [](json& s) { s.erase("rotary_inertia_per_area_kg"); });
  CHECK(e.key() == section + ".rotary_inertia_per_area_kg");
  CHECK(e.value() == "(missing)");

  e = section_error_of("first_moment_missing", [](json& s) { s.erase("first_mass_moment_per_area_kg_per_m"); });
  CHECK(e.key() == section + ".first_mass_moment_per_area_kg_per_m");
  CHECK(e.value() == "(missing)");

  e = section_error_of("thickness_missing", [](json& s) { s.erase("thickness_m"); });
  CHECK(e.key() == section + ".thickness_m");
  CHECK(e.value() == "(missing)");

  const material::Laminate& crown = crown_laminate();
  e = section_error_of("first_moment", [&](json& s) {
    s["first_mass_moment_per_area_kg_per_m"] = 1.01 * std::sqrt(crown.mass_per_area * crown.rotary_inertia_per_area);
  });
  CHECK(e.key() == section + ".first_mass_moment_per_area_kg_per_m");
  CHECK(e.expected().find("spread through the thickness") != std::string::npos);
}
