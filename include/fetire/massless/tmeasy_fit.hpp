#pragma once
/// \file
/// fit_tmeasy(): TMEasy's parameters at the rated load F_N and at 2 F_N fitted to the virtual
/// rig's curves Fx(s_x), Fy(alpha), Mz(alpha) at all tested loads at once, by bounded
/// nonlinear least squares with Ipopt (the specification's generator, 33.3.15.2 and
/// 33.3.15.4: "the least squares method is used to determine the model parameters").
///
/// The model is the full one of tmeasy.hpp: the unknowns are the TMEasy data at F_N and 2 F_N,
/// the load law (T2) carries them to each tested load, and every rig point is compared with
/// tmeasy_forces() at its load and slip (T1)-(T9). The objective, the reparametrisation that
/// keeps every curve physical, the start values, the treatment of the contact length and of
/// the free-rolling offsets are in docs/theory/massless.md, "Fitting TMEasy to the rig
/// (33.3.15.2)"; the comments below cite its numbers (F1)-(F6).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "fetire/core/error.hpp"
#include "fetire/massless/tabular.hpp"  // TabularLoadCurves, TabularCurve, longitudinal_slip, lateral_slip
#include "fetire/massless/tmeasy.hpp"
#include "fetire/solve/ipopt_least_squares.hpp"

