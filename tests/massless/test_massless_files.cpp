// Massless model files (io/massless_model_file.hpp, docs/file-formats.md "Massless model
// files"): both models and the vertical properties come back from a file to the last bit, and
// every kind of bad file is refused with a message naming the file, the key, the value and
// what was expected.
#include "fetire/io/massless_model_file.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

using namespace fetire;
using namespace fetire::massless;

namespace {

std::string output_file(const std::string& name) {
  std::filesystem::create_directories(FETIRE_TEST_OUTPUT_DIR);
  return std::string(FETIRE_TEST_OUTPUT_DIR) + "/" + name;
}

// Numbers with all 17 digits (1/3, 0.1 + 0.2, ...): a writer that rounds would show.
TMeasyParameters tmeasy(int nMz) {
  TMeasyParameters p;
  p.rated_load = 3000.0 + 1.0 / 3.0;
  p.nMz = nMz;
  p.rated.x = {120000.0 + 1.0 / 7.0, 0.1 + 0.2 / 3.0, 4000.0 / 3.0, 0.8 + 1e-17 * 3.0, 1200.0 + 0.1};
  p.rated.y = {60000.0 / 7.0 * 3.0, 0.2 + 1.0 / 9.0, 3800.0 + 1.0 / 11.0, 0.9 + 1.0 / 13.0, 3400.0 / 3.0};
  p.rated.trail = {0.18 + 1.0 / 17.0, 0.2 / 3.0, 0.4 + 1.0 / 19.0};
  p.rated.contact_length = 0.12 + 1.0 / 23.0;
  p.doubled.x = {200000.0 / 3.0 * 4.0, 0.12 + 1.0 / 29.0, 2400.0 + 1.0 / 31.0, 0.9 + 1.0 / 37.0, 2100.0 + 1.0 / 7.0};
  p.doubled.y = {100000.0 + 1.0 / 41.0, 0.25 + 1.0 / 43.0, 6800.0 / 3.0, 1.0 + 1.0 / 47.0, 6000.0 / 9.0};
  p.doubled.trail = {0.16 + 1.0 / 53.0, 0.24 / 7.0, 0.5 + 1.0 / 59.0};
  p.doubled.contact_length = 0.17 + 1.0 / 61.0;
  return p;
}

TabularModel tabular() {
  const std::vector<double> sx{2, 4, 6, 8, 10, 12};
  const std::vector<double> alpha{2, 4, 6, 8, 10};
  TabularLoadCurves a{2000.0 / 3.0 * 4.0, sx, {760.1, 1300.0 / 3.0 * 4.0, 1480, 1550, 1580, 1585}, alpha,
                      {900, 1330.0 / 7.0 * 7.0, 1450, 1500.0 + 1.0 / 3.0, 1520}, {-11, -5, -1.6, 0.6, 1.9}, {}, {}, {}};
  a.free_rolling_Fx_N = -25.0 / 3.0;
  TabularLoadCurves b{3000.0 + 1.0 / 3.0, sx, {1083.9, 1858.0, 2105.7, 2208.3, 2247.0, 2250.1}, alpha,
                      {1296.3, 1901.2, 2070.9, 2144.2, 2168.1}, {-19.72, -9.62, -2.97, 1.15, 3.54}, {}, {}, {}};
  b.free_rolling_Fy_N = 75.0 / 7.0;
  b.free_rolling_Mz_Nm = -1.5 / 7.0;
  TabularLoadCurves c = b;
  c.load_N = 4000.0;
  for (double& f : c.Fx_N) f *= 1.3;
  return make_tabular_model({a, b, c}, 0.0, 0.0);
}

VerticalProperties vertical() {
  VerticalProperties v;
  v.unloaded_radius = 0.3264391960638205;
  v.vertical_stiffness = 223995.02715458063;
  v.vertical_damping = 150.0 / 7.0;
  v.rolling_radius_loads = {2000.0, 3000.0, 4000.0};
  v.rolling_radius = {0.3205742787192197, 0.3199042291289464, 0.3195913081177766};
  return v;
}

io::MasslessModelFile content(std::variant<TMeasyParameters, TabularModel> model) {
  io::MasslessModelFile c;
  c.tire = "195/70 R15 passenger tire (fetire sample)";
  c.source = "data/rig-results/195_70R15.json";
  c.vertical = vertical();
  c.model = std::move(model);
  return c;
}

void check_same_curve(const TMeasyCurve& a, const TMeasyCurve& b) {
  CHECK(a.initial_slope == b.initial_slope);
  CHECK(a.slip_at_maximum == b.slip_at_maximum);
  CHECK(a.maximum == b.maximum);
  CHECK(a.slip_at_sliding == b.slip_at_sliding);
  CHECK(a.sliding == b.sliding);
}

void check_same_point(const TMeasyLoadPoint& a, const TMeasyLoadPoint& b) {
  check_same_curve(a.x, b.x);
  check_same_curve(a.y, b.y);
  CHECK(a.trail.ratio_at_zero == b.trail.ratio_at_zero);
  CHECK(a.trail.slip_at_zero_trail == b.trail.slip_at_zero_trail);
  CHECK(a.trail.slip_at_vanishing == b.trail.slip_at_vanishing);
  CHECK(a.contact_length == b.contact_length);
}

void check_same_vertical(const VerticalProperties& a, const VerticalProperties& b) {
  CHECK(a.unloaded_radius == b.unloaded_radius);
  CHECK(a.vertical_stiffness == b.vertical_stiffness);
  CHECK(a.vertical_damping == b.vertical_damping);
  CHECK(a.rolling_radius_loads == b.rolling_radius_loads);
  CHECK(a.rolling_radius == b.rolling_radius);
}

// Slips from braking to driving and both signs of the lateral slip, combined; loads below,
// between and above the model's loads.
template <typename F>
void for_many_slips(F&& f) {
  for (double load : {500.0, 2000.0, 2718.28, 3000.0 + 1.0 / 3.0, 3999.0, 4500.0, 7000.0})
    for (int i = -8; i <= 8; ++i)
      for (int j = -6; j <= 6; ++j) f(load, 0.037 * i, std::tan(0.029 * j));
}

/// The JSON of `content` with `edit` applied, written to `name`; returns the file.
template <typename Edit>
std::string edited_file(const std::string& name, const io::MasslessModelFile& c, Edit edit) {
  nlohmann::ordered_json j = io::massless_model_json(c);
  edit(j);
  const std::string file = output_file(name);
  std::ofstream(file) << j.dump(2);
  return file;
}

/// read_massless_model(file) throws a FileError whose message holds every one of `parts`.
void require_file_error(const std::string& file, std::initializer_list<std::string> parts) {
  try {
    io::read_massless_model(file);
  } catch (const FileError& e) {
    const std::string what = e.what();
    INFO("message: " << what);
    CHECK(what.find(file) != std::string::npos);
    for (const std::string& part : parts) CHECK(what.find(part) != std::string::npos);
    return;
  }
  FAIL("no FileError for " << file);
}

} // namespace

