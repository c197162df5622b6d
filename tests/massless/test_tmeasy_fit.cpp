// The TMEasy fit (docs/theory/massless.md, "Fitting TMEasy to the rig (33.3.15.2)"): the
// bounded least-squares wrapper on problems with known answers, the recovery of known TMEasy
// parameters from curves made by tmeasy_forces, the fit of the bundled rig result with nMz 1
// and 2, and bad input refused by name.
#include "fetire/massless/tmeasy_fit.hpp"
#include "fetire/io/rig_curves.hpp"
#include "fetire/solve/ipopt_least_squares.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../support/require_argument_error.hpp"
#include "massless_samples.hpp"

using namespace fetire;
using namespace fetire::massless;

namespace {

const std::string bundled_rig = std::string(FETIRE_DATA_DIR) + "/rig-results/195_70R15.json";

// ---------------------------------------------------------------- least squares

// y = a exp(b t) + c at 12 points, exact for a = 2, b = -1.3, c = 0.5.
solve::BoundedLeastSquaresProblem exponential_problem() {
  solve::BoundedLeastSquaresProblem problem;
  problem.residual_count = 12;
  problem.residual = [](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
    for (int i = 0; i < 12; ++i) {
      const double t = 0.25 * i;
      r[i] = p[0] * std::exp(p[1] * t) + p[2] - (2.0 * std::exp(-1.3 * t) + 0.5);
    }
  };
  problem.lower_bounds = Eigen::Vector3d(0.1, -10.0, -5.0);
  problem.upper_bounds = Eigen::Vector3d(10.0, 0.0, 5.0);
  return problem;
}

// Rosenbrock as least squares, r = (10 (p2 - p1^2), 1 - p1), minimum (1, 1); with p1 <= 0.5
// the bound is active and the minimum is (0.5, 0.25): p2 = p1^2 zeroes r1 for any p1, and
// (1 - p1)^2 falls up to p1 = 1. Cost there 0.5 (1 - 0.5)^2 = 0.125.
solve::BoundedLeastSquaresProblem rosenbrock_problem(double upper_p1) {
  solve::BoundedLeastSquaresProblem problem;
  problem.residual_count = 2;
  problem.residual = [](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
    r[0] = 10.0 * (p[1] - p[0] * p[0]);
    r[1] = 1.0 - p[0];
  };
  problem.jacobian = [](const Eigen::VectorXd& p, Eigen::MatrixXd& J) {
    J << -20.0 * p[0], 10.0, -1.0, 0.0;
  };
  problem.lower_bounds = Eigen::Vector2d(-2.0, -2.0);
  problem.upper_bounds = Eigen::Vector2d(upper_p1, 2.0);
  return problem;
}

// ---------------------------------------------------------------- TMEasy recovery

// A physical TMEasy at F_N = 3 kN and 6 kN (p = dF0 sM / FM - 2 between 1 and 1.7).
TMeasyParameters known_tmeasy(int nMz) {
  TMeasyParameters p = test::sample_tmeasy(nMz);
  if (nMz == 2) p.rated.trail.slip_at_vanishing = p.rated.trail.slip_at_zero_trail;
  if (nMz == 2) p.doubled.trail.slip_at_vanishing = p.doubled.trail.slip_at_zero_trail;
  return p;
}

// The rig's curves that the model gives at `loads`, with free-rolling offsets added (the fit
// must take them off again), slips wide enough to show the peaks and the sliding.
TMeasyFitCurves curves_of(const TMeasyParameters& p, const std::vector<double>& loads) {
  const std::vector<double> sx = {1, 2, 3, 4, 5, 6, 8, 10, 12, 14, 17, 20, 25, 30, 40, 50, 60, 70, 80, 90, 99};
  const std::vector<double> alpha = {1, 2, 3, 4, 5, 6, 7, 8, 10, 12, 14, 16, 18, 20, 23, 26, 30, 35, 40, 45, 50, 55, 60};
  TMeasyFitCurves c;
  for (double Fz : loads) {
    TabularLoadCurves r;
    r.load_N = Fz;
    r.free_rolling_Fx_N = -30.0;
    r.free_rolling_Fy_N = 80.0;
    r.free_rolling_Mz_Nm = -2.0;
    r.sx_percent = sx;
    for (double s : sx) r.Fx_N.push_back(*r.free_rolling_Fx_N + tmeasy_forces(p, Fz, longitudinal_slip(s), 0.0).Fx);
    r.alpha_deg = alpha;
    for (double a : alpha) {
      const TMeasyForces f = tmeasy_forces(p, Fz, 0.0, lateral_slip(a));
      r.Fy_N.push_back(*r.free_rolling_Fy_N + f.Fy);
      r.Mz_Nm.push_back(*r.free_rolling_Mz_Nm + f.Mz);
    }
    c.loads.push_back(r);
    c.contact_length_m.push_back(tmeasy_at_load(p, Fz).contact_length);
  }
  return c;
}

// Every parameter moved by 6 .. 15 %, the curves kept valid (dF0 up, FM down keeps p >= 0).
TMeasyParameters perturbed(TMeasyParameters p) {
  for (int j = 0; j < 2; ++j) {
    TMeasyLoadPoint& lp = j == 0 ? p.rated : p.doubled;
    const double sign = j == 0 ? 1.0 : -1.0;
    for (TMeasyCurve* c : {&lp.x, &lp.y}) {
      c->initial_slope *= 1.15;
      c->maximum *= 0.9;
      c->slip_at_maximum *= 1.0 + 0.08 * sign;
      c->slip_at_sliding *= 1.0 - 0.1 * sign;
      c->sliding *= 0.85;
    }
    lp.trail.ratio_at_zero *= 1.0 + 0.1 * sign;
    lp.trail.slip_at_zero_trail *= 1.0 - 0.06 * sign;
    lp.trail.slip_at_vanishing = p.nMz == 1 ? lp.trail.slip_at_vanishing * (1.0 + 0.12 * sign)
                                            : lp.trail.slip_at_zero_trail;
  }
  return p;
}

// Each TMEasy number of `got` against `want`, relative.
std::vector<std::pair<std::string, double>> relative_errors(const TMeasyParameters& got, const TMeasyParameters& want) {
  std::vector<std::pair<std::string, double>> out;
  const auto add = [&](const std::string& name, double g, double w) { out.emplace_back(name, std::abs(g - w) / std::abs(w)); };
  for (int j = 0; j < 2; ++j) {
    const TMeasyLoadPoint& a = j == 0 ? got.rated : got.doubled;
    const TMeasyLoadPoint& b = j == 0 ? want.rated : want.doubled;
    const std::string at = j == 0 ? " at F_N" : " at 2 F_N";
    for (int d = 0; d < 2; ++d) {
      const TMeasyCurve& ca = d == 0 ? a.x : a.y;
      const TMeasyCurve& cb = d == 0 ? b.x : b.y;
      const std::string x = d == 0 ? "x" : "y";
      add("dF0" + x + at, ca.initial_slope, cb.initial_slope);
      add("sM" + x + at, ca.slip_at_maximum, cb.slip_at_maximum);
      add("FM" + x + at, ca.maximum, cb.maximum);
      add("sS" + x + at, ca.slip_at_sliding, cb.slip_at_sliding);
      add("FS" + x + at, ca.sliding, cb.sliding);
    }
    add("(n/L)_0" + at, a.trail.ratio_at_zero, b.trail.ratio_at_zero);
    add("s_Q^0" + at, a.trail.slip_at_zero_trail, b.trail.slip_at_zero_trail);
    if (want.nMz == 1) add("s_Q^E" + at, a.trail.slip_at_vanishing, b.trail.slip_at_vanishing);
    add("L" + at, a.contact_length, b.contact_length);
  }
  return out;
}

// ---------------------------------------------------------------- bundled rig result

TMeasyFitCurves fit_input(const io::RigCurves& rig) { return {rig.curves, rig.contact_patch_length_m}; }

std::string report(const TMeasyFitResult& fit) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(4);
  const TMeasyParameters& p = fit.parameters;
  out << "nMz = " << p.nMz << ": Ipopt " << fit.ipopt_status << ", " << fit.iterations << " iterations, cost "
      << std::scientific << fit.cost << std::fixed << "\n";
  if (!fit.last_evaluation_failure.empty()) out << "  last evaluation failure: " << fit.last_evaluation_failure << "\n";
  for (const TMeasyFitLoad& l : fit.loads) {
    out << "  load " << l.load_N << " N (offsets Fx " << l.free_rolling_Fx_N << " N, Fy " << l.free_rolling_Fy_N
        << " N, Mz " << l.free_rolling_Mz_Nm << " N m; L rig " << l.contact_length_m << " m, model "
        << l.model_contact_length_m << " m)\n";
    for (const auto& [name, c] : {std::pair{"Fx", &l.Fx}, std::pair{"Fy", &l.Fy}, std::pair{"Mz", &l.Mz}})
      out << "    " << name << ": rms " << c->rms << " (" << 100.0 * c->relative_rms << " % of " << c->max_abs
          << "), peak beyond data " << c->peak_beyond_data << ", end beyond data " << c->saturation_beyond_data << "\n";
  }
  for (const auto& [name, lp] : {std::pair{"F_N", &p.rated}, std::pair{"2 F_N", &p.doubled}}) {
    out << "  at " << name << ":\n";
    for (const auto& [d, c] : {std::pair{"x", &lp->x}, std::pair{"y", &lp->y}})
      out << "    " << d << ": dF0 " << c->initial_slope << ", sM " << c->slip_at_maximum << ", FM " << c->maximum
          << ", sS " << c->slip_at_sliding << ", FS " << c->sliding << "\n";
    out << "    trail: (n/L)_0 " << lp->trail.ratio_at_zero << ", s_Q^0 " << lp->trail.slip_at_zero_trail << ", s_Q^E "
        << lp->trail.slip_at_vanishing << ", L " << lp->contact_length << "\n";
  }
  out << "  unknowns at bounds:";
  for (const std::string& name : fit.unknowns_at_bounds) out << " [" << name << "]";
  out << "\n";
  return out.str();
}

