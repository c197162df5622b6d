#include "fetire/io/rig_result_file.hpp"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

using namespace fetire;
using nlohmann::json;

namespace {

std::string output_file(const std::string& name) { return std::string(FETIRE_TEST_OUTPUT_DIR) + "/" + name; }

void write_file(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

/// Values that differ from field to field and from load to load (a swapped key shows).
double value(int load, int field) { return 1000.0 * load + 1.0 + 0.37 * field; }

void set_run(integrate::RunResult& run, integrate::IntegratorStatistics& statistics, int seed) {
  run.completed = true;
  run.time = 0.1 * seed;
  statistics.steps = 100 + seed;
  run.steps = statistics.steps;
  statistics.failed_steps = seed;
  statistics.factorizations = 10 + seed;
  statistics.newton_iterations = 300 + seed;
}

/// A series of two loads built by hand (no simulation).
rig::SeriesResult sample_series() {
  rig::SeriesResult series;
  series.unloaded_radius = 0.3219;
  series.completed = false;
  series.message = "Fx (s_x) at 4000.000000 N stopped at t = 0.2 s: interrupted";
  for (int i = 0; i < 2; ++i) {
    rig::LoadResult r;
    r.load = 2000.0 + 1000.0 * i;
    int f = 0;
    rig::StaticResult& s = r.statics;
    s.load = r.load;
    s.deflection = 1e-3 * value(i, f++) / 100.0;
    s.centre_height = value(i, f++) / 1e4;
    s.contact_patch_length = 1e-3 * value(i, f++) / 10.0;
    s.kx = value(i, f++) * 100.0;
    s.ky = value(i, f++) * 50.0;
    s.kz = value(i, f++) * 200.0;
    s.kaz = value(i, f++);
    s.rot_z_sticking_factor = value(i, f++) / 1e5;
    s.fx_plus = -value(i, f++);
    s.fx_minus = value(i, f++);
    s.fy_plus = -value(i, f++);
    s.fy_minus = value(i, f++);
    s.mz_plus = -value(i, f++);
    s.mz_minus = value(i, f++);
    s.bristles_in_contact = 40 + i;
    s.bristles_sliding_in_shifts = 3 + i;

    rig::FreeRollingResult& fr = r.free_rolling;
    fr.load = r.load;
    fr.speed = 4.0;
    fr.spin_rate = value(i, f++) / 100.0;
    fr.effective_radius = fr.speed / fr.spin_rate;
    fr.centre_height = value(i, f++) / 1e4;
    fr.longitudinal_force = -value(i, f++) / 100.0;
    fr.lateral_force = value(i, f++) / 10.0;
    fr.aligning_moment = value(i, f++) / 1000.0;
    fr.normal_force = r.load + 0.5;
    fr.contact_patch_length = value(i, f++) / 1e4;
    set_run(fr.run, fr.statistics, 1 + i);

    rig::LongitudinalSlipCurve& x = r.longitudinal;
    x.load = r.load;
    for (int k = 1; k <= 3; ++k) {
      x.slip_percent.push_back(2.0 * k);
      x.longitudinal_force.push_back(value(i, f++));
      x.lateral_force.push_back(value(i, f++));
      x.aligning_moment.push_back(value(i, f++));
      x.normal_force.push_back(value(i, f++));
      x.friction_power.push_back(value(i, f++));
      x.wear_index.push_back(value(i, f++) / 1e4);
    }
    set_run(x.run, x.statistics, 3 + i);

    rig::LateralSlipCurve& y = r.lateral;
    y.load = r.load;
    for (int k = 1; k <= 4; ++k) {
      y.alpha_deg.push_back(0.5 * k);
      y.lateral_force.push_back(value(i, f++));
      y.aligning_moment.push_back(value(i, f++));
      y.longitudinal_force.push_back(value(i, f++));
      y.normal_force.push_back(value(i, f++));
      y.friction_power.push_back(value(i, f++));
      y.wear_index.push_back(value(i, f++) / 1e4);
    }
    set_run(y.run, y.statistics, 5 + i);

    r.turned = i == 0;
    r.turn.load = r.load;
    r.turn.max_yaw_moment = value(i, f++) / 10.0;
    r.turn.angle_at_max = 0.1 + 0.01 * i;
    set_run(r.turn.run, r.turn.statistics, 7 + i);
    r.max_yaw_moment_estimate = value(i, f++) / 9.0;
    series.loads.push_back(r);
  }
  return series;
}

/// Settings that differ from the defaults in every field.
io::RigResultInfo sample_info() {
  io::RigResultInfo info;
  info.tire = "sample tire";
  info.tire_file = "tires/sample.json";
  info.element = "craig-bampton";
  info.segments = 8;
  info.sections = 24;
  info.coordinates = 1158;
  info.wall_time = 12.5;
  rig::SeriesOptions& o = info.settings;
  o.loads = {2000.0, 3000.0, 4000.0, 5000.0};
  o.speed = 5.5;
  o.longitudinal = {4.0, 2.0, 0.05, 0.15, 0.04, 0.0};
  o.lateral = {3.0, 0.5, 0.06, 0.16, 0.07, 0.0};
  o.free_rolling_time = 0.2;
  o.free_rolling_window = 0.08;
  o.settle_time = 0.03;
  o.standing_turn = false;
  o.turn.angle = 0.09;
  o.turn.duration = 0.2;
  o.turn.hold_time = 0.02;
  o.turn.integrator.step = 2e-4;
  o.turn.integrator.rho_infinity = 0.6;
  o.turn.integrator.keep_decomposition_steps = 3;
  o.integrator.step = 4e-4;
  o.integrator.rho_infinity = 0.7;
  o.integrator.keep_decomposition_steps = 5;
  o.integrator.local_correction_threshold = 0.02;
  o.integrator.symmetry_cache_size = 0;  // not with the local correction
  o.turn.integrator.symmetry_cache_size = 5;
  o.integrator.rotational_accuracy_weight = 0.25;
  o.turn.integrator.rotational_accuracy_weight = 0.5;
  o.statics.shift = 2e-3;
  o.statics.yaw = 0.01;
  o.statics.load_step = 0.1;
  return info;
}

/// Close to double precision: mm and degree conversions round in the last bits.
Approx same(double x) { return Approx(x).epsilon(1e-13).margin(1e-300); }

void check_vector(const std::vector<double>& a, const std::vector<double>& b) {
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) CHECK(a[k] == same(b[k]));
}

void check_run(const integrate::RunResult& run, const integrate::IntegratorStatistics& statistics,
               const integrate::RunResult& run0, const integrate::IntegratorStatistics& statistics0) {
  CHECK(run.completed);
  CHECK(run.time == same(run0.time));
  CHECK(run.steps == run0.steps);
  CHECK(statistics.steps == statistics0.steps);
  CHECK(statistics.failed_steps == statistics0.failed_steps);
  CHECK(statistics.factorizations == statistics0.factorizations);
  CHECK(statistics.newton_iterations == statistics0.newton_iterations);
}

/// The FileError of reading `document` names `key`.
void require_file_error(const std::string& name, const json& document, const std::string& key) {
  const std::string path = output_file("bad_rig_" + name + ".json");
  write_file(path, document.dump(1));
  try {
    io::read_rig_result(path);
  } catch (const FileError& e) {
    INFO("message: " << e.what());
    CHECK(e.file() == path);
    CHECK(e.key() == key);
    return;
  }
  FAIL("no FileError for " << name);
}

json minimal_document() {
  return json::parse(R"({
    "tire": "measured tire",
    "loads_N": [2000, 3000],
    "static": { "R0_m": 0.32, "deflection_mm": [14.1, 19.6], "contact_patch_length_mm": [120, 150],
                "effective_radius_m": [0.311, 0.306], "rot_z_sticking_factor_m": [0.031, 0.036],
                "Kx_N_per_m": [1.5e5, 1.7e5], "Ky_N_per_m": [1e5, 1.1e5], "Kz_N_per_m": [1.9e5, 2.0e5],
                "Kaz_Nm_per_rad": [1200, 1900] },
    "curves": [ { "load_N": 2000,
                  "longitudinal": { "sx_percent": [1, 2], "Fx_N": [500, 900], "wear_index_x": [0.1, 0.2] },
                  "lateral": { "alpha_deg": [1, 2, 3], "Fy_N": [300, 560, 800], "Mz_Nm": [10, 15, 16],
                               "wear_index_y": [0.01, 0.02, 0.03] } },
                { "load_N": 3000,
                  "longitudinal": { "sx_percent": [1], "Fx_N": [700], "wear_index_x": [0.1] },
                  "lateral": { "alpha_deg": [], "Fy_N": [], "Mz_Nm": [], "wear_index_y": [] } } ] })");
}

} // namespace