TEST_CASE("TMEasy model file gives back every parameter and force to the last bit", "[massless][fast]") {
  for (int nMz : {1, 2}) {
    const io::MasslessModelFile written = content(tmeasy(nMz));
    const std::string file = output_file("massless_tmeasy_" + std::to_string(nMz) + ".json");
    io::write_massless_model(file, written);
    const io::MasslessModelFile read = io::read_massless_model(file);
    CHECK(read.kind() == io::MasslessModelKind::tmeasy);
    CHECK(read.tire == written.tire);
    CHECK(read.source == written.source);
    check_same_vertical(read.vertical, written.vertical);
    const TMeasyParameters& a = std::get<TMeasyParameters>(written.model);
    const TMeasyParameters& b = std::get<TMeasyParameters>(read.model);
    CHECK(b.rated_load == a.rated_load);
    CHECK(b.nMz == a.nMz);
    CHECK(b.sG_x == a.sG_x);
    CHECK(b.sG_y == a.sG_y);
    check_same_point(b.rated, a.rated);
    check_same_point(b.doubled, a.doubled);
    int compared = 0;
    for_many_slips([&](double load, double sx, double sy) {
      const TMeasyForces fa = tmeasy_forces(a, load, sx, sy);
      const TMeasyForces fb = tmeasy_forces(b, load, sx, sy);
      compared += fa.Fx == fb.Fx && fa.Fy == fb.Fy && fa.Mz == fb.Mz;
    });
    CHECK(compared == 7 * 17 * 13);
  }
  // Given normalisation factors are kept too.
  TMeasyParameters p = tmeasy(2);
  p.sG_x = 1.0 / 3.0;
  p.sG_y = 2.0 - 1.0 / 3.0;
  const std::string file = output_file("massless_tmeasy_sG.json");
  io::write_massless_model(file, content(p));
  const TMeasyParameters q = std::get<TMeasyParameters>(io::read_massless_model(file).model);
  CHECK(q.sG_x == p.sG_x);
  CHECK(q.sG_y == p.sG_y);
}

