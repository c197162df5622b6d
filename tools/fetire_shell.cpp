// fetire shell: a shell structure of the tire's elements (natural frequencies, linear or
// nonlinear statics; docs/shell-problem-format.md). Its own unit: it compiles the shell
// structure for both element policies, the heaviest part of the program.

#include <cmath>
#include <cstddef>
#include <iomanip>
#include <iostream>
#include <string>

#include "fetire/element/corotational.hpp"
#include "fetire/element/craig_bampton.hpp"
#include "fetire/io/shell_problem.hpp"

#include "commands.hpp"

namespace fetire::cli {

int run_shell(const std::string& problem_file, const std::string& out_file) {
  using namespace fetire;
  const io::ShellProblem problem = io::read_shell_problem(problem_file);
  const auto progress = [](const shell::LoadIncrement& s) {
    std::cerr << "fetire shell: load factor " << s.load_factor << ": converged in " << s.iterations
              << " Newton iterations, residual " << s.residual_norm << '\n';
  };
  const nlohmann::json result = problem.element == element::CorotationalTrapezoid::name
                                    ? io::run_shell_problem<element::CorotationalTrapezoid>(problem, progress)
                                    : io::run_shell_problem<element::CraigBamptonTrapezoid>(problem, progress);
  if (out_file.empty()) {
    std::cout << result.dump(2) << '\n';
    return 0;
  }
  io::write_json_file(out_file, result);
  std::cout << std::setprecision(6) << "shell problem: " << problem_file << "\n  element: " << problem.element
            << "\n  nodes: " << result["nodes"].get<std::size_t>() << ", elements: " << result["elements"].get<std::size_t>()
            << ", free coordinates: " << result["free_coordinates"].get<long long>()
            << "\n  analysis: " << io::analysis_name(problem.analysis) << '\n';
  if (result.contains("frequencies_hz")) {
    std::cout << "  natural frequencies [Hz]:";
    for (const auto& f : result["frequencies_hz"]) std::cout << ' ' << f.get<double>();
    std::cout << '\n';
  }
  if (result.contains("displacements")) {
    double largest = 0.0;
    std::size_t node = 0;
    const auto& u = result["displacements"];
    for (std::size_t n = 0; n < u.size(); ++n) {
      const double norm = std::hypot(u[n][0].get<double>(), u[n][1].get<double>(), u[n][2].get<double>());
      if (norm > largest) {
        largest = norm;
        node = n;
      }
    }
    std::cout << "  largest displacement: " << largest << " m at node " << node << '\n';
  }
  if (result.contains("increments")) std::cout << "  load increments: " << result["increments"].size() << '\n';
  std::cout << "  result: " << out_file << '\n';
  return 0;
}

} // namespace fetire::cli
