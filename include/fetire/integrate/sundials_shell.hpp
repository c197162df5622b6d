#pragma once
/// \file
/// SundialsShell: what the class shells of the SUNDIALS integrators, Ida<System>
/// (integrate/ida.hpp) and Cvode<System> (integrate/cvode.hpp), do alike, written once. It
/// checks the options both take, evaluates the system once to learn its pattern, owns the
/// SUNDIALS objects (context, state vectors, the EliminationSolver with its matrix N, IDA's
/// nonlinear solver, the integrator's memory) and frees them in order, takes one step
/// (`step`: the stop time, the failure's cause in an IntegrationError, the state after it),
/// restarts (`reset`) and collects the statistics. What differs between IDA and CVODE is
/// either a SUNDIALS function of the same role under another prefix (IDASetMaxOrd,
/// CVodeSetMaxOrd: a table, SundialsCalls) or a step of its own (IDASolve against CVode, the
/// initial accelerations, the re-initialisation: member functions of the derived class that
/// the shell calls, CRTP). Theory and citations: docs/theory/integrators-sundials.md.
///
/// Links SUNDIALS::nvecserial_shared, SUNDIALS::sunmatrixsparse_shared and
/// SUNDIALS::sunlinsolklu_shared (all in fetire::fetire).

#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <utility>

#include <Eigen/Core>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include "fetire/core/error.hpp"
#include "fetire/core/sundials_callback.hpp"
#include "fetire/integrate/integrator.hpp"
#include "fetire/integrate/second_order_system.hpp"
#include "fetire/integrate/sundials_common.hpp"

namespace fetire::integrate::detail {

/// Checks a state handed to an integrator: sizes n and finite values.
inline void check_state(const std::string& who, Eigen::Index n, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot,
                        double t) {
  require_argument(std::isfinite(t), who + ": initial time", t, "finite");
  require_argument(q.size() == n, who + ": size of q", q.size(), "system.size() = " + std::to_string(n));
  require_argument(q_dot.size() == n, who + ": size of q_dot", q_dot.size(), "system.size() = " + std::to_string(n));
  require_argument(q.allFinite() && q_dot.allFinite(), who + ": q, q_dot", "non-finite entries", "finite values");
}

/// Joins the parts of an error message with "; " (empty parts are skipped).
inline void append_message(std::string& text, const std::string& part) {
  if (part.empty()) return;
  if (!text.empty()) text += "; ";
  text += part;
}

/// A flag name that SUNDIALS returns in malloc'd memory (IDAGetReturnFlagName,
/// CVodeGetReturnFlagName), as a string; frees it.
inline std::string take_flag_name(char* name, const char* solver, long flag) {
  std::string text = name ? name : std::string(solver) + " flag " + std::to_string(flag);
  std::free(name);
  return text;
}

/// The cause of a step that IDA or CVODE gave up on, for IntegrationError: the flag name, the
/// linear solver's flag after a setup or solve failure, the text of the solver's error
/// handler and the last evaluation failure a callback kept.
inline std::string step_failure_cause(std::string flag_name, bool linear_solver_failed, long linear_flag,
                                      const fetire::detail::CallbackFailures& failures) {
  std::string cause = std::move(flag_name);
  if (linear_solver_failed) cause += " (" + linear_solver_flag_name(linear_flag) + ")";
  append_message(cause, failures.solver_message);
  if (!failures.recoverable.empty()) append_message(cause, "last evaluation failure: " + failures.recoverable);
  return cause;
}

/// The counter functions of one SUNDIALS integrator (IDAGetNumSteps, CVodeGetNumSteps, ...).
struct SundialsCounters {
  int (*steps)(void*, long*);
  int (*error_test_failures)(void*, long*);
  int (*convergence_failures)(void*, long*);
  int (*setups)(void*, long*);  ///< linear-solver setups: factorizations of N
  int (*newton_iterations)(void*, long*);
  int (*last_step)(void*, sunrealtype*);
};

/// One counter of a SUNDIALS integrator's memory (0 if the call fails).
inline long sundials_counter(void* memory, int (*get)(void*, long*)) {
  long value = 0;
  get(memory, &value);
  return value;
}

/// The statistics of Ida or Cvode: `base` (the totals before the last reset, when SUNDIALS'
/// counters restarted) plus SUNDIALS' counters, and the integrator's own evaluation counts.
inline IntegratorStatistics collect_statistics(void* memory, const SundialsCounters& c,
                                               const IntegratorStatistics& base, long long residual_evaluations,
                                               long long jacobian_evaluations) {
  IntegratorStatistics s = base;
  s.steps += sundials_counter(memory, c.steps);
  s.failed_steps += sundials_counter(memory, c.error_test_failures) + sundials_counter(memory, c.convergence_failures);
  s.factorizations += sundials_counter(memory, c.setups);
  s.newton_iterations += sundials_counter(memory, c.newton_iterations);
  s.residual_evaluations = residual_evaluations;
  s.jacobian_evaluations = jacobian_evaluations;
  sunrealtype h = 0.0;
  if (c.last_step(memory, &h) == 0) s.last_step = h;  // IDA_SUCCESS == CV_SUCCESS == 0
  return s;
}

/// A serial N_Vector holding a copy of `values` (e.g. the absolute tolerances).
inline SunVectorPtr vector_copy(const Eigen::VectorXd& values, SUNContext context, const char* solver) {
  SunVectorPtr v(sundials_check_pointer(N_VNew_Serial(values.size(), context), solver, "N_VNew_Serial"));
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(v.get()), values.size()) = values;
  return v;
}