TEST_CASE("rig result file: every field of a series and its settings survives writing and reading", "[io][fast]") {
  const rig::SeriesResult series = sample_series();
  const io::RigResultInfo info = sample_info();
  const nlohmann::ordered_json document = io::rig_result_json(series, info);
  // The issue's keys, first and in its order.
  std::vector<std::string> keys;
  for (auto it = document.begin(); it != document.end(); ++it) keys.push_back(it.key());
  REQUIRE(keys.size() >= 4);
  CHECK(std::vector<std::string>(keys.begin(), keys.begin() + 4) ==
        std::vector<std::string>{"tire", "loads_N", "static", "curves"});
  CHECK(document["loads_N"] == json::array({2000.0, 3000.0}));

  const std::string path = output_file("rig_result_round_trip.json");
  write_file(path, document.dump(2));
  const io::RigResultFile file = io::read_rig_result(path);
  REQUIRE(file.has_settings);

  const io::RigResultInfo& i = file.info;
  CHECK(i.tire == info.tire);
  CHECK(i.tire_file == info.tire_file);
  CHECK(i.element == info.element);
  CHECK(i.segments == info.segments);
  CHECK(i.sections == info.sections);
  CHECK(i.coordinates == info.coordinates);
  CHECK(i.wall_time == info.wall_time);
  const rig::SeriesOptions& o = i.settings;
  const rig::SeriesOptions& o0 = info.settings;
  check_vector(o.loads, o0.loads);
  CHECK(o.speed == o0.speed);
  for (const auto& [p, p0] : {std::pair{o.longitudinal, o0.longitudinal}, std::pair{o.lateral, o0.lateral}}) {
    CHECK(p.max == p0.max);
    CHECK(p.step == p0.step);
    CHECK(p.transition_time == p0.transition_time);
    CHECK(p.hold_time == p0.hold_time);
    CHECK(p.averaging_window == p0.averaging_window);
  }
  CHECK(o.free_rolling_time == o0.free_rolling_time);
  CHECK(o.free_rolling_window == o0.free_rolling_window);
  CHECK(o.settle_time == o0.settle_time);
  CHECK(o.standing_turn == o0.standing_turn);
  CHECK(o.turn.angle == same(o0.turn.angle));
  CHECK(o.turn.duration == o0.turn.duration);
  CHECK(o.turn.hold_time == o0.turn.hold_time);
  for (const auto& [a, a0] : {std::pair{o.integrator, o0.integrator}, std::pair{o.turn.integrator, o0.turn.integrator}}) {
    CHECK(a.step == a0.step);
    CHECK(a.rho_infinity == a0.rho_infinity);
    CHECK(a.keep_decomposition_steps == a0.keep_decomposition_steps);
    CHECK(a.local_correction_threshold == a0.local_correction_threshold);
    CHECK(a.symmetry_cache_size == a0.symmetry_cache_size);
    CHECK(a.rotational_accuracy_weight == a0.rotational_accuracy_weight);
  }
  CHECK(o.statics.shift == same(o0.statics.shift));
  CHECK(o.statics.yaw == same(o0.statics.yaw));
  CHECK(o.statics.load_step == o0.statics.load_step);
  CHECK_FALSE(i.hub_coupling.has_value());  // the sample has none: no key written, none read

  const rig::SeriesResult& s = file.series;
  CHECK(s.unloaded_radius == series.unloaded_radius);
  CHECK(s.completed == series.completed);
  CHECK(s.message == series.message);
  REQUIRE(s.loads.size() == series.loads.size());
  for (std::size_t k = 0; k < s.loads.size(); ++k) {
    INFO("load " << k);
    const rig::LoadResult& r = s.loads[k];
    const rig::LoadResult& r0 = series.loads[k];
    CHECK(r.load == r0.load);
    const rig::StaticResult& st = r.statics;
    const rig::StaticResult& st0 = r0.statics;
    CHECK(st.load == st0.load);
    CHECK(st.deflection == same(st0.deflection));
    CHECK(st.centre_height == st0.centre_height);
    CHECK(st.contact_patch_length == same(st0.contact_patch_length));
    CHECK(st.kx == st0.kx);
    CHECK(st.ky == st0.ky);
    CHECK(st.kz == st0.kz);
    CHECK(st.kaz == st0.kaz);
    CHECK(st.rot_z_sticking_factor == st0.rot_z_sticking_factor);
    CHECK(st.fx_plus == st0.fx_plus);
    CHECK(st.fx_minus == st0.fx_minus);
    CHECK(st.fy_plus == st0.fy_plus);
    CHECK(st.fy_minus == st0.fy_minus);
    CHECK(st.mz_plus == st0.mz_plus);
    CHECK(st.mz_minus == st0.mz_minus);
    CHECK(st.bristles_in_contact == st0.bristles_in_contact);
    CHECK(st.bristles_sliding_in_shifts == st0.bristles_sliding_in_shifts);

    const rig::FreeRollingResult& f = r.free_rolling;
    const rig::FreeRollingResult& f0 = r0.free_rolling;
    CHECK(f.load == f0.load);
    CHECK(f.speed == f0.speed);
    CHECK(f.spin_rate == f0.spin_rate);
    CHECK(f.effective_radius == f0.effective_radius);
    CHECK(f.centre_height == f0.centre_height);
    CHECK(f.longitudinal_force == f0.longitudinal_force);
    CHECK(f.lateral_force == f0.lateral_force);
    CHECK(f.aligning_moment == f0.aligning_moment);
    CHECK(f.normal_force == f0.normal_force);
    CHECK(f.contact_patch_length == same(f0.contact_patch_length));
    check_run(f.run, f.statistics, f0.run, f0.statistics);

    const rig::LongitudinalSlipCurve& x = r.longitudinal;
    const rig::LongitudinalSlipCurve& x0 = r0.longitudinal;
    CHECK(x.load == x0.load);
    check_vector(x.slip_percent, x0.slip_percent);
    check_vector(x.longitudinal_force, x0.longitudinal_force);
    check_vector(x.lateral_force, x0.lateral_force);
    check_vector(x.aligning_moment, x0.aligning_moment);
    check_vector(x.normal_force, x0.normal_force);
    check_vector(x.friction_power, x0.friction_power);
    check_vector(x.wear_index, x0.wear_index);
    check_run(x.run, x.statistics, x0.run, x0.statistics);

    const rig::LateralSlipCurve& y = r.lateral;
    const rig::LateralSlipCurve& y0 = r0.lateral;
    CHECK(y.load == y0.load);
    check_vector(y.alpha_deg, y0.alpha_deg);
    check_vector(y.lateral_force, y0.lateral_force);
    check_vector(y.aligning_moment, y0.aligning_moment);
    check_vector(y.longitudinal_force, y0.longitudinal_force);
    check_vector(y.normal_force, y0.normal_force);
    check_vector(y.friction_power, y0.friction_power);
    check_vector(y.wear_index, y0.wear_index);
    check_run(y.run, y.statistics, y0.run, y0.statistics);

    CHECK(r.turned == r0.turned);
    CHECK(r.turn.load == r0.turn.load);
    CHECK(r.turn.max_yaw_moment == r0.turn.max_yaw_moment);
    CHECK(r.turn.angle_at_max == same(r0.turn.angle_at_max));
    check_run(r.turn.run, r.turn.statistics, r0.turn.run, r0.turn.statistics);
    CHECK(r.max_yaw_moment_estimate == r0.max_yaw_moment_estimate);
  }
}

