// fetire massless: a massless model file's steady-state forces at one load and slip; see
// commands.hpp. Its own translation unit like the other subcommands, so that fetire.cpp
// parses options without the model and file headers.

#include "commands.hpp"

#include <cmath>
#include <iostream>
#include <numbers>
#include <string>
#include <variant>

#include <nlohmann/json.hpp>

#include "fetire/core/error.hpp"
#include "fetire/io/massless_model_file.hpp"
#include "fetire/massless/force_element.hpp"

namespace fetire::cli {

int run_massless(const MasslessCommand& c) {
  // The options first, each named as on the command line; then the file, whose errors name it.
  require_argument(std::isfinite(c.load) && c.load >= 0.0, "--load [N]", c.load,
                   "a finite load >= 0 (the option is required)");
  require_argument(std::isfinite(c.sx), "--sx", c.sx, "a finite longitudinal slip (a fraction: 0.1 is 10 %)");
  require_argument(std::isfinite(c.alpha_deg) && std::abs(c.alpha_deg) < 90.0, "--alpha-deg [deg]", c.alpha_deg,
                   "a slip angle in (-90, 90)");
  require_argument(c.camber_deg == 0.0, "--camber-deg [deg]", c.camber_deg,
                   "0: the massless models (TMEasy, tabular) have no camber dependence yet "
                   "(docs/theory/massless.md), so a camber is refused rather than ignored");

  const io::MasslessModelFile file = io::read_massless_model(c.model_file);
  const double sy = std::tan(c.alpha_deg * std::numbers::pi / 180.0);  // the models' s_y = tan(alpha)
  const massless::SteadyStateForces f =
      std::visit([&](const auto& model) { return massless::steady_state_forces(model, c.load, c.sx, sy); }, file.model);

  nlohmann::ordered_json out;
  out["Fx_N"] = f.Fx;
  out["Fy_N"] = f.Fy;
  out["Mz_Nm"] = f.Mz;
  std::cout << out.dump() << '\n';  // nlohmann's shortest round-trip form of each double
  return 0;
}

} // namespace fetire::cli
