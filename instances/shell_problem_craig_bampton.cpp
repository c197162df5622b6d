// A shell problem file's analysis (io/shell_problem.hpp, `fetire shell`) for the
// craig-bampton element, compiled once for fetire's own programs (FETIRE_SHELL_PROBLEM_INSTANCES).
#include "fetire/element/craig_bampton.hpp"
#include "fetire/io/shell_problem.hpp"

FETIRE_SHELL_PROBLEM_INSTANCES(, fetire::element::CraigBamptonTrapezoid)
