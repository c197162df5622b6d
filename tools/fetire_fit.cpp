// fetire fit: the massless models of a rig result, the specification's generator (33.3.15.2):
// TMEasy fitted by least squares (massless/tmeasy_fit.hpp) and the tabular model
// (massless/tabular.hpp), both written as massless model files with the vertical properties
// of the force element, a report of the fit, the curves of both models beside the rig's points
// and their plots (Figures 33.126-33.128, tools/plot-fit.py); see commands.hpp. Its own
// translation unit like the other subcommands; it compiles without the rig or the tire.

#include "commands.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "fetire/core/error.hpp"
#include "fetire/io/massless_model_file.hpp"
#include "fetire/io/rig_curves.hpp"
#include "fetire/massless/force_element.hpp"
#include "fetire/massless/tabular.hpp"
#include "fetire/massless/tmeasy.hpp"
#include "fetire/massless/tmeasy_fit.hpp"

#include "output_directory.hpp"
#include "plot_script.hpp"

namespace fetire::cli {
namespace {

/// Points per curve of the models in fit_curves.csv: fine enough that the plotted lines show
/// the interpolants' and TMEasy's shape between the rig's levels (2 % and 2 deg apart).
constexpr std::size_t curve_grid_points = 121;

/// The value at `load` of a per-load column, linear between the rig's loads (ascending);
/// `load` lies inside them (the fit has refused a rated load outside).
double linear_in_load(const std::vector<double>& loads, const std::vector<double>& column, double load) {
  if (load <= loads.front()) return column.front();
  if (load >= loads.back()) return column.back();
  const std::size_t k = static_cast<std::size_t>(std::upper_bound(loads.begin(), loads.end(), load) - loads.begin()) - 1;
  const double t = (load - loads[k]) / (loads[k + 1] - loads[k]);
  return column[k] + t * (column[k + 1] - column[k]);
}

/// The vertical data of both model files and what they were computed from.
struct VerticalFromRig {
  massless::VerticalProperties properties;
  double deflection_at_rated_load = 0.0;  ///< m, linear in load between the rig's deflections
  double rig_tangent_stiffness = 0.0;     ///< the rig's Kz (a tangent, dF/dz) at the rated load, N/m
};

/// R0 and the rolling radii are the rig's. Kz is the SECANT stiffness F_N / deflection(F_N): the
/// force element's spring Fz = Kz dz is linear through dz = 0 (force_element.hpp (W3)), so the
/// secant is the one Kz with which it sits at the rig's static deflection under the rated load;
/// the rig's Kz is the tangent there (the tire stiffens with load), and as a linear spring it
/// would put the static deflection 13 % short on the bundled tire.
VerticalFromRig vertical_from_rig(const io::RigCurves& rig, const std::string& rig_file, double rated_load,
                                  double vertical_damping) {
  VerticalFromRig out;
  for (std::size_t k = 0; k < rig.loads_N.size(); ++k)
    if (!(rig.deflection_m[k] > 0.0))
      throw FileError(rig_file, "static.deflection_mm[" + std::to_string(k) + "]",
                      massless::detail::number(1e3 * rig.deflection_m[k]),
                      "a deflection > 0 (the vertical stiffness is the load over it)");
  out.deflection_at_rated_load = linear_in_load(rig.loads_N, rig.deflection_m, rated_load);
  out.rig_tangent_stiffness = linear_in_load(rig.loads_N, rig.Kz_N_per_m, rated_load);
  massless::VerticalProperties& v = out.properties;
  v.unloaded_radius = rig.R0_m;
  v.vertical_stiffness = rated_load / out.deflection_at_rated_load;
  v.vertical_damping = vertical_damping;
  v.rolling_radius_loads = rig.loads_N;
  v.rolling_radius = rig.effective_radius_m;
  v.validate();
  return out;
}

/// RMS of the tabular model minus the rig at the rig's points of one curve: 0 up to rounding,
/// since the tabular model passes through its points (P1); computed, not assumed, so that the
/// report shows it (Figure 33.126).
struct TabularResiduals {
  double Fx = 0.0, Fy = 0.0, Mz = 0.0;
};

TabularResiduals tabular_residuals(const massless::TabularModel& model, const massless::TabularLoadCurves& rig) {
  TabularResiduals r;
  for (std::size_t i = 0; i < rig.sx_percent.size(); ++i) {
    const double e = massless::tabular_forces(model, rig.load_N, massless::longitudinal_slip(rig.sx_percent[i]), 0.0).Fx -
                     rig.Fx_N[i];
    r.Fx += e * e / static_cast<double>(rig.sx_percent.size());
  }
  for (std::size_t i = 0; i < rig.alpha_deg.size(); ++i) {
    const massless::TabularForces f =
        massless::tabular_forces(model, rig.load_N, 0.0, massless::lateral_slip(rig.alpha_deg[i]));
    r.Fy += (f.Fy - rig.Fy_N[i]) * (f.Fy - rig.Fy_N[i]) / static_cast<double>(rig.alpha_deg.size());
    r.Mz += (f.Mz - rig.Mz_Nm[i]) * (f.Mz - rig.Mz_Nm[i]) / static_cast<double>(rig.alpha_deg.size());
  }
  r.Fx = std::sqrt(r.Fx);
  r.Fy = std::sqrt(r.Fy);
  r.Mz = std::sqrt(r.Mz);
  return r;
}

nlohmann::ordered_json curve_fit_json(const massless::TMeasyCurveFit& c, double tabular_rms) {
  nlohmann::ordered_json j;
  j["points"] = c.points;
  j["rms"] = c.rms;
  j["max_abs"] = c.max_abs;
  j["relative_rms"] = c.relative_rms;
  j["peak_beyond_data"] = c.peak_beyond_data;
  j["saturation_beyond_data"] = c.saturation_beyond_data;
  j["tabular_rms"] = tabular_rms;
  return j;
}

void write_json(const std::string& file, const nlohmann::ordered_json& document) {
  std::ofstream out(file);
  if (!out) throw FileError(file, "(file)", "'" + file + "'", "a writable file");
  out << document.dump(2) << '\n';
  if (!out) throw FileError(file, "(file)", "'" + file + "'", "a writable file (writing failed)");
}

/// fit_curves.csv: per load and curve the rig's points (the free-rolling value at zero slip
/// among them) and both models on a grid from zero to the last tested slip, in the rig's units
/// (s_x in %, alpha in deg), one value per row, so that plot-fit.py needs no model code.
void write_curves_csv(const std::string& file, const io::RigCurves& rig, const massless::TabularModel& tabular,
                      const massless::TMeasyFitResult& fit) {
  std::ofstream out(file);
  if (!out) throw FileError(file, "(file)", "'" + file + "'", "a writable file");
  out << std::setprecision(std::numeric_limits<double>::max_digits10);
  out << "load_N,curve,level,kind,value\n";
  const auto row = [&](double load, const char* curve, double level, const char* kind, double value) {
    out << load << ',' << curve << ',' << level << ',' << kind << ',' << value << '\n';
  };
  for (std::size_t k = 0; k < rig.curves.size(); ++k) {
    const massless::TabularLoadCurves& c = rig.curves[k];
    const massless::TMeasyFitLoad& fitted = fit.loads[k];  // its free-rolling values (F5)
    const double load = c.load_N;
    if (c.free_rolling_Fx_N) row(load, "Fx", 0.0, "rig", *c.free_rolling_Fx_N);
    for (std::size_t i = 0; i < c.sx_percent.size(); ++i) row(load, "Fx", c.sx_percent[i], "rig", c.Fx_N[i]);
    if (c.free_rolling_Fy_N) row(load, "Fy", 0.0, "rig", *c.free_rolling_Fy_N);
    if (c.free_rolling_Mz_Nm) row(load, "Mz", 0.0, "rig", *c.free_rolling_Mz_Nm);
    for (std::size_t i = 0; i < c.alpha_deg.size(); ++i) {
      row(load, "Fy", c.alpha_deg[i], "rig", c.Fy_N[i]);
      row(load, "Mz", c.alpha_deg[i], "rig", c.Mz_Nm[i]);
    }
    const double last_sx = c.sx_percent.back(), last_alpha = c.alpha_deg.back();
    for (std::size_t i = 0; i < curve_grid_points; ++i) {
      const double t = static_cast<double>(i) / static_cast<double>(curve_grid_points - 1);
      const double sx_percent = t * last_sx, alpha_deg = t * last_alpha;
      const double sx = massless::longitudinal_slip(sx_percent), sy = massless::lateral_slip(alpha_deg);
      const massless::TabularForces tx = massless::tabular_forces(tabular, load, sx, 0.0);
      const massless::TabularForces ty = massless::tabular_forces(tabular, load, 0.0, sy);
      const massless::TMeasyForces mx = massless::tmeasy_forces(fit.parameters, load, sx, 0.0);
      const massless::TMeasyForces my = massless::tmeasy_forces(fit.parameters, load, 0.0, sy);
      row(load, "Fx", sx_percent, "tabular", tx.Fx);
      row(load, "Fx", sx_percent, "tmeasy", mx.Fx);
      row(load, "Fx", sx_percent, "tmeasy_plus_free_rolling", mx.Fx + fitted.free_rolling_Fx_N);
      row(load, "Fy", alpha_deg, "tabular", ty.Fy);
      row(load, "Fy", alpha_deg, "tmeasy", my.Fy);
      row(load, "Fy", alpha_deg, "tmeasy_plus_free_rolling", my.Fy + fitted.free_rolling_Fy_N);
      row(load, "Mz", alpha_deg, "tabular", ty.Mz);
      row(load, "Mz", alpha_deg, "tmeasy", my.Mz);
      row(load, "Mz", alpha_deg, "tmeasy_plus_free_rolling", my.Mz + fitted.free_rolling_Mz_Nm);
    }
  }
  if (!out) throw FileError(file, "(file)", "'" + file + "'", "a writable file (writing failed)");
}

std::string beyond_data(const massless::TMeasyCurveFit& c, bool moment) {
  std::string out;
  if (c.peak_beyond_data) out += moment ? "s_Q^0" : "peak";
  if (c.saturation_beyond_data) out += std::string(out.empty() ? "" : ", ") + (moment ? "end of trail" : "sliding");
  return out.empty() ? "-" : out;
}

void print_residuals(std::ostream& out, const massless::TMeasyFitResult& fit, const std::vector<TabularResiduals>& tab) {
  out << "  residuals per load and curve: TMEasy about the free-rolling values (docs/theory/massless.md (F1), (F5)),\n"
         "  the tabular model at the rig's points; 'beyond data': the fitted peak or end lies past the last slip\n";
  out << "    " << std::left << std::setw(10) << "load [N]" << std::setw(11) << "curve" << std::right << std::setw(7)
      << "points" << std::setw(14) << "TMEasy rms" << std::setw(11) << "relative" << std::setw(14) << "max |rig-F0|"
      << std::setw(14) << "tabular rms" << "  " << std::left << "beyond data" << std::right << '\n';
  for (std::size_t k = 0; k < fit.loads.size(); ++k) {
    const massless::TMeasyFitLoad& l = fit.loads[k];
    const struct {
      const char* name;
      const massless::TMeasyCurveFit& c;
      double tabular;
      const char* unit;
    } curves[] = {{"Fx(s_x)", l.Fx, tab[k].Fx, " N"}, {"Fy(alpha)", l.Fy, tab[k].Fy, " N"},
                  {"Mz(alpha)", l.Mz, tab[k].Mz, " N m"}};
    for (const auto& c : curves) {
      const bool moment = c.name[0] == 'M';
      std::ostringstream rms, largest, tabular;
      rms << std::fixed << std::setprecision(moment ? 2 : 1) << c.c.rms << c.unit;
      largest << std::fixed << std::setprecision(moment ? 2 : 1) << c.c.max_abs << c.unit;
      tabular << std::setprecision(2) << c.tabular << c.unit;
      std::ostringstream relative;
      relative << std::fixed << std::setprecision(2) << 100.0 * c.c.relative_rms << " %";
      out << "    " << std::left << std::setw(10) << l.load_N << std::setw(11) << c.name << std::right << std::setw(7)
          << c.c.points << std::setw(14) << rms.str() << std::setw(11) << relative.str() << std::setw(14)
          << largest.str() << std::setw(14) << tabular.str() << "  " << beyond_data(c.c, moment) << '\n';
    }
  }
}

} // namespace

int run_fit(const FitCommand& c) {
  // The options first, each named as on the command line; then the file, whose errors name it.
  require_argument(std::isfinite(c.rated_load) && c.rated_load > 0.0, "--rated-load [N]", c.rated_load,
                   "a finite load > 0 inside the rig's tested loads (the option is required)");
  require_argument(c.nMz == 1 || c.nMz == 2, "--nmz", c.nMz,
                   "1 (Rill's trail law) or 2 (the specification's modification, 33.3.15.4)");
  const bool automatic = c.sG_x == 0.0 && c.sG_y == 0.0;
  require_argument(automatic || (std::isfinite(c.sG_x) && c.sG_x > 0.0 && std::isfinite(c.sG_y) && c.sG_y > 0.0),
                   "--sgx, --sgy", massless::detail::number(c.sG_x) + ", " + massless::detail::number(c.sG_y),
                   "both > 0, or both 0 for Rill's automatic normalisation (T4)");
  require_argument(std::isfinite(c.weight_Mz) && c.weight_Mz > 0.0, "--weight-mz", c.weight_Mz, "a finite weight > 0");
  require_argument(std::isfinite(c.vertical_damping) && c.vertical_damping >= 0.0, "--vertical-damping [N s/m]",
                   c.vertical_damping, "a finite damping >= 0");
  require_argument(c.max_iterations >= 1, "--max-iterations", c.max_iterations, "an iteration limit >= 1");

  const io::RigCurves rig = io::read_rig_curves(c.rig_file);

  // 1. TMEasy by least squares over every tested load (33.3.15.2, 33.3.15.4); the fit refuses a
  //    rated load outside the tested loads, too few points, a flat curve.
  massless::TMeasyFitOptions options;
  options.rated_load = c.rated_load;
  options.nMz = c.nMz;
  options.sG_x = c.sG_x;
  options.sG_y = c.sG_y;
  options.weight_Mz = c.weight_Mz;
  options.max_iterations = c.max_iterations;
  const massless::TMeasyFitResult fit = massless::fit_tmeasy({rig.curves, rig.contact_patch_length_m}, options);

  // 2. The tabular model: the rig's points themselves (33.3.15.3), with the same sG.
  const massless::TabularModel tabular = massless::make_tabular_model(rig.curves, c.sG_x, c.sG_y);
  std::vector<TabularResiduals> tabular_rms;
  for (const massless::TabularLoadCurves& curves : rig.curves) tabular_rms.push_back(tabular_residuals(tabular, curves));

  // 3. The vertical tire of both files: the spec's rated load "is also used when generating the
  //    tabular model" (33.3.15.2); here it sets the secant stiffness.
  const VerticalFromRig vertical = vertical_from_rig(rig, c.rig_file, c.rated_load, c.vertical_damping);

  const std::filesystem::path directory = c.out_dir.empty() ? default_directory("fit", rig.tire) : c.out_dir;
  std::error_code made;
  std::filesystem::create_directories(directory, made);
  if (made)
    throw FileError(directory.string(), "(directory)", "'" + directory.string() + "'",
                    "a directory that can be created (" + made.message() + ")");
  const std::string tabular_file = (directory / "tabular.json").string();
  const std::string tmeasy_file = (directory / ("tmeasy_nmz" + std::to_string(c.nMz) + ".json")).string();
  const std::string report_file = (directory / "fit.json").string();
  const std::string curves_file = (directory / "fit_curves.csv").string();

  io::MasslessModelFile tmeasy_content{rig.tire, c.rig_file, vertical.properties, fit.parameters};
  io::MasslessModelFile tabular_content{rig.tire, c.rig_file, vertical.properties, tabular};
  io::write_massless_model(tabular_file, tabular_content);
  io::write_massless_model(tmeasy_file, tmeasy_content);
  write_curves_csv(curves_file, rig, tabular, fit);

  // 4. The report (docs/file-formats.md, "Fit output").
  nlohmann::ordered_json report;
  report["rig_file"] = c.rig_file;
  report["tire"] = rig.tire;
  report["rated_load_N"] = c.rated_load;
  report["nMz"] = c.nMz;
  report["sG_x"] = c.sG_x;
  report["sG_y"] = c.sG_y;
  report["weights"] = {{"Fx", options.weight_Fx}, {"Fy", options.weight_Fy}, {"Mz", options.weight_Mz}};
  report["max_iterations"] = options.max_iterations;
  report["ipopt_status"] = fit.ipopt_status;
  report["iterations"] = fit.iterations;
  report["cost"] = fit.cost;
  report["converged"] = fit.converged;
  report["unknowns_at_bounds"] = fit.unknowns_at_bounds;
  report["last_evaluation_failure"] = fit.last_evaluation_failure;
  nlohmann::ordered_json& v = report["vertical"];
  v["R0_m"] = vertical.properties.unloaded_radius;
  v["Kz_N_per_m"] = vertical.properties.vertical_stiffness;
  v["deflection_at_rated_load_m"] = vertical.deflection_at_rated_load;
  v["rig_tangent_Kz_at_rated_load_N_per_m"] = vertical.rig_tangent_stiffness;
  v["Dz_N_s_per_m"] = vertical.properties.vertical_damping;
  nlohmann::ordered_json& loads = report["loads"] = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < fit.loads.size(); ++k) {
    const massless::TMeasyFitLoad& l = fit.loads[k];
    nlohmann::ordered_json j;
    j["load_N"] = l.load_N;
    j["free_rolling_Fx_N"] = l.free_rolling_Fx_N;
    j["free_rolling_Fy_N"] = l.free_rolling_Fy_N;
    j["free_rolling_Mz_Nm"] = l.free_rolling_Mz_Nm;
    j["contact_length_m"] = l.contact_length_m;
    j["model_contact_length_m"] = l.model_contact_length_m;
    j["Fx"] = curve_fit_json(l.Fx, tabular_rms[k].Fx);
    j["Fy"] = curve_fit_json(l.Fy, tabular_rms[k].Fy);
    j["Mz"] = curve_fit_json(l.Mz, tabular_rms[k].Mz);
    loads.push_back(std::move(j));
  }
  // The parameters as the TMEasy file has them (one schema: docs/file-formats.md).
  const nlohmann::ordered_json tmeasy_json = io::massless_model_json(tmeasy_content);
  nlohmann::ordered_json& parameters = report["parameters"];
  for (const char* key : {"rated_load_N", "nMz", "sG_x", "sG_y", "rated", "doubled"}) parameters[key] = tmeasy_json[key];
  report["files"] = {{"tabular", tabular_file}, {"tmeasy", tmeasy_file}, {"curves", curves_file}};
  write_json(report_file, report);

