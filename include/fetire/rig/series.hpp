#pragma once
/// \file
/// The automatic test series of the rig (33.3.14.1): R0 from the minimum-load equilibrium,
/// then for each load in ascending order, in the manual's order, the load equilibrium and the
/// static tests (deflection, patch length, Kx, Ky, Kz, Kaz, k_mz), free rolling (r_e0),
/// Fy and Mz against alpha, Fx against s_x; after them the standing wheel's turn (M_z,max,
/// which the manual compares with k_mz f0 N). Progress goes to an observer (load, test,
/// fraction), and so does every finished load and every accepted step; a stop request ends
/// the series at the next step, and the loads finished before it are kept whole: a later call
/// with them as `finished` goes on from the next load (resume).

#include <cmath>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "fetire/contact/road_contact.hpp"
#include "fetire/core/error.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/integrate/generalized_alpha.hpp"
#include "fetire/rig/free_rolling.hpp"
#include "fetire/rig/monitor.hpp"
#include "fetire/rig/options.hpp"
#include "fetire/rig/results.hpp"
#include "fetire/rig/rig_tire.hpp"
#include "fetire/rig/slip_tests.hpp"
#include "fetire/rig/standing_turn.hpp"
#include "fetire/rig/static_tests.hpp"

namespace fetire::rig {

/// Progress of the series: the load (N; 0 for the minimum-load equilibrium), the test, the
/// fraction of that test done.
using SeriesProgress = std::function<void(double load, SeriesTest test, double fraction)>;

struct SeriesResult;

/// What a caller sees of a running series and how it stops it (all optional).
struct SeriesMonitor {
  SeriesProgress progress;
  std::function<bool()> stop_requested;  ///< polled after every accepted step: true stops the series
  /// After each finished load, with the result so far (e.g. to save it: an interrupted series
  /// resumes from what was saved).
  std::function<void(const SeriesResult&)> load_finished;
  /// After every accepted step of the dynamic tests: the load, the test, and as TestMonitor::on_step.
  std::function<void(double load, SeriesTest test, double t, const VectorX& wheel_coordinates,
                     const contact::ContactData& contact)>
      on_step;
};

namespace detail {

/// A test's run that did not reach its end: the series stops there.
inline bool stopped_early(const integrate::RunResult& run, SeriesResult& series, double load, SeriesTest test) {
  if (run.completed) return false;
  series.message = std::string(series_test_name(test)) + " at " + std::to_string(load) + " N stopped at t = " +
                   std::to_string(run.time) + " s: " + run.message;
  return true;
}

} // namespace detail

/// Runs the series on `rig` (see the file comment). `finished` holds loads done by an earlier,
/// interrupted call with the same settings (and its R0 as `finished_unloaded_radius`): they
/// are kept and skipped. A stop request, a failed integration or a failed static solve ends
/// the series after the loads finished before it (result.message says which test, at what
/// load, when and why).
/// \throws ArgumentError for bad options, or `finished` loads that are not the first of `options.loads`
template <template <class> class Integrator = integrate::GeneralizedAlpha, element::ElementFormulation E,
          RigContactLaw Law>
SeriesResult run_series(RigTire<E, Law>& rig, const SeriesOptions& options, const SeriesMonitor& monitor = {},
                        std::vector<LoadResult> finished = {}, double finished_unloaded_radius = 0.0) {
  options.validate(rig.tire_weight());
  require_argument(finished.size() <= options.loads.size(), "finished loads", finished.size(),
                   "at most the series' " + std::to_string(options.loads.size()));
  for (std::size_t i = 0; i < finished.size(); ++i)
    require_argument(std::abs(finished[i].load - options.loads[i]) <= 1e-9 * options.loads[i],
                     "finished load " + std::to_string(i) + " [N]", finished[i].load,
                     "the series' load " + std::to_string(options.loads[i]) + " N (resume with the same loads)");
  const SeriesProgress& progress = monitor.progress;
  const auto monitor_for = [&](double load, SeriesTest test) {
    TestMonitor test_monitor;
    if (progress) test_monitor.progress = [&progress, load, test](double fraction) { progress(load, test, fraction); };
    test_monitor.stop_requested = monitor.stop_requested;
    if (monitor.on_step)
      test_monitor.on_step = [&monitor, load, test](double t, const VectorX& q, const contact::ContactData& contact) {
        monitor.on_step(load, test, t, q, contact);
      };
    return test_monitor;
  };
  const auto stop_now = [&] { return monitor.stop_requested && monitor.stop_requested(); };

  SeriesResult series;
  series.loads = std::move(finished);
  if (progress) progress(0.0, SeriesTest::minimum_load, 0.0);
  LoadedState minimum;
  try {
    minimum = minimum_load_equilibrium(rig, options.statics);
  } catch (const NumericalError& e) {
    series.message = std::string(series_test_name(SeriesTest::minimum_load)) + " failed: " + e.what();
    return series;
  }
  series.unloaded_radius = series.loads.empty() ? minimum.hub_height : finished_unloaded_radius;
  LoadedState previous = minimum;
  for (std::size_t i = series.loads.size(); i < options.loads.size(); ++i) {
    if (stop_now()) {
      series.message = interrupted_message() + " before " + std::to_string(options.loads[i]) + " N";
      return series;
    }
    const double load = options.loads[i];
    LoadResult r;
    r.load = load;
    if (progress) progress(load, SeriesTest::statics, 0.0);
    LoadedState at;
    try {
      at = loaded_equilibrium(rig, load, options.statics, &previous.q);
      r.statics = static_tests(rig, at, series.unloaded_radius, options.statics);
    } catch (const NumericalError& e) {
      series.message = std::string(series_test_name(SeriesTest::statics)) + " at " + std::to_string(load) +
                       " N failed: " + e.what();
      return series;
    }
    if (progress) progress(load, SeriesTest::statics, 1.0);

    FreeRollingOptions free;
    free.speed = options.speed;
    free.duration = options.free_rolling_time;
    free.averaging_window = options.free_rolling_window;
    free.integrator = options.integrator;
    r.free_rolling = free_rolling<Integrator>(rig, at, free, monitor_for(load, SeriesTest::free_rolling));
    r.free_rolling.time.clear();
    r.free_rolling.spin_history.clear();
    if (detail::stopped_early(r.free_rolling.run, series, load, SeriesTest::free_rolling)) return series;

    // Both slip tests roll at the series' speed from this load's free-rolling radius.
    const auto slip_test = [&](const SlipProgram& program) {
      return SlipTestOptions{options.speed, r.free_rolling.effective_radius, options.settle_time, program,
                             options.integrator};
    };
    r.lateral = lateral_slip_test<Integrator>(rig, at, LateralSlipOptions(slip_test(options.lateral)),
                                              monitor_for(load, SeriesTest::lateral_slip));
    if (detail::stopped_early(r.lateral.run, series, load, SeriesTest::lateral_slip)) return series;

    r.longitudinal = longitudinal_slip_test<Integrator>(
        rig, at, LongitudinalSlipOptions(slip_test(options.longitudinal)), monitor_for(load, SeriesTest::longitudinal_slip));
    if (detail::stopped_early(r.longitudinal.run, series, load, SeriesTest::longitudinal_slip)) return series;

    r.max_yaw_moment_estimate = r.statics.rot_z_sticking_factor * rig.description().contact.f0 * load;
    if (options.standing_turn) {
      r.turn = standing_turn<Integrator>(rig, at, options.turn, monitor_for(load, SeriesTest::standing_turn));
      r.turn.time.clear();
      r.turn.yaw.clear();
      r.turn.yaw_moment.clear();
      if (detail::stopped_early(r.turn.run, series, load, SeriesTest::standing_turn)) return series;
      r.turned = true;
    }
    series.loads.push_back(std::move(r));
    previous = at;
    if (monitor.load_finished) monitor.load_finished(series);
  }
  series.completed = true;
  return series;
}

} // namespace fetire::rig

/// The rig's templates of the series for element policy E, compiled once for fetire's own
/// programs (instances/; see FETIRE_ELEMENT_INSTANCES in element/floating_frame.hpp).
#define FETIRE_RIG_SERIES_INSTANCES(kind, E)                                                                           \
  kind template fetire::rig::SeriesResult fetire::rig::run_series(                                                     \
      fetire::rig::RigTire<E>&, const fetire::rig::SeriesOptions&, const fetire::rig::SeriesMonitor&,                  \
      std::vector<fetire::rig::LoadResult>, double);

#ifdef FETIRE_EXTERN_TEMPLATES
#include "fetire/element/craig_bampton.hpp"
FETIRE_RIG_SERIES_INSTANCES(extern, fetire::element::CraigBamptonTrapezoid)
#endif