TEST_CASE("tabular model file gives back every curve and force to the last bit", "[massless][fast]") {
  const io::MasslessModelFile written = content(tabular());
  const std::string file = output_file("massless_tabular.json");
  io::write_massless_model(file, written);
  const io::MasslessModelFile read = io::read_massless_model(file);
  CHECK(read.kind() == io::MasslessModelKind::tabular);
  check_same_vertical(read.vertical, written.vertical);
  const TabularModel& a = std::get<TabularModel>(written.model);
  const TabularModel& b = std::get<TabularModel>(read.model);
  CHECK(b.loads == a.loads);
  CHECK(b.sG_x == a.sG_x);
  CHECK(b.sG_y == a.sG_y);
  REQUIRE(b.Fx.size() == a.Fx.size());
  for (std::size_t k = 0; k < a.loads.size(); ++k)
    for (const auto& [ca, cb] : {std::pair{&a.Fx[k], &b.Fx[k]}, std::pair{&a.Fy[k], &b.Fy[k]},
                                 std::pair{&a.Mz[k], &b.Mz[k]}}) {
      CHECK(cb->slips() == ca->slips());
      CHECK(cb->values() == ca->values());
      CHECK(cb->slopes() == ca->slopes());
    }
  int compared = 0;
  for_many_slips([&](double load, double sx, double sy) {
    const TabularForces fa = tabular_forces(a, load, sx, sy);
    const TabularForces fb = tabular_forces(b, load, sx, sy);
    compared += fa.Fx == fb.Fx && fa.Fy == fb.Fy && fa.Mz == fb.Mz;
  });
  CHECK(compared == 7 * 17 * 13);
}

TEST_CASE("massless model file without the optional keys reads with their defaults", "[massless][fast]") {
  const std::string file = edited_file("massless_minimal.json", content(tmeasy(2)), [](nlohmann::ordered_json& j) {
    j.erase("source");
    j.erase("sG_x");
    j.erase("sG_y");
    j["rated"]["trail"].erase("slip_at_vanishing");  // unused by nMz = 2
  });
  const io::MasslessModelFile read = io::read_massless_model(file);
  CHECK(read.source.empty());
  const TMeasyParameters& p = std::get<TMeasyParameters>(read.model);
  CHECK(p.sG_x == 0.0);
  CHECK(p.sG_y == 0.0);
  CHECK(p.rated.trail.slip_at_vanishing == 0.0);
}

TEST_CASE("massless model file reader names the file of a missing file and of bad JSON", "[massless][fast]") {
  require_file_error(output_file("massless_no_such_file.json"), {"a readable file"});
  const std::string file = output_file("massless_not_json.json");
  std::ofstream(file) << "{\"model\": \"tmeasy\", ";
  require_file_error(file, {"(syntax)", "valid JSON"});
}

TEST_CASE("massless model file reader refuses an unknown model, naming the key and the value", "[massless][fast]") {
  const auto c = content(tmeasy(2));
  require_file_error(edited_file("massless_unknown_model.json", c, [](auto& j) { j["model"] = "magic-formula"; }),
                     {"'model'", "\"magic-formula\"", "\"tmeasy\" or \"tabular\""});
  require_file_error(edited_file("massless_model_missing.json", c, [](auto& j) { j.erase("model"); }),
                     {"'model'", "(missing)"});
}

TEST_CASE("massless model file reader refuses missing keys, wrong types and unknown keys, naming them",
          "[massless][fast]") {
  const auto t = content(tmeasy(1));
  require_file_error(edited_file("massless_missing_key.json", t, [](auto& j) { j["rated"]["lateral"].erase("maximum_N"); }),
                     {"'rated.lateral.maximum_N'", "(missing)"});
  require_file_error(edited_file("massless_missing_vertical.json", t, [](auto& j) { j.erase("vertical"); }),
                     {"'vertical'", "(missing)"});
  require_file_error(edited_file("massless_wrong_type.json", t, [](auto& j) { j["tire"] = 5; }),
                     {"'tire'", "5", "a string"});
  require_file_error(edited_file("massless_wrong_type_number.json", t,
                                 [](auto& j) { j["doubled"]["trail"]["ratio_at_zero"] = "0.16"; }),
                     {"'doubled.trail.ratio_at_zero'", "\"0.16\"", "a number"});
  require_file_error(edited_file("massless_nMz.json", t, [](auto& j) { j["nMz"] = 3; }), {"'nMz'", "3", "an integer in [1, 2]"});
  require_file_error(edited_file("massless_unknown_key.json", t, [](auto& j) { j["vertical"]["Kz_N_m"] = 1.0; }),
                     {"'vertical.Kz_N_m'", "(unknown key)", "Kz_N_per_m"});
  require_file_error(edited_file("massless_unknown_top_key.json", t, [](auto& j) { j["curves"] = nlohmann::json::array(); }),
                     {"'curves'", "(unknown key)"});
  // The other model's keys are unknown to this one.
  const auto b = content(tabular());
  require_file_error(edited_file("massless_tabular_with_nMz.json", b, [](auto& j) { j["nMz"] = 2; }),
                     {"'nMz'", "(unknown key)"});
  require_file_error(edited_file("massless_tabular_missing.json", b, [](auto& j) { j["curves"][1]["Fy"].erase("sy"); }),
                     {"'curves[1].Fy.sy'", "(missing)"});
}