// The conditions of a physical curve (tmeasy.hpp, TMeasyCurve::validate) checked one by one.
void check_physical(const TMeasyCurve& c) {
  CHECK(c.slip_at_maximum > 0.0);
  CHECK(c.slip_at_maximum < c.slip_at_sliding);
  CHECK(c.sliding > 0.0);
  CHECK(c.sliding <= c.maximum);
  CHECK(c.initial_slope >= 2.0 * c.maximum / c.slip_at_maximum * (1.0 - 1e-12));
}

TMeasyFitResult fit_bundled(int nMz) {
  static const io::RigCurves rig = io::read_rig_curves(bundled_rig);
  TMeasyFitOptions options;
  options.rated_load = 3000.0;
  options.nMz = nMz;
  return fit_tmeasy(fit_input(rig), options);
}

double mz_rms(const TMeasyFitResult& fit) {
  double sum = 0.0;
  std::size_t n = 0;
  for (const TMeasyFitLoad& l : fit.loads) {
    sum += l.Mz.rms * l.Mz.rms * static_cast<double>(l.Mz.points);
    n += l.Mz.points;
  }
  return std::sqrt(sum / static_cast<double>(n));
}

std::string output_path(const std::string& name) { return std::string(FETIRE_TEST_OUTPUT_DIR) + "/" + name; }