/// The start of Ida and Cvode: checks the size and the state, evaluates the system once with
/// Jacobians at (t0, q0, q_dot0, q_ddot = 0) (its pattern is known only after an evaluation)
/// and returns that pattern, checked to be shared by M, dF/dq and dF/dq_dot.
/// \throws ArgumentError for a bad size, state or pattern
template <SecondOrderSystem S>
FixedPattern first_evaluation(S& system, const std::string& who, double t0, const Eigen::VectorXd& q0,
                              const Eigen::VectorXd& q_dot0) {
  const Eigen::Index n = static_cast<Eigen::Index>(system.size());
  require_argument(n > 0, who + ": system.size()", n, "> 0");
  check_state(who, n, q0, q_dot0, t0);
  system.evaluate(t0, q0, q_dot0, Eigen::VectorXd::Zero(n), true);
  FixedPattern pattern = FixedPattern::of(system.mass());
  pattern.check(system, who);
  return pattern;
}

/// A SUNDIALS setter (IDASetMaxOrd, CVodeSetStopTime, ...) and its name, for the message
/// when it fails.
template <class Value>
struct SundialsSetter {
  int (*function)(void*, Value);
  const char* name;
};

/// The functions and flags of one SUNDIALS integrator that have the same role in IDA and in
/// CVODE; the derived class of SundialsShell declares its table as `static constexpr
/// SundialsCalls calls`.
struct SundialsCalls {
  const char* shell;                 ///< the class, for messages about its arguments: "Ida", "Cvode"
  char* (*flag_name)(long);          ///< IDAGetReturnFlagName, CVodeGetReturnFlagName
  void (*free_memory)(void**);       ///< IDAFree, CVodeFree
  SundialsSetter<sunrealtype> stop_time, initial_step, max_step, min_step;
  SundialsSetter<int> max_order, max_nonlinear_iterations, max_error_test_failures, max_convergence_failures;
  int (*current_step)(void*, sunrealtype*);
  int (*last_linear_flag)(void*, long*);
  int linear_setup_failed;  ///< IDA_LSETUP_FAIL, CV_LSETUP_FAIL
  int linear_solve_failed;  ///< IDA_LSOLVE_FAIL, CV_LSOLVE_FAIL
  int stop_time_returned;   ///< IDA_TSTOP_RETURN, CV_TSTOP_RETURN
  SundialsCounters counters;
};

