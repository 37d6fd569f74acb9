#include "dae/idas_util.h"

#include <cstdlib>
#include <stdexcept>

namespace dae {

SunContext::SunContext() {
  if (SUNContext_Create(nullptr, &ctx_) != 0 || ctx_ == nullptr)
    throw std::runtime_error("SUNContext_Create failed");
}

SunContext::~SunContext() {
  if (ctx_) SUNContext_Free(&ctx_);
}

NVectorPtr MakeNVector(int n, SUNContext ctx) {
  NVectorPtr v(N_VNew_Serial(n, ctx));
  if (!v) throw std::runtime_error("N_VNew_Serial failed");
  // IDAS's multi-vector operations (N_VLinearCombination etc.) as single loops instead of
  // chains of N_VLinearSum calls; IDAS clones its own vectors from these, so they inherit it.
  N_VEnableFusedOps_Serial(v.get(), SUNTRUE);
  N_VConst(0.0, v.get());
  return v;
}

std::string IdaFlagName(int flag) {
  char* name = IDAGetReturnFlagName(flag);
  std::string s = name ? name : "IDA flag " + std::to_string(flag);
  std::free(name);
  return s;
}

void IdaErrorLog::Attach(void* ida_mem) {
  IDASetErrHandlerFn(ida_mem, &IdaErrorLog::Handler, this);
}

void IdaErrorLog::Handler(int error_code, const char* module, const char* function, char* msg,
                          void* user_data) {
  auto* self = static_cast<IdaErrorLog*>(user_data);
  // Warnings (error_code > 0) are kept too: they explain a later failure.
  self->last_ = std::string(function ? function : "") + ": " + (msg ? msg : "");
}

IntegratorStats CollectStats(void* ida_mem) {
  IntegratorStats st;
  IDAGetNumSteps(ida_mem, &st.steps);
  IDAGetNumResEvals(ida_mem, &st.residual_evals);
  IDAGetNumJacEvals(ida_mem, &st.jacobian_evals);
  IDAGetNumLinSolvSetups(ida_mem, &st.factorizations);
  IDAGetNumNonlinSolvIters(ida_mem, &st.nonlinear_iters);
  IDAGetNumErrTestFails(ida_mem, &st.error_test_fails);
  IDAGetNumNonlinSolvConvFails(ida_mem, &st.nonlinear_conv_fails);
  return st;
}

std::string IdaCheck(int flag, const char* call, const IdaErrorLog* log) {
  if (flag >= 0) return "";
  std::string s = std::string(call) + " failed: " + IdaFlagName(flag);
  if (log && !log->last().empty()) s += " (" + log->last() + ")";
  return s;
}

}  // namespace dae