nlohmann::json bundled_json() {
  std::ifstream in(bundled_rig);
  return nlohmann::json::parse(in);
}

std::string write_json(const nlohmann::json& j, const std::string& name) {
  const std::string path = output_path(name);
  std::ofstream(path) << j.dump(1);
  return path;
}

template <typename F>
std::string file_error_message(F&& f) {
  try {
    f();
  } catch (const FileError& e) {
    return e.what();
  }
  return "(no FileError thrown)";
}

} // namespace

// ---------------------------------------------------------------- least squares

TEST_CASE("least squares by Ipopt recovers an exponential with finite-difference Jacobians", "[massless][fast]") {
  const solve::BoundedLeastSquaresProblem problem = exponential_problem();
  const solve::LeastSquaresResult r = solve::solve_least_squares_with_ipopt(problem, Eigen::Vector3d(1.0, -0.5, 0.0));
  INFO("status " << r.status_name << ", iterations " << r.iterations << ", cost " << r.cost);
  CHECK(r.converged);
  CHECK(r.status_name == "Solve_Succeeded");
  CHECK(r.parameters[0] == Approx(2.0).epsilon(1e-6));
  CHECK(r.parameters[1] == Approx(-1.3).epsilon(1e-6));
  CHECK(r.parameters[2] == Approx(0.5).epsilon(1e-6));
  CHECK(r.cost < 1e-14);
  CHECK(r.residuals.size() == 12);
  CHECK(r.residuals.cwiseAbs().maxCoeff() < 1e-7);
  CHECK(r.iterations > 0);
  CHECK(r.residual_evaluations > r.jacobian_evaluations);  // differences call the residual
}

