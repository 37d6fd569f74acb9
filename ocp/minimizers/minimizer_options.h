// Options of the minimisers behind ocp::Minimize (lbfgs.h, sweep.h, newton_cg.h): the method,
// its stopping tests, its line search and its log; nothing about integration or continuation,
// which are ocp::Solve's (solver_options.h). Every tolerance is relative to the size of J
// (floor 1) and every norm is taken in the metric of the control space, so the same options
// serve coarse and fine control grids. SolverOptions extends this struct, so a SolverOptions is
// passed to a minimiser as it is and the minimiser sees only these fields.
#pragma once

#include <atomic>
#include <functional>
#include <limits>
#include <string>

#include "ocp/minimizers/iteration_record.h"

namespace ocp {

enum class Method {
  // Projected L-BFGS with a Wolfe line search, initial inverse Hessian gamma * G^-1 (lbfgs.h).
  kLbfgs,
  // Suh's forward-backward sweep: c <- P(c - omega G^-1 dJ/dc), Anderson-accelerated by
  // default (sweep.h).
  kSweep,
  // Truncated Newton, trust region: G^-1-preconditioned Steihaug CG on Hessian-vector
  // products (newton_cg.h).
  kNewtonCg,
  // The constrained minimisers of optim/ (optim/constrained_minimizer.h) for problems with hard
  // constraints (ocp/constrained_solve.h): IPOPT with a limited-memory Hessian, or the gradient
  // projection with an active set. ocp::Minimize does not run them.
  kIpopt,
  kGradientProjection,
};

const char* MethodName(Method method);  // "lbfgs" | "sweep" | "newton-cg" | "ipopt" | "gradient_projection"
bool ParseMethod(const std::string& name, Method* method);  // inverse of MethodName
bool IsConstrainedMethod(Method method);  // kIpopt or kGradientProjection

struct MinimizerOptions {
  Method method = Method::kLbfgs;

  // ---- Stopping (all methods) ---------------------------------------------------------------
  // Number of iterations (accepted steps); 0 only evaluates the initial point.
  int max_iterations = 200;
  // Upper limit on Objective::Evaluate calls (each is one forward and, with a gradient, one
  // backward solve), including line-search trials and Hessian-vector differences.
  int max_evaluations = 2000;
  // Converged when the relative stationarity norm
  //     ||G^-1 g_F||_G / max(1, |J|),   ||G^-1 g_F||_G = sqrt(g_F^T G^-1 g_F),
  // falls to this value. g = dJ/dc, G the Gram matrix of the control basis, so G^-1 g is the
  // L2 gradient of J with respect to u(t) and its G-norm does not grow with the number of
  // control intervals; g_F is g with the components at an active bound (gradient pointing out
  // of the box) set to zero, so the norm vanishes exactly at a KKT point.
  double gradient_tolerance = 1e-6;
  // Converged when an accepted step changes J by |dJ| <= cost_tolerance * max(1, |J|). Near a
  // minimiser dJ ~ |g|^2 / curvature, so a cost test much looser than gradient_tolerance^2
  // stops early; the default only catches a J that no longer changes beyond rounding.
  double cost_tolerance = 1e-14;
  // Constrained methods: the largest constraint violation accepted as feasible (absolute, in
  // the constraint's own unit); gradient_tolerance is then the optimality tolerance (IPOPT's
  // tol, the gradient projection's on the projected gradient).
  double constraint_tolerance = 1e-8;
  // Wall-clock limit of the whole solve, checked before every iteration.
  double time_limit_seconds = std::numeric_limits<double>::infinity();
  // A stop request from another thread (not owned; null: none), e.g. Ctrl-C in the Python
  // module: read before every evaluation and every iteration; once true, no further
  // evaluation starts and the solve ends as kInterrupted with the last accepted point. An
  // evaluation already running finishes first (one forward and backward solve at most).
  const std::atomic<bool>* cancel = nullptr;