namespace fetire::massless {

/// The rig's results that the fit reads: per tested load (ascending) the pure-slip curves
/// with their free-rolling values, and the contact patch length.
struct TMeasyFitCurves {
  /// Per tested load: sx_percent / Fx_N, alpha_deg / Fy_N / Mz_Nm and the free-rolling Fx, Fy,
  /// Mz (absent: the curve's own point at zero slip if it has one, else 0).
  std::vector<TabularLoadCurves> loads;
  std::vector<double> contact_length_m;  ///< the rig's static contact patch length per load, m
};

/// Settings of the generation (33.3.15.2) and of the solve.
struct TMeasyFitOptions {
  double rated_load = 0.0;  ///< F_N, N: inside [smallest, largest tested load]
  int nMz = 1;              ///< trail law: 1 Rill's (T6), 2 the spec's (T7)
  double sG_x = 0.0;        ///< passed to TMeasyParameters::sG_x (no effect on pure-slip curves)
  double sG_y = 0.0;        ///< passed to TMeasyParameters::sG_y
  /// Weights of the three kinds of curves in the objective (F1); each curve at each load
  /// counts by its relative RMS error times this weight.
  double weight_Fx = 1.0;
  double weight_Fy = 1.0;
  double weight_Mz = 1.0;
  /// Ipopt's tol on the gradient of the objective (F1), a sum of squared relative errors: the
  /// bundled tire's cost (1e-2 .. 1e-1) does not change in its 6th digit below 1e-8, while
  /// Gauss-Newton's linear convergence at a large residual makes 1e-10 cost 1500 iterations.
  double tolerance = 1e-8;
  int max_iterations = 500;  ///< Ipopt's max_iter
  /// A start instead of the one from the data (F4): its nMz and rated load must be those of
  /// the options and each of its unknowns (F2) inside the bounds (F3); its contact lengths and
  /// sG are replaced by the data's and the options'.
  std::optional<TMeasyParameters> start;
};

/// How well one fitted curve matches the rig at one load.
struct TMeasyCurveFit {
  std::size_t points = 0;     ///< rig points compared
  double rms = 0.0;           ///< RMS of model - (rig - free-rolling value), N or N m
  double max_abs = 0.0;       ///< largest abs(rig - free-rolling value) of the curve, N or N m
  double relative_rms = 0.0;  ///< rms / max_abs
  /// The curve's characteristic point lies beyond the last tested slip, so the data do not
  /// show it and the fit extrapolates: Fx, Fy the maximum's slip sM; Mz the trail's zero s_Q^0.
  bool peak_beyond_data = false;
  /// Likewise for the end of the curve: Fx, Fy the sliding slip sS (FS is then not seen);
  /// Mz the slip s_Q^E where the trail vanishes (nMz = 1) or s_Q^0 (nMz = 2).
  bool saturation_beyond_data = false;
};

/// The fit at one tested load.
struct TMeasyFitLoad {
  double load_N = 0.0;
  TMeasyCurveFit Fx, Fy, Mz;          ///< per curve
  double free_rolling_Fx_N = 0.0;     ///< rolling resistance removed before the fit (F5), N
  double free_rolling_Fy_N = 0.0;     ///< ply-steer force removed before the fit, N
  double free_rolling_Mz_Nm = 0.0;    ///< free-rolling moment removed before the fit, N m
  double contact_length_m = 0.0;      ///< the rig's patch length at this load, m
  double model_contact_length_m = 0.0;///< L of the model at this load (the straight line, F6), m
};

/// What fit_tmeasy() returns.
struct TMeasyFitResult {
  TMeasyParameters parameters;   ///< the fitted model (valid: TMeasyParameters::validate passes)
  TMeasyParameters start;        ///< the start the solve began from
  std::vector<TMeasyFitLoad> loads;  ///< per tested load, in the input's order
  double cost = 0.0;             ///< the objective (F1) at the end
  int iterations = 0;            ///< Ipopt's iterations
  std::string ipopt_status;      ///< Ipopt's status name
  bool converged = false;        ///< Ipopt reported a local minimiser
  /// Why the model was last not defined at a trial point (the load law (T2) left a curve
  /// undefined at a tested load), empty if never: Ipopt shortened its step there.
  std::string last_evaluation_failure;
  /// The unknowns (F2) that ended on a bound (F3), by name: there the data did not decide
  /// and the bound did.
  std::vector<std::string> unknowns_at_bounds;
};

namespace detail {

/// One rig curve prepared for the fit: model slips, values about the free-rolling value.
struct FitCurveData {
  std::vector<double> slips;   ///< s_x fraction or tan(alpha)
  std::vector<double> values;  ///< rig value - offset
  double offset = 0.0;         ///< the free-rolling value
  double max_abs = 0.0;
};

inline FitCurveData fit_curve_data(const std::vector<double>& levels, const std::vector<double>& values,
                                   const std::optional<double>& free_rolling, bool longitudinal,
                                   const std::string& name, const std::string& level_name,
                                   const std::string& value_name) {
  require_argument(!levels.empty(), name + ": number of points of " + level_name, levels.size(),
                   ">= 2 (a load without points)");
  require_argument(levels.size() >= 2, name + ": number of points of " + level_name, levels.size(),
                   ">= 2: fewer points than needed for an initial slope");
  require_argument(values.size() == levels.size(), name + ": number of points of " + value_name, values.size(),
                   std::to_string(levels.size()) + " (one per " + level_name + " level)");
  FitCurveData c;
  c.offset = free_rolling.value_or(levels[0] == 0.0 ? values[0] : 0.0);
  const double max_level = longitudinal ? std::numeric_limits<double>::infinity() : 90.0;
  for (std::size_t i = 0; i < levels.size(); ++i) {
    const double lower = i == 0 ? 0.0 : levels[i - 1];
    const bool ascending = i == 0 ? levels[i] >= 0.0 : levels[i] > lower;
    require_argument(std::isfinite(levels[i]) && ascending && levels[i] < max_level,
                     name + ": " + indexed(level_name, i), levels[i],
                     (i == 0 ? std::string(">= 0") : "> " + indexed(level_name, i - 1) + " = " + number(lower)) +
                         " (ascending)" + (longitudinal ? "" : " and < 90"));
    require_argument(std::isfinite(values[i]), name + ": " + indexed(value_name, i), values[i], "finite");
    c.slips.push_back(longitudinal ? longitudinal_slip(levels[i]) : lateral_slip(levels[i]));
    c.values.push_back(values[i] - c.offset);
    c.max_abs = std::max(c.max_abs, std::abs(c.values.back()));
  }
  require_argument(c.max_abs > 0.0, name + ": largest abs(" + value_name + " - free-rolling value)", c.max_abs,
                   "> 0 (a curve that departs from its free-rolling value)");
  return c;
}

/// The curve as the tabular model sees it (the point at zero slip prepended): its initial
/// slope (P3), its maximum and the maximum's slip give the start (F4).
inline TabularCurve fit_tabular_curve(const FitCurveData& c, const std::string& name) {
  std::vector<double> s = c.slips, v = c.values;
  if (s.front() != 0.0) {
    s.insert(s.begin(), 0.0);
    v.insert(v.begin(), 0.0);
  }
  return TabularCurve(std::move(s), std::move(v), name);
}

/// The data's (dF0, FM, sM, FS / FM) of one force curve at one load (F4).
struct ForceCurveStart {
  double initial_slope, maximum, slip_at_maximum, sliding_ratio;
};

inline ForceCurveStart force_curve_start(const FitCurveData& c, const std::string& name) {
  const TabularCurve t = fit_tabular_curve(c, name);
  require_argument(t.initial_slope() > 0.0, name + ": initial slope of the rig's points", t.initial_slope(),
                   "> 0 (a force that rises with the slip)");
  require_argument(t.maximum() > 0.0, name + ": largest value minus the free-rolling value", t.maximum(), "> 0");
  ForceCurveStart s{t.initial_slope(), t.maximum(), t.slip_at_maximum(), 0.9};
  // Past the peak the last point bounds FS from above; at the peak (the data end rising) a
  // typical 0.9 (the data say nothing of the sliding).
  if (t.slip_at_maximum() < t.slips().back()) s.sliding_ratio = std::max(t.values().back() / t.maximum(), 0.2);
  return s;
}

/// The data's trail at one load (F4): (n/L)_0 and s_Q^0 from n / L = -Mz / (Fy L) at the points.
struct TrailStart {
  double ratio_at_zero, slip_at_zero_trail;
};

inline TrailStart trail_start(const FitCurveData& fy, const FitCurveData& mz, double contact_length) {
  std::vector<double> s, ratio;
  for (std::size_t i = 0; i < fy.slips.size(); ++i)
    if (fy.slips[i] > 0.0 && fy.values[i] != 0.0) {
      s.push_back(fy.slips[i]);
      ratio.push_back(-mz.values[i] / (fy.values[i] * contact_length));
    }
  TrailStart t{0.15, 0.2};
  if (s.empty()) return t;
  t.ratio_at_zero = s.size() >= 2 ? ratio[0] + (ratio[0] - ratio[1]) * s[0] / (s[1] - s[0]) : ratio[0];
  // s_Q^0: the first sign change of n / L, else the straight line through the last two points
  // continued to zero, else (a trail that does not fall) twice the last slip.
  t.slip_at_zero_trail = 2.0 * s.back();
  for (std::size_t i = 0; i < s.size(); ++i)
    if (ratio[i] <= 0.0) {
      t.slip_at_zero_trail = i == 0 ? 0.5 * s[0] : s[i - 1] + (s[i] - s[i - 1]) * ratio[i - 1] / (ratio[i - 1] - ratio[i]);
      return t;
    }
  const std::size_t n = s.size();
  if (n >= 2 && ratio[n - 1] < ratio[n - 2])
    t.slip_at_zero_trail = s[n - 1] + ratio[n - 1] * (s[n - 1] - s[n - 2]) / (ratio[n - 2] - ratio[n - 1]);
  return t;
}

/// A straight line y = mean_y + slope (q - mean_q) fitted by least squares to (q_k, y_k).
struct FittedLine {
  double mean_q = 0.0, mean_y = 0.0, slope = 0.0;
  double operator()(double q) const { return mean_y + slope * (q - mean_q); }
};

inline FittedLine fit_line(const std::vector<double>& q, const std::vector<double>& y) {
  FittedLine line;
  const double n = static_cast<double>(q.size());
  for (std::size_t k = 0; k < q.size(); ++k) {
    line.mean_q += q[k] / n;
    line.mean_y += y[k] / n;
  }
  double sqq = 0.0, sqy = 0.0;
  for (std::size_t k = 0; k < q.size(); ++k) {
    sqq += (q[k] - line.mean_q) * (q[k] - line.mean_q);
    sqy += (q[k] - line.mean_q) * (y[k] - line.mean_y);
  }
  line.slope = sqq > 0.0 ? sqy / sqq : 0.0;
  return line;
}

/// The value at q of the straight line through (qa, ya) and (qb, yb).
inline double line_through(double qa, double ya, double qb, double yb, double q) {
  return ya + (yb - ya) * (q - qa) / (qb - qa);
}

/// The unknowns (F2). The load law (T2) is linear in load for sM, sS, (n/L)_0, s_Q^0, s_Q^E,
/// and for dF0, FM, FS it is q times a straight line in q (T2a: Y / q = 2 Y1 - Y2/2 -
/// (Y1 - Y2/2) q). So the data of every curve at any load in [qa, qb] lie between (or are a
/// positive mix of) their values at qa and qb, and a condition linear in them (sS > sM, FS <= FM,
/// positivity) holds on the whole range when it holds at both ends. The unknowns are therefore
/// taken at the ends of the range the model must serve, qa = min(1, smallest tested load / F_N)
/// and qb = max(2, largest tested load / F_N) (these are F_N and 2 F_N when the tests lie in
/// [F_N, 2 F_N]); per end and per curve x, y:
///   FM (the force at that load), sM, rS = sS / sM, phiS = FS / FM,
/// then the trail (n/L)_0, s_Q^0 and, for nMz = 1, rE = s_Q^E / s_Q^0; and last, per curve, the
/// shape p = dF0 sM / FM - 2 at F_N and at 2 F_N (Rill's condition dF0 >= 2 FM / sM, p >= 0,
/// is required there, TMeasyCurve::validate). TMEasy's data at F_N and 2 F_N follow by (T2).
struct TMeasyUnknowns {
  int nMz = 1;
  double qa = 1.0, qb = 2.0;  ///< the ends of the load range, as Fz / F_N
  static constexpr int per_curve = 4;
  int per_end() const { return 2 * per_curve + (nMz == 1 ? 3 : 2); }
  int shape_at() const { return 2 * per_end(); }  ///< index of p_x at F_N; then p_x at 2 F_N, p_y at F_N, 2 F_N
  int size() const { return 2 * per_end() + 4; }