TEST_CASE("least squares by Ipopt stops on an active bound of the Rosenbrock function", "[massless][fast]") {
  SECTION("unbounded minimum (1, 1)") {
    const solve::LeastSquaresResult r =
        solve::solve_least_squares_with_ipopt(rosenbrock_problem(2.0), Eigen::Vector2d(-1.2, 1.0));
    INFO("status " << r.status_name << ", iterations " << r.iterations);
    CHECK(r.converged);
    CHECK(r.parameters[0] == Approx(1.0).epsilon(1e-7));
    CHECK(r.parameters[1] == Approx(1.0).epsilon(1e-7));
    CHECK(r.cost < 1e-16);
  }
  SECTION("p1 <= 0.5: minimum (0.5, 0.25) on the bound, cost 0.125") {
    const solve::LeastSquaresResult r =
        solve::solve_least_squares_with_ipopt(rosenbrock_problem(0.5), Eigen::Vector2d(-1.2, 1.0));
    INFO("status " << r.status_name << ", iterations " << r.iterations);
    CHECK(r.converged);
    CHECK(r.parameters[0] <= 0.5);
    CHECK(r.parameters[0] == Approx(0.5).epsilon(1e-7));
    CHECK(r.parameters[1] == Approx(0.25).epsilon(1e-7));
    CHECK(r.cost == Approx(0.125).epsilon(1e-7));
    CHECK(r.residuals[1] == Approx(0.5).epsilon(1e-7));
  }
  SECTION("weights scale the residuals: w = (1, 2) doubles r2") {
    solve::BoundedLeastSquaresProblem problem = rosenbrock_problem(0.5);
    problem.weights = Eigen::Vector2d(1.0, 2.0);
    const solve::LeastSquaresResult r = solve::solve_least_squares_with_ipopt(problem, Eigen::Vector2d(0.0, 0.0));
    CHECK(r.converged);
    CHECK(r.parameters[0] == Approx(0.5).epsilon(1e-7));
    CHECK(r.cost == Approx(0.5 * 4.0 * 0.25).epsilon(1e-7));
  }
}

