// A shell problem file's analysis (io/shell_problem.hpp, `fetire shell`) for the
// corotational element, compiled once for fetire's own programs (FETIRE_SHELL_PROBLEM_INSTANCES).
#include "fetire/element/corotational.hpp"
#include "fetire/io/shell_problem.hpp"

FETIRE_SHELL_PROBLEM_INSTANCES(, fetire::element::CorotationalTrapezoid)