  // ---- L-BFGS ---------------------------------------------------------------------------------
  // Number of (s, y) pairs kept. Each costs two vectors and two dot products per iteration,
  // nothing next to a simulation, while the terminal penalties' many large eigenvalues need many
  // pairs: 30 needs far fewer evaluations than 10 on MP-3b and CH-2 (docs/benchmarks.md §11).
  int lbfgs_memory = 30;
  // The Gauss-Newton model of the terminal penalties (objective.h, gauss_newton_preconditioner.h)
  // as L-BFGS's initial inverse Hessian instead of gamma G^-1 (the pairs cleared at each
  // rebuild) and as Newton-CG's CG preconditioner instead of G^-1: built at the start and
  // rebuilt every gauss_newton_interval iterations, at one forward and one backward solve per
  // terminal residual each time; 0: off. Objectives without a model (Objective::GaussNewton
  // false) ignore it. Worth it where many terminal residuals make the Hessian's large
  // eigenvalues (the chains), not on PD-2b / MP-3b, where the rows cost more backward solves
  // than the iterations they save (docs/design.md §5.5, docs/benchmarks.md §8).
  int gauss_newton_interval = 0;

  // ---- Line search (L-BFGS; Newton-CG at bounds and as fallback) --------------------------
  // Strong Wolfe conditions on phi(alpha) = J(c + alpha d):
  //   phi(alpha) <= phi(0) + c1 alpha phi'(0),  |phi'(alpha)| <= c2 |phi'(0)|,  0 < c1 < c2 < 1.
  double line_search_sufficient_decrease = 1e-4;  // c1
  double line_search_curvature = 0.9;             // c2
  // Trials per line search (each one Evaluate with gradient); also the trial steps of one
  // Newton-CG trust-region iteration.
  int line_search_max_evaluations = 20;
  // Relative noise of J: trial values within line_search_cost_noise * |J| of each other are
  // compared by their directional derivatives instead (approximate Wolfe conditions,
  // wolfe_line_search.h), and Newton-CG accepts a step that does not raise J beyond it. Keep
  // it above the relative accuracy of J (integration tolerances).
  double line_search_cost_noise = 1e-8;

  // ---- Sweep ----------------------------------------------------------------------------------
  // Relaxation omega of c <- P(c - omega G^-1 dJ/dc): the initial and largest value (the
  // adaptive relaxation below may start lower); halved whenever J would increase.
  double sweep_relaxation = 1.0;
  // Halvings of omega allowed within one iteration before giving up (kLineSearchFailure).
  int sweep_max_halvings = 30;
  // Anderson acceleration of the sweep (type II, Walker & Ni 2011; sweep.h): the next
  // control combines the last sweep_anderson_memory sweeps so that the linearised stationarity
  // residual is least in the L2 norm; a combination that does not lower J is replaced by the
  // plain relaxed sweep and the history restarts. 0: the plain sweep only.
  int sweep_anderson_memory = 8;
  // Choose omega from the problem instead of only halving it: the first trial changes no
  // coefficient by more than max(1, max_k |c_k|), the following omega is the inverse curvature
  // of J along that first sweep (capped at sweep_relaxation), and omega grows back by 1.5 (up to
  // sweep_relaxation) after each plain sweep accepted without halving; a rejected plain sweep
  // cuts omega to the minimiser of the quadratic model (by 1/2 to 1/100). false: omega starts
  // at sweep_relaxation and is only ever halved (the original sweep).
  bool sweep_adaptive_relaxation = true;

  // ---- Newton-CG ------------------------------------------------------------------------------
  // CG iterations (Hessian-vector products) per Newton step.
  int newton_cg_max_cg_iterations = 50;
  // Forcing term: CG stops when ||r||_G^-1 <= eta ||g||_G^-1 with
  // eta = min(newton_cg_max_forcing, ||g|| / ||g_0||) (superlinear local convergence).
  double newton_cg_max_forcing = 0.1;
  // When the objective offers no HessianVectorProduct: H d ~ (g(c + h d) - g(c)) / h with
  // h = newton_cg_difference_step * max(1, ||c||_inf) / ||d||_inf (one gradient per product),
  // or the central difference (g(c + h d) - g(c - h d)) / 2h (two gradients, O(h^2) error).
  double newton_cg_difference_step = 1e-5;
  bool newton_cg_central_differences = false;

  // ---- Logging --------------------------------------------------------------------------------
  // Print the iteration table (FormatIterationHeader / FormatIterationLine) as the solve runs.
  bool log_to_stdout = false;
  // Called after every iteration (iteration 0 included) with the record just appended.
  std::function<void(const IterationRecord&)> iteration_callback;

  // True when every option is in range; otherwise false with *error naming the option and value
  // ("MinimizerOptions.<name> = <value>: <requirement>").
  bool IsValid(std::string* error) const;

 protected:
  // IsValid with `owner` naming the struct in the message (SolverOptions reuses it).
  bool Validate(const char* owner, std::string* error) const;
};

}  // namespace ocp