TEST_CASE("least squares by Ipopt refuses bad sizes, bounds and starts by name", "[massless][fast]") {
  const Eigen::Vector2d start(0.0, 0.0);
  SECTION("bounds of the wrong size") {
    solve::BoundedLeastSquaresProblem problem = rosenbrock_problem(0.5);
    problem.lower_bounds = Eigen::Vector3d::Zero();
    test::require_argument_error([&] { solve::solve_least_squares_with_ipopt(problem, start); },
                                 {"lower_bounds.size()", "3", "2 (one per parameter)"});
  }
  SECTION("lower above upper") {
    solve::BoundedLeastSquaresProblem problem = rosenbrock_problem(-3.0);
    test::require_argument_error([&] { solve::solve_least_squares_with_ipopt(problem, start); },
                                 {"upper_bounds[0]", "-3", ">= lower_bounds[0]"});
  }
  SECTION("start outside the bounds") {
    test::require_argument_error(
        [&] { solve::solve_least_squares_with_ipopt(rosenbrock_problem(0.5), Eigen::Vector2d(0.7, 0.0)); },
        {"start[0]", "0.7", "inside the bounds"});
  }
  SECTION("weights of the wrong size and a residual count of 0") {
    solve::BoundedLeastSquaresProblem problem = rosenbrock_problem(0.5);
    problem.weights = Eigen::Vector3d::Ones();
    test::require_argument_error([&] { solve::solve_least_squares_with_ipopt(problem, start); },
                                 {"weights.size()", "3", "one per residual"});
    problem = rosenbrock_problem(0.5);
    problem.residual_count = 0;
    test::require_argument_error([&] { solve::solve_least_squares_with_ipopt(problem, start); },
                                 {"residual_count", "0", ">= 1"});
  }
  SECTION("an exception of the residual comes back unchanged") {
    solve::BoundedLeastSquaresProblem problem = rosenbrock_problem(0.5);
    int calls = 0;
    problem.residual = [&calls](const Eigen::VectorXd& p, Eigen::VectorXd& r) {
      if (++calls > 3) throw std::logic_error("the residual's own error");
      r[0] = 10.0 * (p[1] - p[0] * p[0]);
      r[1] = 1.0 - p[0];
    };
    CHECK_THROWS_WITH(solve::solve_least_squares_with_ipopt(problem, start), "the residual's own error");
  }
}

// ---------------------------------------------------------------- TMEasy

TEST_CASE("the TMEasy fit recovers known parameters within 1 percent for nMz 1 and 2", "[massless][fast]") {
  for (int nMz : {1, 2}) {
    const TMeasyParameters truth = known_tmeasy(nMz);
    const TMeasyFitCurves curves = curves_of(truth, {3000.0, 4500.0, 6000.0});
    for (bool from_data : {false, true}) {
      TMeasyFitOptions options;
      options.rated_load = 3000.0;
      options.nMz = nMz;
      if (!from_data) options.start = perturbed(truth);
      const auto t0 = std::chrono::steady_clock::now();
      const TMeasyFitResult fit = fit_tmeasy(curves, options);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::cout << "recovery nMz = " << nMz << (from_data ? ", start from the data" : ", perturbed start") << ": "
                << fit.ipopt_status << ", " << fit.iterations << " iterations, " << seconds << " s, cost " << fit.cost;
      double worst = 0.0;
      std::string worst_name;
      for (const auto& [name, e] : relative_errors(fit.parameters, truth))
        if (e >= worst) worst = e, worst_name = name;
      std::cout << ", largest relative error " << worst << " (" << worst_name << ")\n";
      INFO("nMz " << nMz << (from_data ? ", start from the data" : ", perturbed start") << "\n" << report(fit));
      CHECK(fit.converged);
      for (const auto& [name, e] : relative_errors(fit.parameters, truth)) {
        INFO(name << ": relative error " << e);
        CHECK(e < 0.01);
      }
      for (const TMeasyFitLoad& l : fit.loads) {
        CHECK(l.free_rolling_Fx_N == -30.0);
        CHECK(l.free_rolling_Fy_N == 80.0);
        CHECK(l.free_rolling_Mz_Nm == -2.0);
        CHECK(l.Fx.relative_rms < 1e-4);
        CHECK(l.Fy.relative_rms < 1e-4);
        CHECK(l.Mz.relative_rms < 1e-4);
        CHECK_FALSE(l.Fx.peak_beyond_data);  // the slips reach beyond sS at every load
        CHECK_FALSE(l.Fx.saturation_beyond_data);
        CHECK_FALSE(l.Fy.saturation_beyond_data);
        CHECK_FALSE(l.Mz.saturation_beyond_data);
      }
    }
  }
}