/// The shell of Ida and Cvode (see the file comment): `Shell` is the derived class (Ida<S>,
/// Cvode<S>), `Data` its callbacks' data (derived from IntegratorCallbackData<S>). The derived
/// class befriends the shell and provides, besides `name` and `calls`:
///
/// | member | what it does |
/// |---|---|
/// | `int solve_step(double t_stop, sunrealtype& t_return)` | one step of the solver in its one-step mode, never beyond t_stop; returns its flag |
/// | `Eigen::VectorXd initial_acceleration(double t, q, q_dot)` | q_ddot at a state the solver starts from (and what else it needs of it) |
/// | `bool read_derivative(double t_return)` | after a step: y_dot_ holds dy/dt at the new state (false: q_ddot() keeps its value) |
/// | `void restart(double t)` | the solver's re-initialisation at the state set (IDAReInit, CVodeReInit) |
///
/// Its constructor checks its own options after the shell's, then calls start() and, when it
/// has created and set up the memory, set_common_controls().
template <class Shell, SecondOrderSystem S, class Options, class Data>
class SundialsShell {
public:
  /// Takes one accepted step (the solver's one-step mode, never beyond t_stop), calls
  /// system.accept_step(t, q, q_dot) after it and returns the new time, s.
  /// \throws ArgumentError unless t_stop > time(); IntegrationError (time and step of the last
  ///   accepted state, the solver's flag name and the last evaluation failure) when the solver
  ///   gives up; any non-fetire exception of the system, unchanged. The state stays at the last
  ///   accepted step.
  double step(double t_stop) {
    constexpr const SundialsCalls& c = Shell::calls;
    require_argument(t_stop > t_, std::string(c.shell) + "::step: t_stop", t_stop,
                     "> time() = " + std::to_string(t_) + " s");
    void* mem = memory_.get();
    check(c.stop_time.function(mem, t_stop), c.stop_time.name);
    data_->clear();
    sunrealtype t_return = t_;
    const int flag = shell().solve_step(t_stop, t_return);
    update_statistics();
    fetire::detail::rethrow_callback_failure(*data_);
    if (flag < 0) {
      const bool linear_solver_failed = flag == c.linear_setup_failed || flag == c.linear_solve_failed;
      long linear_flag = 0;
      if (linear_solver_failed) c.last_linear_flag(mem, &linear_flag);
      sunrealtype h = 0.0;
      c.current_step(mem, &h);
      throw IntegrationError(Shell::name, t_, h,
                             step_failure_cause(flag_name(flag), linear_solver_failed, linear_flag, *data_));
    }
    if (flag != c.stop_time_returned && !(t_return > t_))
      throw IntegrationError(Shell::name, t_, statistics_.last_step, "no progress: t + h == t in floating point");
    t_ = (flag == c.stop_time_returned) ? t_stop : t_return;
    const double* y = N_VGetArrayPointer(y_.get());
    q_ = Eigen::Map<const Eigen::VectorXd>(y, n_);
    q_dot_ = Eigen::Map<const Eigen::VectorXd>(y + n_, n_);
    if (shell().read_derivative(t_return))
      q_ddot_ = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(y_dot_.get()) + n_, n_);
    system_.accept_step(t_, q_, q_dot_);
    return t_;
  }

  /// Restarts from (t, q, q_dot): new initial accelerations and the solver's re-initialisation;
  /// forgets the BDF history, keeps the statistics and the options (and KLU's analysis of the
  /// fixed pattern: the first step after it refactorizes N).
  void reset(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot) {
    check_state(std::string(Shell::calls.shell) + "::reset", n_, q, q_dot, t);
    base_ = statistics_;
    set_state(t, q, q_dot);
    shell().restart(t);
  }

  double time() const { return t_; }                        ///< s
  const Eigen::VectorXd& q() const { return q_; }           ///< coordinates after the last step
  const Eigen::VectorXd& q_dot() const { return q_dot_; }   ///< rates v (part of the solver's state y)
  const Eigen::VectorXd& q_ddot() const { return q_ddot_; } ///< accelerations: see the derived class
  /// Counters since construction (kept across reset): the solver's steps, failed attempts,
  /// factorizations of N and Newton iterations, and this integrator's system.evaluate calls
  /// (see the derived class).
  const IntegratorStatistics& statistics() const { return statistics_; }
  const Options& options() const { return options_; }
  /// The absolute tolerances given to IDASVtolerances / CVodeSVtolerances, 2n entries: for q
  /// (m, rad) then v.
  const Eigen::VectorXd& absolute_tolerances() const { return atol_; }