  // 5. What was done, on stdout.
  std::cout << std::setprecision(6) << "fit: " << rig.tire << " (" << c.rig_file << ")\n"
            << "  loads:";
  for (double load : rig.loads_N) std::cout << ' ' << load;
  std::cout << " N; rated load F_N = " << c.rated_load << " N, nMz = " << c.nMz << ", sG "
            << (automatic ? std::string("automatic (Rill's (T4))")
                          : "x " + massless::detail::number(c.sG_x) + ", y " + massless::detail::number(c.sG_y))
            << ", weights Fx " << options.weight_Fx << ", Fy " << options.weight_Fy << ", Mz " << options.weight_Mz
            << '\n'
            << "  TMEasy fit: " << fit.ipopt_status << " after " << fit.iterations << " iterations, cost " << fit.cost
            << (fit.converged ? " (converged)" : " (NOT converged)") << '\n'
            << "  unknowns at their bounds:";
  if (fit.unknowns_at_bounds.empty()) std::cout << " none";
  for (std::size_t i = 0; i < fit.unknowns_at_bounds.size(); ++i)
    std::cout << (i == 0 ? " " : "; ") << fit.unknowns_at_bounds[i];
  std::cout << '\n';
  print_residuals(std::cout, fit, tabular_rms);
  std::cout << "  vertical: R0 " << vertical.properties.unloaded_radius << " m, Kz " << vertical.properties.vertical_stiffness
            << " N/m (secant F_N / deflection " << 1e3 * vertical.deflection_at_rated_load
            << " mm; the rig's tangent Kz at F_N " << vertical.rig_tangent_stiffness << " N/m), Dz "
            << vertical.properties.vertical_damping << " N s/m (--vertical-damping: the rig does not measure it)\n"
            << "  files:\n    " << tabular_file << "\n    " << tmeasy_file << "\n    " << report_file << "\n    "
            << curves_file << '\n';

  if (c.plots && run_plot_script("fetire fit", "plot-fit.py", {report_file}))
    for (const char* png : {"Fx_sx_fit.png", "Fy_alpha_fit.png", "Mz_alpha_fit.png"})
      std::cout << "    " << (directory / png).string() << '\n';

  if (!fit.converged) {
    std::cerr << "fetire fit: the TMEasy fit did not converge: Ipopt's status " << fit.ipopt_status << " after "
              << fit.iterations << " iterations";
    if (!fit.last_evaluation_failure.empty())
      std::cerr << " (the model was last undefined at a trial point: " << fit.last_evaluation_failure << ")";
    std::cerr << ".\nfetire fit: the files are written, but " << tmeasy_file
              << " is not a least-squares minimiser; the residuals above say how far it is from the rig\n";
    return 2;
  }
  return 0;
}

} // namespace fetire::cli