TEST_CASE("massless model file reader refuses values out of range, naming the key and the condition",
          "[massless][fast]") {
  const auto t = content(tmeasy(1));
  require_file_error(edited_file("massless_bad_Kz.json", t, [](auto& j) { j["vertical"]["Kz_N_per_m"] = -200000.0; }),
                     {"'vertical.Kz_N_per_m'", "-200000", "> 0"});
  require_file_error(edited_file("massless_bad_Dz.json", t, [](auto& j) { j["vertical"]["Dz_N_s_per_m"] = -1.0; }),
                     {"'vertical.Dz_N_s_per_m'", ">= 0"});
  require_file_error(edited_file("massless_bad_radius.json", t,
                                 [](auto& j) { j["vertical"]["effective_radius_m"] = {0.32, 0.31}; }),
                     {"'vertical.effective_radius_m'", "3 numbers"});
  require_file_error(edited_file("massless_bad_slope.json", t,
                                 [](auto& j) { j["rated"]["longitudinal"]["initial_slope_N"] = 1000.0; }),
                     {"'rated.longitudinal.initial_slope_N'", "1000", "2 maximum_N / slip_at_maximum"});
  require_file_error(edited_file("massless_bad_sliding.json", t,
                                 [](auto& j) { j["doubled"]["lateral"]["sliding_N"] = 1e5; }),
                     {"'doubled.lateral.sliding_N'", "100000", "(0, maximum_N"});
  require_file_error(edited_file("massless_bad_sS.json", t,
                                 [](auto& j) { j["rated"]["lateral"]["slip_at_sliding"] = 0.01; }),
                     {"'rated.lateral.slip_at_sliding'", "0.01", "> slip_at_maximum"});
  require_file_error(edited_file("massless_bad_trail.json", t,
                                 [](auto& j) { j["rated"]["trail"]["slip_at_vanishing"] = 0.01; }),
                     {"'rated.trail.slip_at_vanishing'", ">= slip_at_zero_trail"});
  require_file_error(edited_file("massless_bad_length.json", t, [](auto& j) { j["doubled"]["contact_length_m"] = 0; }),
                     {"'doubled.contact_length_m'", "> 0"});
  require_file_error(edited_file("massless_bad_sG.json", t, [](auto& j) { j["sG_x"] = 0.8; }),
                     {"'sG_y'", "sG_x = 0.8"});

  const auto b = content(tabular());
  require_file_error(edited_file("massless_bad_slips.json", b, [](auto& j) { j["curves"][0]["Fy"]["sy"][2] = 0.01; }),
                     {"'curves[0].Fy.sy[2]'", "0.01", "ascending"});
  require_file_error(edited_file("massless_bad_first_slip.json", b, [](auto& j) { j["curves"][2]["Fx"]["sx"][0] = 0.01; }),
                     {"'curves[2].Fx.sx[0]'", "0 (the point at zero slip)"});
  require_file_error(edited_file("massless_bad_values.json", b,
                                 [](auto& j) { j["curves"][1]["Mz"]["values_Nm"].erase(std::size_t{0}); }),
                     {"'curves[1].Mz.values_Nm'", "one per entry of curves[1].Mz.sy"});
  require_file_error(edited_file("massless_bad_loads.json", b, [](auto& j) { j["curves"][2]["load_N"] = 2500.0; }),
                     {"'curves[2].load_N'", "2500", "ascending"});
  require_file_error(edited_file("massless_flat_curve.json", b, [](auto& j) {
                       auto& values = j["curves"][0]["Fx"]["values_N"];
                       for (auto& v : values) v = -25.0;
                     }),
                     {"'curves[0].Fx'", "Rill's normalisation"});
  require_file_error(edited_file("massless_no_curves.json", b, [](auto& j) { j["curves"] = nlohmann::json::array(); }),
                     {"'curves'", "at least 1"});
}

TEST_CASE("massless model file writer refuses an invalid model and an unwritable file", "[massless][fast]") {
  TMeasyParameters p = tmeasy(2);
  p.rated.x.sliding = 2.0 * p.rated.x.maximum;
  CHECK_THROWS_AS(io::write_massless_model(output_file("massless_invalid.json"), content(p)), ArgumentError);
  io::MasslessModelFile c = content(tmeasy(2));
  c.vertical.unloaded_radius = 0.0;
  CHECK_THROWS_AS(io::write_massless_model(output_file("massless_invalid_vertical.json"), c), ArgumentError);
  const std::string unwritable = output_file("no-such-directory/model.json");
  try {
    io::write_massless_model(unwritable, content(tmeasy(2)));
    FAIL("no FileError");
  } catch (const FileError& e) {
    CHECK(std::string(e.what()).find(unwritable) != std::string::npos);
  }
}
