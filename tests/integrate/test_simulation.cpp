// Tests of integrate/simulation.hpp and integrate/state_file.hpp: observers, stop event,
// progress, a failing run that keeps its results, save / load / continue, signatures,
// and the equilibrium by integration (33.3.13.2.1).
#include "fetire/integrate/simulation.hpp"
#include "fetire/integrate.hpp"  // the umbrella compiles with the parts

#include <catch2/catch.hpp>

#include <Eigen/SparseLU>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "fetire/core/error.hpp"
#include "fetire/integrate/generalized_alpha.hpp"
#include "fetire/integrate/state_file.hpp"
#include "systems.hpp"

namespace {

using fetire::integrate::GeneralizedAlpha;
using fetire::integrate::GeneralizedAlphaOptions;
using fetire::integrate::IntegrationError;
using fetire::integrate::Simulation;
using fetire::integrate::State;
using fetire::integrate::StopReason;
using fetire::test::SpringChain;

std::string output_path(const std::string& name) { return std::string(FETIRE_TEST_OUTPUT_DIR) + "/" + name; }

/// The chain, but evaluate throws NumericalError after t_fail (an element that fails).
class FailingChain : public SpringChain {
public:
  explicit FailingChain(double t_fail) : SpringChain(4, 1.0, 100.0), t_fail_(t_fail) {}
  void evaluate(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& a, bool j) {
    if (t > t_fail_) throw fetire::NumericalError("element frame did not converge");
    SpringChain::evaluate(t, q, v, a, j);
  }

private:
  double t_fail_;
};

/// The chain under a constant load f: F = M q_ddot + D q_dot + K q - f.
class LoadedChain : public SpringChain {
public:
  LoadedChain(int n, double mass, double stiffness, double beta, Eigen::VectorXd load)
      : SpringChain(n, mass, stiffness, beta), load_(std::move(load)) {}
  void evaluate(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& a, bool j) {
    SpringChain::evaluate(t, q, v, a, j);
    loaded_ = SpringChain::residual() - load_;
  }
  const Eigen::VectorXd& residual() const { return loaded_; }

private:
  Eigen::VectorXd load_, loaded_;
};

using ChainSimulation = Simulation<SpringChain, GeneralizedAlpha>;

GeneralizedAlphaOptions adaptive_options() {
  GeneralizedAlphaOptions o;
  o.adaptive = true;
  o.step = 1e-3;
  o.relative_tolerance = 1e-5;
  o.absolute_tolerance = 1e-7;
  o.keep_decomposition_steps = 5;
  return o;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

} // namespace

TEST_CASE("observers see every accepted step, the stop event stops at the first step it holds", "[integrate][fast]") {
  SpringChain chain(5, 1.0, 100.0);
  const double period = 2.0 * M_PI / chain.natural_frequency(1);
  GeneralizedAlphaOptions o;
  o.step = period / 100.0;
  ChainSimulation simulation(chain, o, 0.0, 0.01 * chain.mode(1), Eigen::VectorXd::Zero(5));
  std::vector<double> times;
  std::vector<double> fractions;
  simulation.add_observer([&](double t, const Eigen::VectorXd&, const Eigen::VectorXd&) { times.push_back(t); });
  simulation.set_progress([&](double f) { fractions.push_back(f); });

  const auto full = simulation.run_to(0.5 * period);
  CHECK(full.completed);
  CHECK(full.stop_reason == StopReason::end_time);
  CHECK(full.time == 0.5 * period);
  CHECK(full.steps == 50);
  CHECK(times.size() == 50);
  CHECK(fractions.back() == 1.0);
  CHECK(std::is_sorted(fractions.begin(), fractions.end()));

  // The last mass passes through zero again at 3/4 of the period.
  simulation.set_stop_event([](double, const Eigen::VectorXd& q, const Eigen::VectorXd&) { return q[4] > 0.0; },
                            "last mass back through zero");
  const auto stopped = simulation.run_to(2.0 * period);
  CHECK_FALSE(stopped.completed);
  CHECK(stopped.stop_reason == StopReason::stop_event);
  CHECK(stopped.message == "last mass back through zero");
  CHECK(stopped.time >= 0.75 * period - 0.1 * o.step);
  CHECK(stopped.time <= 0.75 * period + 1.5 * o.step);
  CHECK(stopped.time == times.back());
  CHECK(simulation.q()[4] > 0.0);

  simulation.clear_stop_event();
  simulation.set_max_steps(10);
  const auto limited = simulation.run_to(2.0 * period);
  CHECK(limited.stop_reason == StopReason::max_steps);
  CHECK(limited.steps == 10);
}

TEST_CASE("a failing run stops with the time and the cause and keeps what was observed", "[integrate][fast]") {
  const double t_fail = 0.2345;
  FailingChain chain(t_fail);
  GeneralizedAlphaOptions o;
  o.step = 0.01;
  o.min_step = 1e-8;
  Simulation<FailingChain, GeneralizedAlpha> simulation(chain, o, 0.0, 0.01 * chain.mode(1), Eigen::VectorXd::Zero(4));
  std::vector<double> times;
  std::vector<Eigen::VectorXd> states;
  simulation.add_observer([&](double t, const Eigen::VectorXd& q, const Eigen::VectorXd&) {
    times.push_back(t);
    states.push_back(q);
  });
  const auto result = simulation.run_to(1.0);
  INFO(result.message);
  CHECK_FALSE(result.completed);
  CHECK(result.stop_reason == StopReason::integration_error);
  CHECK(result.time <= t_fail);
  CHECK(result.time > t_fail - 1e-6);
  CHECK(result.failed_step > 0.0);
  CHECK(result.failed_step < 1e-7);
  CHECK(contains(result.message, "element frame did not converge"));
  CHECK(contains(result.message, "integration stopped at t = 0.2344999"));  // 9 significant digits
  REQUIRE(!times.empty());
  CHECK(times.back() == result.time);
  CHECK(states.back() == simulation.q());
  CHECK(times.size() == static_cast<std::size_t>(result.steps));
  REQUIRE(result.error);
  CHECK_THROWS_AS(std::rethrow_exception(result.error), IntegrationError);
}

TEST_CASE("state files round-trip doubles exactly and keep named history blocks", "[integrate][fast]") {
  State state;
  state.time = 0.1 + 0.2;
  state.q.resize(8);
  state.q << 0.1, 1.0 / 3.0, -2.0 / 7.0, 1e-300, 5e-324, std::numeric_limits<double>::max(), -0.0, M_PI;
  state.q_dot = state.q.reverse() * 0.7;
  state.history["bristle_anchors"] = Eigen::VectorXd::LinSpaced(5, -1.0 / 3.0, 1.0 / 7.0);
  const std::string path = output_path("state_roundtrip.json");
  const std::string signature = "fetire-tire n_s=24 n_alpha=60 coordinates=8286";
  fetire::integrate::save_state(path, state, signature);
  const State loaded = fetire::integrate::load_state(path, signature, 8);
  CHECK(loaded.time == state.time);
  CHECK(loaded.q == state.q);
  CHECK(loaded.q_dot == state.q_dot);
  REQUIRE(loaded.history.count("bristle_anchors") == 1);
  CHECK(loaded.history.at("bristle_anchors") == state.history.at("bristle_anchors"));
  CHECK_THROWS_AS(fetire::integrate::load_state(path, signature, 9), fetire::FileError);

  state.q[0] = std::nan("");
  CHECK_THROWS_AS(fetire::integrate::save_state(path, state, signature), fetire::ArgumentError);
}

TEST_CASE("a state file of another mesh, a missing or a garbled file is a FileError that says why",
          "[integrate][fast]") {
  const std::string path = output_path("state_signature.json");
  State state{0.5, Eigen::VectorXd::Ones(3), Eigen::VectorXd::Zero(3), {}};
  fetire::integrate::save_state(path, state, "fetire-tire n_s=24 n_alpha=60 coordinates=8286");
  try {
    fetire::integrate::load_state(path, "fetire-tire n_s=12 n_alpha=40 coordinates=2646");
    FAIL("no FileError");
  } catch (const fetire::FileError& e) {
    INFO(e.what());
    CHECK(e.key() == "mesh_signature");
    CHECK(contains(e.what(), "n_s=24 n_alpha=60 coordinates=8286"));
    CHECK(contains(e.what(), "n_s=12 n_alpha=40 coordinates=2646"));
    CHECK(contains(e.what(), path));
  }
  CHECK_THROWS_AS(fetire::integrate::load_state(output_path("no_such_state.json"), "x"), fetire::FileError);
  const std::string garbled = output_path("state_garbled.json");
  {
    std::ofstream out(garbled);
    out << "{\"format\": \"fetire-state\", \"q\": [1, 2,";
  }
  CHECK_THROWS_AS(fetire::integrate::load_state(garbled, "x"), fetire::FileError);
  {
    std::ofstream out(garbled);
    out << R"({"format": "fetire-state", "mesh_signature": "x", "time": 0, "q": [1, "two"], "q_dot": [0, 0]})";
  }
  try {
    fetire::integrate::load_state(garbled, "x");
    FAIL("no FileError");
  } catch (const fetire::FileError& e) {
    CHECK(e.key() == "q[1]");
  }
}

TEST_CASE("save at t1, load into a new simulation, continue to t2: the same as an uninterrupted run reset at t1",
          "[integrate][fast]") {
  const double t1 = 0.37, t2 = 1.1;
  const std::string signature = "spring-chain n=6";
  const std::string path = output_path("state_continue.json");
  const Eigen::VectorXd q0 = Eigen::VectorXd::LinSpaced(6, 0.01, -0.02);
  const Eigen::VectorXd v0 = Eigen::VectorXd::Constant(6, 0.05);

  // Uninterrupted (with the same restart at t1).
  SpringChain chain_a(6, 1.0, 100.0, 0.002);
  ChainSimulation a(chain_a, adaptive_options(), 0.0, q0, v0);
  REQUIRE(a.run_to(t1).completed);
  fetire::integrate::save_state(path, a.state(), signature);
  a.restore(a.state());
  REQUIRE(a.run_to(t2).completed);

  // Saved and continued in a new simulation on a new system.
  SpringChain chain_b(6, 1.0, 100.0, 0.002);
  const State loaded = fetire::integrate::load_state(path, signature, chain_b.size());
  CHECK(loaded.time == t1);
  ChainSimulation b(chain_b, adaptive_options(), loaded);
  REQUIRE(b.run_to(t2).completed);
  CHECK(b.time() == a.time());
  CHECK(b.q() == a.q());  // bitwise
  CHECK(b.q_dot() == a.q_dot());

  // Without the restart the runs differ at the level of the local error: a restart forgets
  // the pseudo-accelerations and the step history, so bitwise equality is impossible there.
  SpringChain chain_c(6, 1.0, 100.0, 0.002);
  ChainSimulation c(chain_c, adaptive_options(), 0.0, q0, v0);
  REQUIRE(c.run_to(t2).completed);
  const double difference = (c.q() - a.q()).norm() / a.q().norm();
  INFO("uninterrupted without restart vs restarted at t1: relative difference " << difference);
  CHECK(difference < 1e-3);
}

TEST_CASE("equilibrium by integration of a damped chain under a constant load converges to K^-1 f",
          "[integrate][fast]") {
  const int n = 5;
  const Eigen::VectorXd load = Eigen::VectorXd::LinSpaced(n, 1.0, 3.0);
  LoadedChain chain(n, 1.0, 100.0, 0.1, load);
  const double omega = chain.natural_frequency(1);
  GeneralizedAlphaOptions o;
  o.adaptive = true;
  o.step = 1e-3;
  o.rho_infinity = 0.5;
  o.relative_tolerance = 1e-6;
  o.absolute_tolerance = 1e-9;
  o.keep_decomposition_steps = 10;
  fetire::integrate::EquilibriumByIntegrationOptions e;
  e.kinetic_energy_threshold = 1e-14;
  e.settle_time = M_PI / omega;  // half the longest period
  e.maximum_time = 200.0;
  const auto result =
      fetire::integrate::equilibrium_by_integration<GeneralizedAlpha>(chain, o, 0.0, Eigen::VectorXd::Zero(n), e);
  Eigen::SparseLU<fetire::integrate::SparseMatrix> lu(chain.jacobian_q());
  const Eigen::VectorXd exact = lu.solve(load);
  const double error = (result.q - exact).norm() / exact.norm();
  INFO("stopped at t = " << result.time << " s with kinetic energy " << result.kinetic_energy << " J after "
                         << result.run.steps << " steps: relative error " << error);
  CHECK(result.converged);
  CHECK(result.run.stop_reason == StopReason::stop_event);
  CHECK(result.kinetic_energy < 1e-14);
  CHECK(error < 1e-5);
}