  /// One curve at q = 1 (F_N) or q = 2 (2 F_N) from the ends' unknowns at `at` and p.
  TMeasyCurve curve(const Eigen::VectorXd& z, int at, double q, double p) const {
    const int b = at + per_end();
    const auto force = [&](double Fa, double Fb) { return q * line_through(qa, Fa / qa, qb, Fb / qb, q); };  // (T2a)
    const auto slip = [&](double sa, double sb) { return line_through(qa, sa, qb, sb, q); };                // (T2b)
    TMeasyCurve c;
    c.maximum = force(z[at], z[b]);
    c.slip_at_maximum = slip(z[at + 1], z[b + 1]);
    c.slip_at_sliding = slip(z[at + 2] * z[at + 1], z[b + 2] * z[b + 1]);  // sS = rS sM > sM at both ends
    c.sliding = force(z[at + 3] * z[at], z[b + 3] * z[b]);                 // FS = phiS FM <= FM at both ends
    c.initial_slope = (2.0 + p) * c.maximum / c.slip_at_maximum;          // dF0 >= 2 FM / sM for p >= 0
    return c;
  }

  TMeasyTrail trail(const Eigen::VectorXd& z, double q) const {
    const int a = 2 * per_curve, b = a + per_end();
    const auto slip = [&](double sa, double sb) { return line_through(qa, sa, qb, sb, q); };  // (T2b)
    TMeasyTrail t;
    t.ratio_at_zero = slip(z[a], z[b]);
    t.slip_at_zero_trail = slip(z[a + 1], z[b + 1]);
    // nMz = 2 does not use s_Q^E (T7); it is set to s_Q^0 so that the data stay consistent.
    t.slip_at_vanishing = nMz == 1 ? slip(z[a + 2] * z[a + 1], z[b + 2] * z[b + 1]) : t.slip_at_zero_trail;
    return t;
  }