TEST_CASE("the TMEasy fit compares the rig with tmeasy_forces at each point", "[massless][fast]") {
  // The residuals of the fit are model minus data: with the data made by the model and a start
  // at the truth, the fit ends there (Ipopt's barrier moves it away and back) with a zero cost.
  const TMeasyParameters truth = known_tmeasy(1);
  TMeasyFitOptions options;
  options.rated_load = 3000.0;
  options.start = truth;
  const TMeasyFitResult fit = fit_tmeasy(curves_of(truth, {3000.0, 6000.0}), options);
  INFO("cost " << fit.cost);
  CHECK(fit.converged);
  CHECK(fit.cost < 1e-12);
  for (const auto& [name, e] : relative_errors(fit.parameters, truth)) {
    INFO(name << ": relative error " << e);
    CHECK(e < 1e-5);
  }
  CHECK(fit.start.rated.x.initial_slope == truth.rated.x.initial_slope);
  for (const TMeasyFitLoad& l : fit.loads) CHECK(l.model_contact_length_m == Approx(l.contact_length_m).epsilon(1e-14));
}

TEST_CASE("the TMEasy fit of the bundled rig result reports its residuals for nMz 1 and 2", "[massless]") {
  for (int nMz : {1, 2}) {
    const auto t0 = std::chrono::steady_clock::now();
    const TMeasyFitResult fit = fit_bundled(nMz);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "bundled rig result 195_70R15, rated load 3000 N, " << seconds << " s\n" << report(fit);
    INFO(report(fit));
    CHECK(fit.converged);
    REQUIRE(fit.loads.size() == 3);
    const TMeasyParameters& p = fit.parameters;
    CHECK_NOTHROW(p.validate());
    for (const TMeasyLoadPoint* lp : {&p.rated, &p.doubled}) {
      check_physical(lp->x);
      check_physical(lp->y);
      CHECK(lp->trail.ratio_at_zero >= 0.0);
      CHECK(lp->trail.ratio_at_zero <= 0.5);
      CHECK(lp->trail.slip_at_zero_trail > 0.0);
      if (nMz == 1) CHECK(lp->trail.slip_at_vanishing >= lp->trail.slip_at_zero_trail);
    }
    for (const TMeasyFitLoad& l : fit.loads) {
      // Every tested load keeps defined curves (T2 inside and outside [F_N, 2 F_N]).
      CHECK_NOTHROW(tmeasy_at_load(p, l.load_N));
      // The lateral force, "the best approximation" (33.3.15.4), and Fx within a few percent.
      CHECK(l.Fy.relative_rms < 0.05);
      CHECK(l.Fx.relative_rms < 0.05);
    }
    // The bundled series stops at 12 % and 10 deg: Fx peaks within the data at every load
    // (it is flat at 10-12 %), but the sliding lies beyond, which the result must say.
    bool any_beyond = false;
    for (const TMeasyFitLoad& l : fit.loads) any_beyond = any_beyond || l.Fx.saturation_beyond_data || l.Fy.saturation_beyond_data;
    CHECK(any_beyond);
  }
}

TEST_CASE("the bundled tire's aligning moment reverses its sign, so Rill's trail law nMz 1 fits it better than nMz 2",
          "[massless]") {
  // The specification (33.3.15.4, Figures 33.127 and 33.128) finds that its modified trail law
  // nMz = 2 fits the aligning moment of its FE tire better than Rill's law nMz = 1, and the
  // issue asked for that test. On the bundled tire it is the other way round: its moment about
  // the free-rolling value turns positive between 6 and 10 deg at every load (the trail goes
  // negative as the lateral force saturates), which Rill's law follows with its negative lobe
  // and (T7), n >= 0, cannot (next test). The claim depends on the tire; this test records
  // which law wins here, with the numbers, so that a change of the tire or the rig that removes
  // the reversal shows up. docs/theory/massless.md, "Fitting TMEasy to the rig".
  const TMeasyFitResult fit1 = fit_bundled(1);
  const TMeasyFitResult fit2 = fit_bundled(2);
  const double rms1 = mz_rms(fit1), rms2 = mz_rms(fit2);
  std::cout << "bundled rig result: Mz rms over all loads, nMz = 1: " << rms1 << " N m, nMz = 2: " << rms2
            << " N m\n";
  INFO("Mz rms nMz = 1: " << rms1 << " N m, nMz = 2: " << rms2 << " N m");
  CHECK(fit1.converged);
  CHECK(fit2.converged);
  CHECK(rms1 < rms2);
}