TEST_CASE("rig result file: a file with the issue's keys only reads, the extras 0 or empty", "[io][fast]") {
  const std::string path = output_file("rig_result_minimal.json");
  write_file(path, minimal_document().dump(1));
  const io::RigResultFile file = io::read_rig_result(path);
  CHECK_FALSE(file.has_settings);
  CHECK(file.info.tire == "measured tire");
  CHECK(file.info.settings.loads == std::vector<double>{2000.0, 3000.0});
  const rig::SeriesResult& s = file.series;
  CHECK(s.unloaded_radius == 0.32);
  CHECK_FALSE(s.completed);
  REQUIRE(s.loads.size() == 2);
  const rig::LoadResult& r = s.loads[1];
  CHECK(r.load == 3000.0);
  CHECK(r.statics.deflection == same(19.6e-3));
  CHECK(r.statics.centre_height == same(0.32 - 19.6e-3));
  CHECK(r.statics.contact_patch_length == same(0.150));
  CHECK(r.free_rolling.effective_radius == 0.306);
  CHECK(r.statics.kz == 2.0e5);
  CHECK(r.statics.kaz == 1900.0);
  CHECK(r.statics.fx_plus == 0.0);
  CHECK(r.free_rolling.spin_rate == 0.0);
  CHECK(r.longitudinal.slip_percent == std::vector<double>{1.0});
  CHECK(r.longitudinal.lateral_force.empty());
  CHECK(r.lateral.alpha_deg.empty());
  CHECK_FALSE(r.turned);
  const rig::LoadResult& first = s.loads[0];
  CHECK(first.lateral.aligning_moment == std::vector<double>{10.0, 15.0, 16.0});
  CHECK(first.longitudinal.wear_index == std::vector<double>{0.1, 0.2});

  // Its CSV tables: the absent columns as 0.
  const std::string directory = output_file("rig_result_minimal_csv");
  std::filesystem::create_directories(directory);
  const std::vector<std::string> files = io::write_rig_csv_files(s, directory);
  REQUIRE(files.size() == 5);
  CHECK(std::filesystem::path(files[0]).filename() == "static.csv");
  CHECK(std::filesystem::path(files[1]).filename() == "longitudinal_2000N.csv");
  CHECK(std::filesystem::path(files[2]).filename() == "lateral_2000N.csv");
  CHECK(std::filesystem::path(files[4]).filename() == "lateral_3000N.csv");
  std::ifstream lateral(files[2]);
  std::string header, row;
  std::getline(lateral, header);
  std::getline(lateral, row);
  CHECK(header == "alpha_deg,Fy_N,Mz_Nm,Fx_N,N_N,FrPower_W,wear_index_y");
  CHECK(row == "1,300,10,0,0,0,0.01");
  std::ifstream table(files[0]);
  int lines = 0;
  for (std::string line; std::getline(table, line);) ++lines;
  CHECK(lines == 3);
}

