// Small RAII owners for the SUNDIALS objects dmoc uses (context, serial vectors, matrices, linear
// solvers, IDAS memory) and the translation of IDAS return codes into messages. Numerical trouble
// is reported as text by the caller's status, never thrown (docs/architecture.md §4).
#pragma once

#include <idas/idas.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>

#include <Eigen/Core>
#include <memory>
#include <string>
#include <type_traits>

#include "dae/trajectory.h"

namespace dae {

// One SUNContext (SUNDIALS 6 requires one per object family; cheap, one per integrator).
class SunContext {
 public:
  SunContext();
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
struct SunMatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct SunLinearSolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct IdaMemoryDeleter {
  void operator()(void* mem) const {
    if (mem) IDAFree(&mem);
  }
};

using NVectorPtr = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVectorDeleter>;
using SunMatrixPtr = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, SunMatrixDeleter>;
using SunLinearSolverPtr =
    std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SunLinearSolverDeleter>;
using IdaMemoryPtr = std::unique_ptr<void, IdaMemoryDeleter>;

// A serial N_Vector of length n, zero-initialised.
NVectorPtr MakeNVector(int n, SUNContext ctx);

// Views of a serial N_Vector's data as Eigen vectors (no copy).
inline Eigen::Map<Eigen::VectorXd> AsEigen(N_Vector v) {
  return Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(v), N_VGetLength(v));
}

// "IDA_CONV_FAIL" etc. for an IDAS return code (IDAGetReturnFlagName allocates; we copy).
std::string IdaFlagName(int flag);

// Collects the last error message IDAS reports through its error handler (instead of printing
// to stderr), so that a failed solve can say what IDAS said.
class IdaErrorLog {
 public:
  // Installs the handler on an IDAS memory block.
  void Attach(void* ida_mem);
  const std::string& last() const { return last_; }
  void Clear() { last_.clear(); }

 private:
  static void Handler(int error_code, const char* module, const char* function, char* msg,
                      void* user_data);
  std::string last_;
};

// Returns "" when flag >= 0, else "<call> failed: <IDA flag name>[: <IDAS's message>]".
std::string IdaCheck(int flag, const char* call, const IdaErrorLog* log = nullptr);

// The work counters of an IDAS memory (a forward one, or the backward one of an adjoint
// problem: IDAGetAdjIDABmem) since its last (re)initialisation.
IntegratorStats CollectStats(void* ida_mem);

}  // namespace dae