protected:
  /// Keeps the system and the options and checks the options both solvers take.
  /// \throws ArgumentError naming the first bad option
  SundialsShell(S& system, const Options& options) : system_(system), options_(options) {
    check_sundials_options(options_, Shell::calls.shell);
  }
  SundialsShell(const SundialsShell&) = delete;
  SundialsShell& operator=(const SundialsShell&) = delete;
  SundialsShell(SundialsShell&&) noexcept = default;  ///< the callbacks' data stays where it is (on the heap)
  ~SundialsShell() { release(); }

  /// The start both solvers share: evaluates the system at (t0, q0, q_dot0) for its pattern,
  /// creates the callbacks' data Data(system, pattern, data_arguments...), the absolute
  /// tolerances, the context, y_ and y_dot_ (2n each), the initial state (set_state) and the
  /// EliminationSolver of `form` with its matrix N. The derived class then creates the memory.
  /// \throws ArgumentError for a bad size, state or pattern; NumericalError when SUNDIALS
  ///   cannot create an object or the initial accelerations cannot be computed
  template <class... DataArguments>
  void start(NewtonForm form, double t0, const Eigen::VectorXd& q0, const Eigen::VectorXd& q_dot0,
             DataArguments&&... data_arguments) {
    const char* solver = Shell::name;
    const auto pattern = first_evaluation(system_, Shell::calls.shell, t0, q0, q_dot0);
    n_ = pattern.n;
    data_ = std::make_unique<Data>(system_, pattern, std::forward<DataArguments>(data_arguments)...);
    data_->jacobian_evaluations = 1;
    atol_ = absolute_tolerance_vector(system_, options_);
    SUNContext context = nullptr;
    check(SUNContext_Create(nullptr, &context), "SUNContext_Create");
    context_.reset(context);
    const sunindextype size = static_cast<sunindextype>(2 * n_);
    y_.reset(sundials_check_pointer(N_VNew_Serial(size, context), solver, "N_VNew_Serial"));
    y_dot_.reset(sundials_check_pointer(N_VNew_Serial(size, context), solver, "N_VNew_Serial"));
    atol_vector_ = vector_copy(atol_, context, solver);
    set_state(t0, q0, q_dot0);

    // The linear solver owns the n x n matrix N that the solver's matrix callback fills.
    linear_solver_.reset(EliminationSolver::create(form, data_->pattern, context, solver));
    data_->newton = &EliminationSolver::of(linear_solver_.get());
  }

  /// The controls of SundialsOptions that both solvers set alike: the maximum order, the
  /// first, largest and smallest step, the Newton iterations and the failures allowed.
  void set_common_controls() {
    constexpr const SundialsCalls& c = Shell::calls;
    void* mem = memory_.get();
    check(c.max_order.function(mem, options_.max_order), c.max_order.name);
    if (options_.initial_step > 0.0) check(c.initial_step.function(mem, options_.initial_step), c.initial_step.name);
    if (options_.max_step > 0.0) check(c.max_step.function(mem, options_.max_step), c.max_step.name);
    check(c.min_step.function(mem, options_.min_step), c.min_step.name);
    if (options_.max_nonlinear_iterations > 0)
      check(c.max_nonlinear_iterations.function(mem, options_.max_nonlinear_iterations),
            c.max_nonlinear_iterations.name);
    if (options_.max_failures > 0) {
      check(c.max_error_test_failures.function(mem, options_.max_failures), c.max_error_test_failures.name);
      check(c.max_convergence_failures.function(mem, options_.max_failures), c.max_convergence_failures.name);
    }
  }

  /// Throws NumericalError naming the call and the solver's flag when a SUNDIALS call failed.
  static void check(int flag, const char* call) {
    if (flag < 0) throw NumericalError(std::string(Shell::name) + ": " + call + " failed with " + flag_name(flag));
  }
  static std::string flag_name(long flag) { return take_flag_name(Shell::calls.flag_name(flag), Shell::name, flag); }

  /// One counter of the solver's memory (0 if the call fails).
  long counter(int (*get)(void*, long*)) const { return sundials_counter(memory_.get(), get); }

  struct MemoryFree {
    void operator()(void* m) const { Shell::calls.free_memory(&m); }
  };

  S& system_;
  Options options_;
  Eigen::Index n_ = 0;
  std::unique_ptr<Data> data_;
  Eigen::VectorXd atol_;
  SunContextPtr context_;
  SunVectorPtr y_;      ///< y = (q, v)
  SunVectorPtr y_dot_;  ///< dy/dt: IDA's y_dot (handed to IDASolve), CVODE's of its interpolant (CVodeGetDky)
  SunVectorPtr atol_vector_;
  SunLinearSolverPtr linear_solver_;
  SunNonlinearSolverPtr nonlinear_solver_;  ///< IDA's ForcedSetupNewton; CVODE keeps its own Newton solver
  std::unique_ptr<void, MemoryFree> memory_;
  double t_ = 0.0;
  Eigen::VectorXd q_, q_dot_, q_ddot_;
  IntegratorStatistics statistics_, base_;

private:
  Shell& shell() { return static_cast<Shell&>(*this); }

  /// Sets the state (t, q, q_dot) with the derived class's initial accelerations, into y_ too.
  void set_state(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& q_dot) {
    Eigen::VectorXd a = shell().initial_acceleration(t, q, q_dot);
    t_ = t;
    q_ = q;
    q_dot_ = q_dot;
    q_ddot_ = std::move(a);
    double* y = N_VGetArrayPointer(y_.get());
    Eigen::Map<Eigen::VectorXd>(y, n_) = q;
    Eigen::Map<Eigen::VectorXd>(y + n_, n_) = q_dot;
  }

  void update_statistics() {
    statistics_ = collect_statistics(memory_.get(), Shell::calls.counters, base_, data_->residual_evaluations,
                                     data_->jacobian_evaluations);
  }

  void release() {  // the solver's memory first, the context last
    memory_.reset();
    nonlinear_solver_.reset();
    linear_solver_.reset();  // with N and its KLU
    atol_vector_.reset();
    y_dot_.reset();
    y_.reset();
    context_.reset();
  }
};

} // namespace fetire::integrate::detail