TEST_CASE("rig result file: a missing key, a wrong type or curves of differing lengths are FileErrors naming the key",
          "[io][fast]") {
  json document = minimal_document();
  document.erase("static");
  require_file_error("missing_static", document, "static");

  document = minimal_document();
  document["static"].erase("Kz_N_per_m");
  require_file_error("missing_kz", document, "static.Kz_N_per_m");

  document = minimal_document();
  document["static"]["Kx_N_per_m"] = "150000";
  require_file_error("kx_string", document, "static.Kx_N_per_m");

  document = minimal_document();
  document["loads_N"] = 2000;
  require_file_error("loads_number", document, "loads_N");

  document = minimal_document();
  document["static"]["deflection_mm"] = json::array({14.1});
  require_file_error("short_column", document, "static.deflection_mm");

  document = minimal_document();
  document["curves"][0]["longitudinal"]["Fx_N"] = json::array({500, 900, 1000});
  require_file_error("fx_length", document, "curves[0].longitudinal.Fx_N");

  document = minimal_document();
  document["curves"][1]["lateral"]["Mz_Nm"] = json::array({1.0});
  require_file_error("mz_length", document, "curves[1].lateral.Mz_Nm");

  document = minimal_document();
  document["curves"][1]["load_N"] = 2500;
  require_file_error("curve_load", document, "curves[1].load_N");

  document = minimal_document();
  document["curves"].erase(1);
  require_file_error("curve_count", document, "curves");

  document = minimal_document();
  document["curves"][0]["lateral"]["wear_index_y"][1] = nullptr;
  require_file_error("null_entry", document, "curves[0].lateral.wear_index_y[1]");

  document = minimal_document();
  document["curves"][0]["lateral"]["FrPower_w"] = json::array({1.0, 2.0, 3.0});
  require_file_error("misspelt_key", document, "curves[0].lateral.FrPower_w");

  {
    // A hub coupling survives the round trip; a negative bushing damping is refused.
    io::RigResultInfo coupled = sample_info();
    rig::HubCoupling c;
    c.hub_mass = 2.5;
    c.hub_inertia = Vector3(0.02, 0.03, 0.04);
    c.translational_stiffness = Vector3(2e5, 1.5e5, 3e5);
    c.translational_damping = Vector3(10.0, 0.0, 30.0);
    c.rotational_stiffness = Vector3(1e8, 2e8, 3e8);
    c.rotational_damping = Vector3(1.0, 2.0, 0.0);
    coupled.hub_coupling = c;
    document = json::parse(io::rig_result_json(sample_series(), coupled).dump());
    const std::string coupled_path = output_file("rig_result_hub_coupling.json");
    write_file(coupled_path, document.dump(2));
    const io::RigResultFile read = io::read_rig_result(coupled_path);
    REQUIRE(read.info.hub_coupling.has_value());
    const rig::HubCoupling& r = *read.info.hub_coupling;
    CHECK(r.hub_mass == c.hub_mass);
    CHECK(r.hub_inertia == c.hub_inertia);
    CHECK(r.translational_stiffness == c.translational_stiffness);
    CHECK(r.translational_damping == c.translational_damping);
    CHECK(r.rotational_stiffness == c.rotational_stiffness);
    CHECK(r.rotational_damping == c.rotational_damping);
    document["settings"]["hub_coupling"]["rotational_damping_Nm_s_per_rad"][1] = -2.0;
    require_file_error("hub_damping", document, "settings.hub_coupling");
    document = json::parse(io::rig_result_json(sample_series(), coupled).dump());
    document["settings"]["hub_coupling"]["hub_inertia_kg_m2"] = json::array({0.1, 0.1});
    require_file_error("hub_inertia", document, "settings.hub_coupling.hub_inertia_kg_m2");
  }

  document = json::parse(io::rig_result_json(sample_series(), sample_info()).dump());
  document["settings"]["integrator"]["rotational_accuracy_weight"] = 0.001;
  require_file_error("settings_weight", document, "settings.integrator.rotational_accuracy_weight");
  document["settings"]["integrator"].erase("rotational_accuracy_weight");  // a file written before the key
  {
    const std::string older = output_file("rig_result_without_weight.json");
    write_file(older, document.dump(2));
    CHECK(io::read_rig_result(older).info.settings.integrator.rotational_accuracy_weight == 1.0);
  }

  document = json::parse(io::rig_result_json(sample_series(), sample_info()).dump());
  document["settings"]["lateral"].erase("hold_time_s");
  require_file_error("settings_hold", document, "settings.lateral.hold_time_s");

  const std::string path = output_file("bad_rig_syntax.json");
  write_file(path, "{ \"tire\": ");
  CHECK_THROWS_AS(io::read_rig_result(path), FileError);
  CHECK_THROWS_AS(io::read_rig_result(output_file("no_such_rig.json")), FileError);
}