TEST_CASE("with nMz 2 the Mz residual of the bundled rig result is the part of the moment of reversed sign",
          "[massless]") {
  // Why nMz = 2 cannot follow this tire's moment: (T7) has n >= 0, so Mz - Mz0 = -n Fy <= 0
  // for Fy > 0, while the rig's Mz - Mz0 turns positive between 6 and 10 deg at every load.
  // The best nMz = 2 can do at such a point is 0: the RMS of the positive part is a lower bound
  // of its residual, and the fit reaches it within 10 %.
  const io::RigCurves rig = io::read_rig_curves(bundled_rig);
  const TMeasyFitResult fit2 = fit_bundled(2);
  for (std::size_t k = 0; k < rig.curves.size(); ++k) {
    const TabularLoadCurves& c = rig.curves[k];
    double sum = 0.0;
    for (double m : c.Mz_Nm) sum += std::pow(std::max(0.0, m - *c.free_rolling_Mz_Nm), 2);
    const double bound = std::sqrt(sum / static_cast<double>(c.Mz_Nm.size()));
    std::cout << "load " << c.load_N << " N: Mz rms nMz = 2 " << fit2.loads[k].Mz.rms
              << " N m, RMS of the reversed moment " << bound << " N m\n";
    CHECK(bound > 0.0);  // the data do reverse
    CHECK(fit2.loads[k].Mz.rms >= bound * (1.0 - 1e-9));
    CHECK(fit2.loads[k].Mz.rms <= 1.1 * bound);
  }
}

TEST_CASE("the TMEasy fit refuses a rated load outside the tested loads, bad nMz and too few points",
          "[massless][fast]") {
  const io::RigCurves rig = io::read_rig_curves(bundled_rig);
  TMeasyFitOptions options;
  options.rated_load = 5000.0;
  test::require_argument_error([&] { fit_tmeasy(fit_input(rig), options); },
                               {"rated load F_N", "5000", "[2000, 4000]", "a rated load outside the tested loads"});
  options.rated_load = 1500.0;
  test::require_argument_error([&] { fit_tmeasy(fit_input(rig), options); },
                               {"rated load F_N", "1500", "a rated load outside the tested loads"});
  options.rated_load = 3000.0;
  options.nMz = 3;
  test::require_argument_error([&] { fit_tmeasy(fit_input(rig), options); }, {"nMz", "3", "1 (Rill's trail law) or 2"});
  options.nMz = 1;
  test::require_argument_error([&] { fit_tmeasy({}, options); }, {"number of tested loads", "0", "no curve"});
  TMeasyFitCurves one_short = fit_input(rig);
  one_short.loads[1].alpha_deg.clear();
  one_short.loads[1].Fy_N.clear();
  one_short.loads[1].Mz_Nm.clear();
  test::require_argument_error([&] { fit_tmeasy(one_short, options); },
                               {"Fy(alpha) at load 3000 N", "alpha_deg", "a load without points"});
  TMeasyFitCurves two_points = fit_input(rig);
  for (TabularLoadCurves& c : two_points.loads) {
    c.sx_percent.resize(2);
    c.Fx_N.resize(2);
  }
  test::require_argument_error([&] { fit_tmeasy(two_points, options); },
                               {"number of Fx(s_x) points over all loads", "6", "fewer points than needed"});
  TMeasyFitCurves lengths = fit_input(rig);
  lengths.contact_length_m.pop_back();
  test::require_argument_error([&] { fit_tmeasy(lengths, options); }, {"number of contact lengths", "2", "3"});
}

