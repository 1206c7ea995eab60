#pragma once
// Internal to integrators/: what the CVODE and ARKODE wrappers share. Includes SUNDIALS, so
// only their .cpp files include it; the public headers stay free of SUNDIALS types.
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <exception>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "integrators/integrator.h"

namespace ecpd::integrators::detail {

// SUNDIALS 6 objects all hang off a context; it must outlive them, so it is declared first
// in each owner and therefore destroyed last.
class SunContext {
 public:
  explicit SunContext(const std::string& method_name);
  ~SunContext();
  SunContext(const SunContext&) = delete;
  SunContext& operator=(const SunContext&) = delete;
  SUNContext get() const { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

struct NVectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
using NVectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVectorDeleter>;
NVectorPtr makeSerialVector(int n, SUNContext ctx, const std::string& method_name);

// Passed as user_data to the C callbacks. C code must not be unwound by a C++ exception, so a
// callback catches whatever the system throws, keeps it here and reports an unrecoverable
// failure (-1); the wrapper rethrows it once the solver has returned.
struct CallbackState {
  OdeSystem* system = nullptr;
  std::exception_ptr pending;
  std::string last_error;  // the solver's last error message, for the IntegrationFailure
};

int rhsCallback(double t, N_Vector y, N_Vector ydot, void* user_data);
int rootCallback(double t, N_Vector y, double* g, void* user_data);
// Keeps the message instead of SUNDIALS's default of printing it to stderr.
void errorHandler(int error_code, const char* module, const char* function, char* msg,
                  void* user_data);

// For set-up calls whose failure is a bug or an allocation failure, not the system's.
void check(int flag, const char* call, const std::string& method_name);

// The matrix, linear solver and Jacobian callback of an implicit method's Newton iteration
// (CVODE's BDF; ARKStep's implicit stages would take the same): SUNDIALS's dense matrix and LU
// with the system's dense Jacobian (or none: difference quotients); or, where the system has a Jacobian and declares the
// second-order structure (OdeSystem::secondOrderJacobian), a SUNMatrix holding a
// SecondOrderMatrix and a SUNLINEARSOLVER_DIRECT solver on it (SecondOrderNewtonSolver), so
// the method forms, keeps and rescales its matrices by their blocks. A Jacobian outside the
// structure, or another matrix given to that solver, fails unrecoverably with a
// std::logic_error that the wrapper rethrows (CallbackState::pending).
using JacobianFn = int (*)(sunrealtype, N_Vector, N_Vector, SUNMatrix, void*, N_Vector, N_Vector,
                           N_Vector);
struct NewtonLinearAlgebra {
  NewtonLinearAlgebra(N_Vector y, CallbackState* callbacks, const std::string& method_name);
  ~NewtonLinearAlgebra();
  NewtonLinearAlgebra(const NewtonLinearAlgebra&) = delete;
  NewtonLinearAlgebra& operator=(const NewtonLinearAlgebra&) = delete;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver solver = nullptr;
  JacobianFn jacobian = nullptr;  // null: the method's difference quotients
};

// The solver's calls the advance loop makes: CVODE's and ERKStep's have the same signatures.
struct SolverCalls {
  int (*set_stop_time)(void* mem, sunrealtype t_stop);
  int (*evolve)(void* mem, sunrealtype t_end, N_Vector y, sunrealtype* t_reached, int task);
  int normal_task;  // CV_NORMAL, ARK_NORMAL: to t_end, interpolated past it
  int (*root_info)(void* mem, int* roots);
  char* (*flag_name)(long flag);
  int root_return;  // CV_ROOT_RETURN, ARK_ROOT_RETURN: evolve stopped at a root
};

// What the CVODE and ARKODE wrappers have in common: the solver memory's context, state vector
// and callbacks, the restart, the advance loop with its root reports and failures, and the
// counters summed over re-initialisations. A wrapper supplies its solver's calls.
class SundialsIntegrator : public Integrator {
 protected:
  SundialsIntegrator(Method method, OdeSystem& system, const SolverCalls& calls);
  ~SundialsIntegrator() override;

  // Re-initialise at t0 from the state already in y(). A solver whose counters restart from
  // zero there calls keepCounters() first.
  virtual void reinit(double t0, Start start) = 0;
  virtual Statistics counters() const = 0;  // the solver's, since its last (Re)Init
  void keepCounters();

  // The set-up calls both solvers make alike, each through its own functions (the same
  // signatures, names that differ in the prefix: CVodeSetUserData, ERKStepSetUserData, …);
  // prefix names them in a failure. After the solver's Init: the callbacks as user data, the
  // tolerances, and the step limit per call of the solver.
  void setUp(const char* prefix, int (*set_user_data)(void*, void*),
             int (*ss_tolerances)(void*, sunrealtype, sunrealtype),
             int (*set_max_num_steps)(void*, long), const Tolerances& tol, long max_steps);
  // For a system with events: root finding on them (CVODE keeps it across CVodeReInit), without
  // the warning for an event function that is exactly 0 at a restart point (a contact that just
  // closed: expected, not worth a warning).
  void setUpEvents(const char* prefix,
                   int (*root_init)(void*, int,
                                    int (*)(sunrealtype, N_Vector, sunrealtype*, void*)),
                   int (*set_no_inactive_root_warn)(void*));

  // The solver memory the wrapper created (and frees in its own destructor).
  void setMem(void* mem) { mem_ = mem; }
  void* mem() const { return mem_; }
  N_Vector y() const { return y_.get(); }
  SUNContext context() const { return ctx_.get(); }
  CallbackState* callbacks() { return &callbacks_; }
  const std::string& name() const { return name_; }
  int eventCount() const { return n_events_; }

 private:
  // The solver's calls, on mem() and y().
  int setStopTime(double t) { return calls_.set_stop_time(mem_, t); }
  int evolve(double t_end, double* t_reached) {
    return calls_.evolve(mem_, t_end, y_.get(), t_reached, calls_.normal_task);
  }
  int rootInfo(int* roots) { return calls_.root_info(mem_, roots); }
  const char* flagName(int flag) const { return calls_.flag_name(flag); }
  bool isRootReturn(int flag) const { return flag == calls_.root_return; }

  void doReset(double t0, const std::vector<double>& y0, Start start) final;
  std::vector<double> doAdvance(double t, double t_end, double smooth_until,
                                std::vector<EventCrossing>* crossings) final;
  Statistics doStatistics() const final;
  [[noreturn]] void fail(const char* call, double t, int flag);

  std::string name_;
  SolverCalls calls_;
  int n_events_;
  SunContext ctx_;  // before everything made from it: destroyed last
  NVectorPtr y_;
  void* mem_ = nullptr;
  CallbackState callbacks_;
  std::vector<int> roots_found_;
  bool fresh_ = false;  // no step taken since the last (re)initialisation
  Statistics done_;     // counters of the solver runs before the last ReInit
};

}  // namespace ecpd::integrators::detail
