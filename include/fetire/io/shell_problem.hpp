#pragma once
/// \file
/// Shell problem files (schema: docs/shell-problem-format.md) for `fetire shell`: reading a
/// JSON problem into a shell::ShellDescription and the analysis it asks for, running it with
/// an element policy, and the JSON result. Every problem in a file is a FileError naming the
/// file, the key path, the value and what was expected; unknown keys are refused.

#include <algorithm>
#include <array>
#include <cstddef>
#include <fstream>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fetire/core/error.hpp"
#include "fetire/core/fwd.hpp"
#include "fetire/io/json_reader.hpp"
#include "fetire/io/tire_file.hpp"
#include "fetire/material/laminate.hpp"
#include "fetire/shell/structure.hpp"

namespace fetire::io {

/// The analysis of a shell problem (the file's `analysis.type`).
enum class ShellAnalysis {
  modal,             ///< "modal": the lowest natural frequencies at the reference state
  linear_static,     ///< "static": K(q_ref) u = Q(q_ref)
  nonlinear_static,  ///< "nonlinear-static": Newton with load increments
};

/// The file's name of an analysis.
inline const char* analysis_name(ShellAnalysis analysis) {
  switch (analysis) {
    case ShellAnalysis::modal: return "modal";
    case ShellAnalysis::linear_static: return "static";
    case ShellAnalysis::nonlinear_static: return "nonlinear-static";
  }
  return "?";
}

/// A shell problem as read from a file.
struct ShellProblem {
  std::string source_file;
  std::string element = "craig-bampton";   ///< element policy: "craig-bampton" or "corotational"
  shell::ShellDescription description;
  ShellAnalysis analysis = ShellAnalysis::modal;
  shell::ModalOptions modal;               ///< used by ShellAnalysis::modal
  shell::NewtonOptions newton;             ///< used by ShellAnalysis::nonlinear_static
};

namespace detail {

inline material::Laminate read_shell_material(const JsonReader& r) {
  r.only_keys({"isotropic", "laminate"});
  if (r.has("isotropic") == r.has("laminate")) r.fail("an object with exactly one of the keys 'isotropic', 'laminate'");
  if (r.has("isotropic")) {
    const auto iso = r["isotropic"];
    iso.only_keys({"E", "nu", "rho", "thickness"});
    material::RubberLayer layer;
    layer.name = iso.key();
    layer.young_modulus = iso["E"].positive("Young's modulus, Pa");
    layer.poisson_ratio = poisson_ratio(iso["nu"]);
    layer.density = iso["rho"].positive("density, kg/m^3");
    layer.thickness = iso["thickness"].positive("thickness, m");
    const std::vector<material::Layer> layers{layer};
    return material::laminate(std::span<const material::Layer>(layers), 0.5 * layer.thickness);
  }
  const auto lam = r["laminate"];
  lam.only_keys({"layers", "reference_from_inner_face_m"});
  std::vector<material::Layer> layers;
  double thickness = 0.0;
  for (const auto& layer_reader : lam["layers"].array(1)) {
    layers.push_back(read_layer(layer_reader));
    thickness += material::layer_thickness(layers.back());
  }
  const double reference =
      lam["reference_from_inner_face_m"].number_in(0.0, thickness, "within the stack, 0 to its thickness in m");
  try {
    return material::laminate(std::span<const material::Layer>(layers), reference);
  } catch (const ArgumentError& error) {
    lam.fail(std::string("a valid laminate: ") + error.what());
  }
}

inline std::size_t node_index(const JsonReader& r, std::size_t node_count) {
  return r.integer_in(0, node_count - 1, "a node index, 0-based, below the number of nodes " + std::to_string(node_count));
}

} // namespace detail

/// Reads a shell problem from a parsed JSON document.
/// \param document the problem (schema: docs/shell-problem-format.md)
/// \param file the file name for error messages
/// \throws FileError naming the file, the key, the value and the expectation
inline ShellProblem read_shell_problem(const nlohmann::json& document, const std::string& file) {
  using namespace detail;
  const JsonReader top(document, file);
  top.only_keys({"element", "material", "nodes", "elements", "fixed", "loads", "pressure", "drilling", "analysis"});
  ShellProblem problem;
  problem.source_file = file;
  shell::ShellDescription& d = problem.description;

  problem.element = top["element"].string();
  if (problem.element != "craig-bampton" && problem.element != "corotational")
    top["element"].fail("\"craig-bampton\" or \"corotational\"");

  d.laminates = {read_shell_material(top["material"])};

  const auto nodes_reader = top["nodes"];
  for (const auto& node : nodes_reader.array(4)) d.nodes.push_back(node.vector3());
  const std::size_t node_count = d.nodes.size();

  std::vector<bool> used(node_count, false);
  const auto elements_reader = top["elements"];
  for (const auto& element_reader : elements_reader.array(1)) {
    const auto entries = element_reader.array();
    if (entries.size() != 4) element_reader.fail("4 node indices, counter-clockwise about the element's normal");
    std::array<std::size_t, 4> nodes{};
    std::array<Vector3, 4> positions;
    for (std::size_t i = 0; i < 4; ++i) {
      nodes[i] = node_index(entries[i], node_count);
      for (std::size_t j = 0; j < i; ++j)
        if (nodes[j] == nodes[i]) entries[i].fail("4 distinct node indices");
      positions[i] = d.nodes[nodes[i]];
      used[nodes[i]] = true;
    }
    try {
      (void)shell::element_geometry(positions, element_reader.key());
    } catch (const ArgumentError& error) {
      element_reader.fail(std::string("a flat, convex quadrilateral, counter-clockwise about its normal: ") +
                          error.what());
    }
    d.elements.push_back(nodes);
  }
  for (std::size_t n = 0; n < node_count; ++n)
    if (!used[n]) nodes_reader[n].fail("a node of at least one element (a node in no element has no stiffness)");

  if (top.has("fixed"))
    for (const auto& support_reader : top["fixed"].array()) {
      support_reader.only_keys({"node", "dofs"});
      shell::Support support;
      support.node = node_index(support_reader["node"], node_count);
      const auto dofs = support_reader["dofs"];
      support.coordinates = dofs.string();
      std::string wrong;  // the letters that are not coordinate names, quoted
      int wrong_count = 0;
      for (const char c : support.coordinates)
        if (std::find(shell::coordinate_letters.begin(), shell::coordinate_letters.end(), c) ==
            shell::coordinate_letters.end()) {
          wrong += std::string(wrong_count++ ? ", '" : "; '") + c + "'";
        }
      if (support.coordinates.empty() || wrong_count > 0)
        dofs.fail("one or more of the letters x y z (positions) and X Y Z (rotations), e.g. \"xyzXYZ\"" + wrong +
                  (wrong_count == 0 ? "" : wrong_count == 1 ? " is not one of them" : " are not among them"));
      d.supports.push_back(support);
    }

  if (top.has("loads"))
    for (const auto& load_reader : top["loads"].array()) {
      load_reader.only_keys({"node", "force", "moment"});
      shell::NodalLoad load;
      load.node = node_index(load_reader["node"], node_count);
      if (!load_reader.has("force") && !load_reader.has("moment")) load_reader.fail("a 'force' or a 'moment' (or both)");
      if (load_reader.has("force")) load.force = load_reader["force"].vector3();
      if (load_reader.has("moment")) load.moment = load_reader["moment"].vector3();
      d.loads.push_back(load);
    }

  if (top.has("pressure")) d.pressure = top["pressure"].number();

  if (top.has("drilling")) {
    const auto drilling = top["drilling"];
    drilling.only_keys({"stiffness_factor", "fictitious_frequency_Hz"});
    if (drilling.has("stiffness_factor"))
      d.drilling.stiffness_factor = drilling["stiffness_factor"].positive("drilling DOF stiffness factor (33.3.4)");
    if (drilling.has("fictitious_frequency_Hz"))
      d.drilling.fictitious_frequency = drilling["fictitious_frequency_Hz"].positive("drilling DOF fictitious frequency, Hz");
  }

  const auto analysis = top["analysis"];
  const std::string type = analysis["type"].string();
  if (type == "modal") {
    analysis.only_keys({"type", "count"});
    problem.analysis = ShellAnalysis::modal;
    if (analysis.has("count")) problem.modal.count = static_cast<int>(analysis["count"].integer_in(1, 10000, "number of modes"));
  } else if (type == "static") {
    analysis.only_keys({"type"});
    problem.analysis = ShellAnalysis::linear_static;
  } else if (type == "nonlinear-static") {
    analysis.only_keys({"type", "increments", "max_iterations", "residual_tolerance", "increment_tolerance"});
    problem.analysis = ShellAnalysis::nonlinear_static;
    if (analysis.has("increments"))
      problem.newton.increments = static_cast<int>(analysis["increments"].integer_in(1, 100000, "load increments"));
    if (analysis.has("max_iterations"))
      problem.newton.max_iterations =
          static_cast<int>(analysis["max_iterations"].integer_in(1, 1000, "Newton iterations per increment"));
    if (analysis.has("residual_tolerance"))
      problem.newton.residual_tolerance = analysis["residual_tolerance"].positive("relative to the load");
    if (analysis.has("increment_tolerance"))
      problem.newton.increment_tolerance = analysis["increment_tolerance"].positive("relative to the structure's size");
  } else {
    analysis["type"].fail("\"modal\", \"static\" or \"nonlinear-static\"");
  }
  if (problem.analysis == ShellAnalysis::modal) {
    std::vector<bool> fixed(6 * node_count, false);
    for (const auto& support : d.supports) {
      const auto mask = shell::coordinate_mask(support.coordinates, "fixed");
      for (std::size_t k = 0; k < 6; ++k) fixed[6 * support.node + k] = fixed[6 * support.node + k] || mask[k];
    }
    const auto free = static_cast<std::size_t>(std::count(fixed.begin(), fixed.end(), false));
    if (static_cast<std::size_t>(problem.modal.count) >= free)
      (analysis.has("count") ? analysis["count"] : analysis)
          .fail("fewer modes (default 6) than free coordinates (" + std::to_string(free) + ")");
  }
  return problem;
}

/// Reads a shell problem file. \throws FileError naming file, key, value and expectation.
inline ShellProblem read_shell_problem(const std::string& file) { return read_shell_problem(parse_json_file(file), file); }

namespace detail {

inline nlohmann::json displacements_json(const std::vector<Vector6>& displacements) {
  nlohmann::json out = nlohmann::json::array();
  for (const Vector6& u : displacements) out.push_back({u[0], u[1], u[2], u[3], u[4], u[5]});
  return out;
}

} // namespace detail

/// Runs a shell problem with element policy E (the caller picks E from problem.element) and
/// returns the result document (schema: docs/shell-problem-format.md, "Result file"):
/// `frequencies_hz` and `mode_shapes` (modal), `displacements` per node (static; the final
/// state for nonlinear-static) and `increments` (nonlinear-static).
/// \param observer called after each converged load increment (nonlinear-static)
/// \throws ArgumentError from the structure, NumericalError when a solve fails
template <shell::ShellElement E>
nlohmann::json run_shell_problem(const ShellProblem& problem,
                                 const std::function<void(const shell::LoadIncrement&)>& observer = {}) {
  const shell::ShellModel<E> model(problem.description);
  shell::ShellData<E> data(model);
  nlohmann::json result;
  result["format"] = "fetire-shell-result";
  result["problem"] = problem.source_file;
  result["element"] = problem.element;
  result["analysis"] = analysis_name(problem.analysis);
  result["nodes"] = model.node_count;
  result["elements"] = model.elements.size();
  result["free_coordinates"] = model.free_count;
  switch (problem.analysis) {
    case ShellAnalysis::modal: {
      const shell::ModalResult& modes = shell::natural_frequencies(model, data, problem.modal);
      nlohmann::json frequencies = nlohmann::json::array(), shapes = nlohmann::json::array();
      for (Eigen::Index j = 0; j < modes.frequencies_hz.size(); ++j) {
        frequencies.push_back(modes.frequencies_hz[j]);
        shapes.push_back(detail::displacements_json(shell::linear_node_displacements(model, VectorX(modes.shapes.col(j)))));
      }
      result["frequencies_hz"] = frequencies;
      result["mode_shapes"] = shapes;
      break;
    }
    case ShellAnalysis::linear_static: {
      const VectorX& u = shell::linear_static(model, data);
      result["displacements"] = detail::displacements_json(shell::linear_node_displacements(model, u));
      break;
    }
    case ShellAnalysis::nonlinear_static: {
      const auto& increments = shell::nonlinear_static(model, data, problem.newton, observer);
      nlohmann::json list = nlohmann::json::array();
      for (const auto& s : increments)
        list.push_back({{"load_factor", s.load_factor},
                        {"iterations", s.iterations},
                        {"residual_norm", s.residual_norm},
                        {"displacements", detail::displacements_json(s.displacements)}});
      result["displacements"] = detail::displacements_json(shell::node_displacements(model, data.q));
      result["increments"] = list;
      break;
    }
  }
  return result;
}

/// Writes a JSON document to a file (indented). \throws FileError when the file cannot be written.
inline void write_json_file(const std::string& file, const nlohmann::json& document) {
  std::ofstream out(file);
  if (!out) throw FileError(file, "(file)", "'" + file + "'", "a writable file");
  out << document.dump(2) << '\n';
  if (!out) throw FileError(file, "(file)", "'" + file + "'", "a writable file (writing failed)");
}

} // namespace fetire::io

/// run_shell_problem for element policy E, compiled once for fetire's own programs
/// (instances/shell_problem_*.cpp, one unit per element; see FETIRE_ELEMENT_INSTANCES in
/// element/floating_frame.hpp).
#define FETIRE_SHELL_PROBLEM_INSTANCES(kind, E)                           \
  kind template nlohmann::json fetire::io::run_shell_problem<E>(          \
      const fetire::io::ShellProblem&, const std::function<void(const fetire::shell::LoadIncrement&)>&);

#ifdef FETIRE_EXTERN_TEMPLATES
#include "fetire/element/corotational.hpp"
#include "fetire/element/craig_bampton.hpp"
FETIRE_SHELL_PROBLEM_INSTANCES(extern, fetire::element::CraigBamptonTrapezoid)
FETIRE_SHELL_PROBLEM_INSTANCES(extern, fetire::element::CorotationalTrapezoid)
#endif