  /// The model of the unknowns; L at F_N and 2 F_N given (F6).
  TMeasyParameters parameters(const Eigen::VectorXd& z, double rated_load, double L1, double L2, double sG_x,
                              double sG_y) const {
    TMeasyParameters p;
    p.rated_load = rated_load;
    p.nMz = nMz;
    p.sG_x = sG_x;
    p.sG_y = sG_y;
    for (int j = 0; j < 2; ++j) {
      const double q = j == 0 ? 1.0 : 2.0;
      TMeasyLoadPoint& lp = j == 0 ? p.rated : p.doubled;
      lp.x = curve(z, 0, q, z[shape_at() + j]);
      lp.y = curve(z, per_curve, q, z[shape_at() + 2 + j]);
      lp.trail = trail(z, q);
      lp.contact_length = j == 0 ? L1 : L2;
    }
    return p;
  }

  /// The unknowns of a model (the inverse of parameters()).
  Eigen::VectorXd unknowns(const TMeasyParameters& p) const {
    Eigen::VectorXd z(size());
    const auto force = [&](double y1, double y2, double q) { return load_quadratic(y1, y2, q); };
    const auto slip = [&](double y1, double y2, double q) { return load_linear(y1, y2, q); };
    for (int e = 0; e < 2; ++e) {
      const double q = e == 0 ? qa : qb;
      const int at = e * per_end();
      for (int d = 0; d < 2; ++d) {
        const TMeasyCurve& c1 = d == 0 ? p.rated.x : p.rated.y;
        const TMeasyCurve& c2 = d == 0 ? p.doubled.x : p.doubled.y;
        const int k = at + d * per_curve;
        z[k] = force(c1.maximum, c2.maximum, q);
        z[k + 1] = slip(c1.slip_at_maximum, c2.slip_at_maximum, q);
        z[k + 2] = slip(c1.slip_at_sliding, c2.slip_at_sliding, q) / z[k + 1];
        z[k + 3] = force(c1.sliding, c2.sliding, q) / z[k];
      }
      const TMeasyTrail& t1 = p.rated.trail;
      const TMeasyTrail& t2 = p.doubled.trail;
      const int k = at + 2 * per_curve;
      z[k] = slip(t1.ratio_at_zero, t2.ratio_at_zero, q);
      z[k + 1] = slip(t1.slip_at_zero_trail, t2.slip_at_zero_trail, q);
      if (nMz == 1) z[k + 2] = slip(t1.slip_at_vanishing, t2.slip_at_vanishing, q) / z[k + 1];
    }
    const auto shape = [](const TMeasyCurve& c) { return c.initial_slope * c.slip_at_maximum / c.maximum - 2.0; };
    z[shape_at()] = shape(p.rated.x);
    z[shape_at() + 1] = shape(p.doubled.x);
    z[shape_at() + 2] = shape(p.rated.y);
    z[shape_at() + 3] = shape(p.doubled.y);
    return z;
  }