TEST_CASE("read_rig_curves reads the bundled rig result", "[massless][fast]") {
  const io::RigCurves rig = io::read_rig_curves(bundled_rig);
  CHECK(rig.tire.find("195/70 R15") != std::string::npos);
  REQUIRE(rig.loads_N == std::vector<double>{2000.0, 3000.0, 4000.0});
  REQUIRE(rig.curves.size() == 3);
  CHECK(rig.R0_m == Approx(0.3264391960638205));
  CHECK(rig.contact_patch_length_m[1] == Approx(0.12751536745155332));
  CHECK(rig.deflection_m == std::vector<double>{1e-3 * 10.480638540884213, 1e-3 * 14.873069100854174,
                                                1e-3 * 19.193382077822395});
  CHECK(rig.effective_radius_m[0] == Approx(0.3205742787192197));
  CHECK(rig.Kz_N_per_m[2] == Approx(228567.42357874714));
  const TabularLoadCurves& c = rig.curves[1];
  CHECK(c.load_N == 3000.0);
  CHECK(c.sx_percent.size() == 6);
  CHECK(c.Fx_N.size() == 6);
  CHECK(c.alpha_deg.size() == 5);
  CHECK(c.Mz_Nm.size() == 5);
  REQUIRE(c.free_rolling_Fy_N.has_value());
  CHECK(*c.free_rolling_Fy_N == Approx(105.26125262550558));
  CHECK(*c.free_rolling_Fx_N == Approx(-4.763774598128123));
  CHECK(*c.free_rolling_Mz_Nm == Approx(-2.6386411994252392));
}

TEST_CASE("read_rig_curves names a missing file, a file without a curve, a missing key and a bad length",
          "[massless][fast]") {
  const std::string missing = output_path("no_such_rig.json");
  CHECK_THAT(file_error_message([&] { io::read_rig_curves(missing); }),
             Catch::Contains("no_such_rig.json") && Catch::Contains("a readable file"));

  std::ofstream(output_path("rig_not_json.json")) << "{ \"tire\": ";
  CHECK_THAT(file_error_message([&] { io::read_rig_curves(output_path("rig_not_json.json")); }),
             Catch::Contains("rig_not_json.json") && Catch::Contains("valid JSON"));

  nlohmann::json no_curve = bundled_json();
  no_curve["curves"] = nlohmann::json::array();
  const std::string no_curve_file = write_json(no_curve, "rig_without_curve.json");
  CHECK_THAT(file_error_message([&] { io::read_rig_curves(no_curve_file); }),
             Catch::Contains("rig_without_curve.json") && Catch::Contains("key 'curves'") &&
                 Catch::Contains("a result file without a curve"));

  nlohmann::json no_length = bundled_json();
  no_length["static"].erase("contact_patch_length_mm");
  const std::string no_length_file = write_json(no_length, "rig_without_patch_length.json");
  CHECK_THAT(file_error_message([&] { io::read_rig_curves(no_length_file); }),
             Catch::Contains("static.contact_patch_length_mm") && Catch::Contains("(missing)"));

  nlohmann::json no_deflection = bundled_json();
  no_deflection["static"].erase("deflection_mm");
  const std::string no_deflection_file = write_json(no_deflection, "rig_without_deflection.json");
  CHECK_THAT(file_error_message([&] { io::read_rig_curves(no_deflection_file); }),
             Catch::Contains("static.deflection_mm") && Catch::Contains("(missing)"));

  nlohmann::json no_mz = bundled_json();
  no_mz["curves"][2]["lateral"].erase("Mz_Nm");
  const std::string no_mz_file = write_json(no_mz, "rig_without_mz.json");
  CHECK_THAT(file_error_message([&] { io::read_rig_curves(no_mz_file); }),
             Catch::Contains("curves[2].lateral.Mz_Nm") && Catch::Contains("(missing)"));

  nlohmann::json short_fx = bundled_json();
  short_fx["curves"][0]["longitudinal"]["Fx_N"].erase(0);
  const std::string short_fx_file = write_json(short_fx, "rig_short_fx.json");
  CHECK_THAT(file_error_message([&] { io::read_rig_curves(short_fx_file); }),
             Catch::Contains("curves[0].longitudinal.Fx_N") && Catch::Contains("an array of 6 numbers") &&
                 Catch::Contains("curves[0].longitudinal.sx_percent"));

  nlohmann::json short_static = bundled_json();
  short_static["static"]["Kz_N_per_m"].erase(0);
  const std::string short_static_file = write_json(short_static, "rig_short_kz.json");
  CHECK_THAT(file_error_message([&] { io::read_rig_curves(short_static_file); }),
             Catch::Contains("static.Kz_N_per_m") && Catch::Contains("one per entry of loads_N"));
}