  std::vector<std::string> names(double rated_load) const {
    std::vector<std::string> out;
    for (double q : {qa, qb}) {
      const std::string at = " at Fz = " + number(q * rated_load) + " N";
      for (const std::string d : {"x", "y"}) {
        out.push_back("FM" + d + at);
        out.push_back("sM" + d + at);
        out.push_back("sS" + d + " / sM" + d + at);
        out.push_back("FS" + d + " / FM" + d + at);
      }
      out.push_back("(n/L)_0" + at);
      out.push_back("s_Q^0" + at);
      if (nMz == 1) out.push_back("s_Q^E / s_Q^0" + at);
    }
    for (const std::string d : {"x", "y"})
      for (const char* at : {" at F_N", " at 2 F_N"}) out.push_back("p" + d + " = dF0" + d + " sM" + d + " / FM" + d + " - 2" + at);
    return out;
  }
};

} // namespace detail

/// Fits TMEasy to the rig's curves at all tested loads (docs/theory/massless.md, "Fitting
/// TMEasy to the rig (33.3.15.2)"): minimises (F1), the sum over the curves of each load of
/// the squared relative RMS error, over the unknowns (F2) (TMEasy's data at F_N and 2 F_N,
/// reparametrised at the ends of the load range) within the bounds (F3), from the data's start (F4) or options.start, about the free-rolling values (F5), with
/// L from the rig's patch lengths (F6). Fx is compared at pure s_x, Fy and Mz at pure
/// s_y = tan(alpha), each with tmeasy_forces() at its load.
/// \param curves the rig's curves per load (ascending) and the patch lengths, m
/// \param options rated load F_N (N), nMz, sG_x, sG_y, weights, Ipopt's settings, a start
/// \return the parameters, per load and curve the residuals (RMS in N or N m, relative to the
///   curve's largest value) and whether the curve's peak or end lies beyond the data, Ipopt's
///   status and iterations. A fit that Ipopt did not finish is returned too (converged false).
/// \throws ArgumentError naming what is wrong: no tested load or a load without points, fewer
///   than two loads, loads not ascending, lengths that differ, a rated load outside the tested
///   loads, nMz not 1 or 2, fewer points than unknowns, a flat or falling curve, a patch
///   length line that is not positive at F_N or 2 F_N, a start outside the bounds; NumericalError
///   when the model of the start is not defined at a tested load
inline TMeasyFitResult fit_tmeasy(const TMeasyFitCurves& curves, const TMeasyFitOptions& options) {
  using detail::FitCurveData;
  const std::string at = "TMEasy fit: ";
  const std::size_t nl = curves.loads.size();
  require_argument(nl >= 1, at + "number of tested loads (curves)", nl, ">= 2 (no curve to fit)");
  require_argument(nl >= 2, at + "number of tested loads (curves)", nl,
                   ">= 2: fewer loads than the load law (T2) needs for F_N and 2 F_N");
  require_argument(curves.contact_length_m.size() == nl, at + "number of contact lengths", curves.contact_length_m.size(),
                   std::to_string(nl) + " (one per tested load)");
  require_argument(options.nMz == 1 || options.nMz == 2, at + "nMz", options.nMz,
                   "1 (Rill's trail law) or 2 (the spec's modification)");
  for (std::size_t k = 0; k < nl; ++k) {
    const std::string key = detail::indexed("curves", k);
    require_argument(detail::finite_positive(curves.loads[k].load_N), at + key + ".load_N", curves.loads[k].load_N,
                     "finite and > 0");
    if (k > 0)
      require_argument(curves.loads[k].load_N > curves.loads[k - 1].load_N, at + key + ".load_N",
                       curves.loads[k].load_N,
                       "> " + detail::number(curves.loads[k - 1].load_N) + " (loads ascending)");
    require_argument(detail::finite_positive(curves.contact_length_m[k]),
                     at + detail::indexed("contact_length_m", k), curves.contact_length_m[k], "finite and > 0");
  }
  const double smallest = curves.loads.front().load_N, largest = curves.loads.back().load_N;
  const double FN = options.rated_load;
  require_argument(std::isfinite(FN) && FN >= smallest && FN <= largest, at + "rated load F_N [N]", FN,
                   "in [" + detail::number(smallest) + ", " + detail::number(largest) +
                       "]: a rated load outside the tested loads is refused (the fit would rest on extrapolation)");
  for (const auto& [w, name] : {std::pair{options.weight_Fx, "weight_Fx"}, std::pair{options.weight_Fy, "weight_Fy"},
                                std::pair{options.weight_Mz, "weight_Mz"}})
    require_argument(std::isfinite(w) && w > 0.0, at + name, w, "> 0");
  const bool automatic = options.sG_x == 0.0 && options.sG_y == 0.0;
  require_argument(automatic || (detail::finite_positive(options.sG_x) && detail::finite_positive(options.sG_y)),
                   at + "sG_x, sG_y", detail::number(options.sG_x) + ", " + detail::number(options.sG_y),
                   "both > 0, or both 0 for Rill's automatic normalisation");

  // The data about the free-rolling values (F5), in the model's slips.
  std::vector<FitCurveData> fx(nl), fy(nl), mz(nl);
  std::size_t nx = 0, ny = 0;
  for (std::size_t k = 0; k < nl; ++k) {
    const TabularLoadCurves& r = curves.loads[k];
    const std::string load = " at load " + detail::number(r.load_N) + " N (" + detail::indexed("curves", k) + ")";
    fx[k] = detail::fit_curve_data(r.sx_percent, r.Fx_N, r.free_rolling_Fx_N, true, at + "Fx(s_x)" + load, "sx_percent",
                                   "Fx_N");
    fy[k] = detail::fit_curve_data(r.alpha_deg, r.Fy_N, r.free_rolling_Fy_N, false, at + "Fy(alpha)" + load,
                                   "alpha_deg", "Fy_N");
    mz[k] = detail::fit_curve_data(r.alpha_deg, r.Mz_Nm, r.free_rolling_Mz_Nm, false, at + "Mz(alpha)" + load,
                                   "alpha_deg", "Mz_Nm");
    nx += fx[k].slips.size();
    ny += fy[k].slips.size();
  }
  const std::size_t trail_unknowns = options.nMz == 1 ? 6 : 4;
  require_argument(nx >= 10, at + "number of Fx(s_x) points over all loads", nx,
                   ">= 10, the unknowns of the longitudinal curve at F_N and 2 F_N: fewer points than needed");
  require_argument(ny >= 10, at + "number of Fy(alpha) points over all loads", ny,
                   ">= 10, the unknowns of the lateral curve at F_N and 2 F_N: fewer points than needed");
  require_argument(ny >= trail_unknowns, at + "number of Mz(alpha) points over all loads", ny,
                   ">= " + std::to_string(trail_unknowns) + ", the unknowns of the trail at F_N and 2 F_N");

  // (F6) L at F_N and 2 F_N: the least-squares straight line in load through the patch lengths.
  std::vector<double> q(nl);
  for (std::size_t k = 0; k < nl; ++k) q[k] = curves.loads[k].load_N / FN;
  const detail::FittedLine patch = detail::fit_line(q, curves.contact_length_m);
  const double L1 = patch(1.0), L2 = patch(2.0);
  require_argument(L1 > 0.0, at + "contact length L at F_N from the straight line through the patch lengths [m]", L1,
                   "> 0");
  require_argument(L2 > 0.0, at + "contact length L at 2 F_N from the straight line through the patch lengths [m]",
                   L2, "> 0");

  // (F2) the unknowns at the ends of the load range.
  const detail::TMeasyUnknowns layout{options.nMz, std::min(1.0, q.front()), std::max(2.0, q.back())};
  const int n = layout.size();
  const std::vector<std::string> names = layout.names(FN);

  // (F4) start values per load from the data, carried to the ends of the load range by
  // straight lines fitted through them (for dF0 and FM through dF0 / q and FM / q, the line of
  // (T2a)), kept within a factor 2 of the value at F_N so that the start is defined at every load.
  std::vector<detail::ForceCurveStart> sx(nl), sy(nl);
  std::vector<detail::TrailStart> st(nl);
  for (std::size_t k = 0; k < nl; ++k) {
    const std::string load = " at load " + detail::number(curves.loads[k].load_N) + " N";
    sx[k] = detail::force_curve_start(fx[k], at + "Fx(s_x)" + load);
    sy[k] = detail::force_curve_start(fy[k], at + "Fy(alpha)" + load);
    st[k] = detail::trail_start(fy[k], mz[k], patch(q[k]));
  }
  const auto line_of = [&](const auto& starts, auto member, bool per_load) {
    std::vector<double> y;
    for (std::size_t k = 0; k < nl; ++k) y.push_back(starts[k].*member / (per_load ? q[k] : 1.0));
    return detail::fit_line(q, y);
  };
  const auto near = [](double value, double reference) { return std::clamp(value, 0.5 * reference, 2.0 * reference); };
  Eigen::VectorXd start_z(n), lower(n), upper(n), scale(n);
  for (int d = 0; d < 2; ++d) {
    using S = detail::ForceCurveStart;
    const std::vector<S>& s = d == 0 ? sx : sy;
    const detail::FittedLine g_slope = line_of(s, &S::initial_slope, true), g_max = line_of(s, &S::maximum, true);
    const detail::FittedLine slip_max = line_of(s, &S::slip_at_maximum, false);
    const detail::FittedLine ratio = line_of(s, &S::sliding_ratio, false);
    const double FM1 = g_max(1.0) > 0.0 ? g_max(1.0) : s.front().maximum / q.front();
    const double sM1 = std::clamp(slip_max(1.0), 0.005, 1.0);
    const double dF01 = g_slope(1.0) > 0.0 ? g_slope(1.0) : s.front().initial_slope / q.front();
    for (int e = 0; e < 2; ++e) {
      const double qe = e == 0 ? layout.qa : layout.qb;
      const int k = e * layout.per_end() + d * detail::TMeasyUnknowns::per_curve;
      const double FM = qe * near(g_max(qe), FM1);
      // sS / sM = 3, a typical value: the data rarely reach the sliding.
      start_z.segment(k, 4) << FM, near(slip_max(qe), sM1), 3.0, std::clamp(ratio(1.0), 0.2, 0.99);
      lower.segment(k, 4) << FM / 20.0, 0.005, 1.05, 0.1;
      upper.segment(k, 4) << 20.0 * FM, 2.0, 20.0, 1.0;
      scale.segment(k, 4) << FM, sM1, 1.0, 1.0;
    }
    const double p = std::clamp(dF01 * sM1 / FM1 - 2.0, 0.1, 10.0);
    for (int j = 0; j < 2; ++j) {
      const int k = layout.shape_at() + 2 * d + j;
      start_z[k] = p;
      lower[k] = 0.0;  // Rill's dF0 >= 2 FM / sM at F_N and 2 F_N
      upper[k] = 20.0;
      scale[k] = 1.0;
    }
  }
  {
    using TS = detail::TrailStart;
    const detail::FittedLine ratio0 = line_of(st, &TS::ratio_at_zero, false);
    const detail::FittedLine zero = line_of(st, &TS::slip_at_zero_trail, false);
    const double n1 = std::clamp(ratio0(1.0), 0.02, 0.45), s1 = std::clamp(zero(1.0), 0.01, 1.4);
    for (int e = 0; e < 2; ++e) {
      const double qe = e == 0 ? layout.qa : layout.qb;
      const int k = e * layout.per_end() + 2 * detail::TMeasyUnknowns::per_curve;
      start_z[k] = std::clamp(near(ratio0(qe), n1), 0.02, 0.45);
      lower[k] = 0.0;  // (n/L)_0: the trail inside the patch, 0 <= n <= L / 2
      upper[k] = 0.5;
      scale[k] = 0.1;
      start_z[k + 1] = std::clamp(near(zero(qe), s1), 0.01, 1.4);
      lower[k + 1] = 0.005;  // s_Q^0: 0.3 .. 56 deg
      upper[k + 1] = 1.5;
      scale[k + 1] = s1;
      if (options.nMz == 1) {
        start_z[k + 2] = 3.0;  // s_Q^E = 3 s_Q^0: the data rarely show where the trail vanishes
        lower[k + 2] = 1.0;    // s_Q^E >= s_Q^0
        upper[k + 2] = 20.0;
        scale[k + 2] = 1.0;
      }
    }
  }
  Eigen::VectorXd z0 = start_z;
  if (options.start) {
    const TMeasyParameters& s = *options.start;
    require_argument(s.nMz == options.nMz, at + "start.nMz", s.nMz, "options.nMz = " + std::to_string(options.nMz));
    require_argument(s.rated_load == FN, at + "start.rated_load [N]", s.rated_load,
                     "options.rated_load = " + detail::number(FN));
    s.validate();
    z0 = layout.unknowns(s);
    for (int i = 0; i < n; ++i)
      require_argument(z0[i] >= lower[i] && z0[i] <= upper[i], at + "start: " + names[i], z0[i],
                       "inside the bounds [" + detail::number(lower[i]) + ", " + detail::number(upper[i]) + "] (F3)");
  }

  // (F1) residuals model - (rig - offset), weighted by 1 / (max_abs sqrt(points)) per curve.
  Eigen::Index m = 0;
  for (std::size_t k = 0; k < nl; ++k) m += fx[k].slips.size() + 2 * fy[k].slips.size();
  solve::BoundedLeastSquaresProblem problem;
  problem.residual_count = m;
  problem.lower_bounds = lower;
  problem.upper_bounds = upper;
  problem.weights.resize(m);
  {
    Eigen::Index i = 0;
    const auto weigh = [&](const FitCurveData& c, double w) {
      const double wi = w / (c.max_abs * std::sqrt(static_cast<double>(c.slips.size())));
      for (std::size_t p = 0; p < c.slips.size(); ++p) problem.weights[i++] = wi;
    };
    for (std::size_t k = 0; k < nl; ++k) {
      weigh(fx[k], options.weight_Fx);
      weigh(fy[k], options.weight_Fy);
      weigh(mz[k], options.weight_Mz);
    }
  }
  const double sG_x = options.sG_x, sG_y = options.sG_y;
  const auto model = [&](const Eigen::VectorXd& z) {
    return layout.parameters(z, FN, L1, L2, sG_x, sG_y);
  };
  problem.residual = [&](const Eigen::VectorXd& z, Eigen::VectorXd& r) {
    const TMeasyParameters p = model(z);
    Eigen::Index i = 0;
    try {
      for (std::size_t k = 0; k < nl; ++k) {
        const double Fz = curves.loads[k].load_N;
        for (std::size_t j = 0; j < fx[k].slips.size(); ++j)
          r[i++] = tmeasy_forces(p, Fz, fx[k].slips[j], 0.0).Fx - fx[k].values[j];
        const Eigen::Index i_mz = i + static_cast<Eigen::Index>(fy[k].slips.size());
        for (std::size_t j = 0; j < fy[k].slips.size(); ++j) {
          const TMeasyForces f = tmeasy_forces(p, Fz, 0.0, fy[k].slips[j]);
          r[i + j] = f.Fy - fy[k].values[j];
          r[i_mz + j] = f.Mz - mz[k].values[j];
        }
        i = i_mz + static_cast<Eigen::Index>(fy[k].slips.size());
      }
    } catch (const ArgumentError& error) {
      // The load law (T2) has left a curve undefined at a tested load outside [F_N, 2 F_N]:
      // not a point of the model, Ipopt shortens its step.
      throw NumericalError(std::string("TMEasy fit: ") + error.what());
    }
  };

  solve::LeastSquaresOptions ls;
  ls.tolerance = options.tolerance;
  ls.max_iterations = options.max_iterations;
  ls.parameter_scale = scale;
  const solve::LeastSquaresResult solved = solve::solve_least_squares_with_ipopt(problem, z0, ls);

  TMeasyFitResult out;
  out.parameters = model(solved.parameters);
  out.parameters.validate();
  out.start = model(z0);
  out.cost = solved.cost;
  out.iterations = solved.iterations;
  out.ipopt_status = solved.status_name;
  out.converged = solved.converged;
  out.last_evaluation_failure = solved.last_evaluation_failure;
  for (int i = 0; i < n; ++i) {
    const double room = 1e-6 * (upper[i] - lower[i]);
    if (solved.parameters[i] - lower[i] <= room || upper[i] - solved.parameters[i] <= room)
      out.unknowns_at_bounds.push_back(names[i]);
  }
  Eigen::Index i = 0;
  for (std::size_t k = 0; k < nl; ++k) {
    const TabularLoadCurves& r = curves.loads[k];
    const TMeasyLoadPoint lp = tmeasy_at_load(out.parameters, r.load_N);
    TMeasyFitLoad f;
    f.load_N = r.load_N;
    f.free_rolling_Fx_N = fx[k].offset;
    f.free_rolling_Fy_N = fy[k].offset;
    f.free_rolling_Mz_Nm = mz[k].offset;
    f.contact_length_m = curves.contact_length_m[k];
    f.model_contact_length_m = lp.contact_length;
    const auto summary = [&](const FitCurveData& c, Eigen::Index first) {
      TMeasyCurveFit fit;
      fit.points = c.slips.size();
      const auto seg = solved.residuals.segment(first, static_cast<Eigen::Index>(fit.points));
      fit.rms = std::sqrt(seg.squaredNorm() / static_cast<double>(fit.points));
      fit.max_abs = c.max_abs;
      fit.relative_rms = fit.rms / c.max_abs;
      return fit;
    };
    f.Fx = summary(fx[k], i);
    i += static_cast<Eigen::Index>(fx[k].slips.size());
    f.Fy = summary(fy[k], i);
    i += static_cast<Eigen::Index>(fy[k].slips.size());
    f.Mz = summary(mz[k], i);
    i += static_cast<Eigen::Index>(mz[k].slips.size());
    const double last_x = fx[k].slips.back(), last_y = fy[k].slips.back();
    f.Fx.peak_beyond_data = lp.x.slip_at_maximum > last_x;
    f.Fx.saturation_beyond_data = lp.x.slip_at_sliding > last_x;
    f.Fy.peak_beyond_data = lp.y.slip_at_maximum > last_y;
    f.Fy.saturation_beyond_data = lp.y.slip_at_sliding > last_y;
    f.Mz.peak_beyond_data = lp.trail.slip_at_zero_trail > last_y;
    f.Mz.saturation_beyond_data =
        (options.nMz == 1 ? lp.trail.slip_at_vanishing : lp.trail.slip_at_zero_trail) > last_y;
    out.loads.push_back(f);
  }
  return out;
}

} // namespace fetire::massless
