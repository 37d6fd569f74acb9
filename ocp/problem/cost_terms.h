// Cost terms of an optimal control problem (docs/design.md §3.1):
//
//     J = h(q(tf), v(tf)) + 1/2 * integral_t0^tf r(q, v, lambda, u) dt
//
// Every term is a weighted sum of squares of selected components of one variable against
// constant targets:
//
//     running:  r_term = sum_i w_i (x[k_i] - x_target_i)^2,   x one of q, v, lambda, u
//     terminal: h_term = 1/2 sum_i w_i (x[k_i](tf) - x_target_i)^2,   x one of q, v
//
// With g := r / 2 (the integrand of J) both kinds have the same gradient w_i (x - x_target),
// which is what the adjoint needs: g_q, g_v, g_lambda, g_u (docs/design.md §4.1, §4.4) and h_q,
// h_v (the terminal conditions, docs/design.md §4.2). Weights are >= 0, so J >= 0.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dae/descriptor_model.h"

namespace ocp {

enum class Variable { kCoordinate, kVelocity, kMultiplier, kControl };

const char* VariableName(Variable v);  // "coordinate" | "velocity" | "multiplier" | "control"

struct RunningTerm {
  std::string name;             // names the term in messages, e.g. "reaction forces of 'pin'"
  Variable variable = Variable::kControl;
  std::vector<int> indices;     // components of q, v, lambda or u
  Eigen::VectorXd weights;      // one per index, >= 0
  Eigen::VectorXd targets;      // one per index; empty means 0
};

struct TerminalTerm {
  std::string name;
  Variable variable = Variable::kCoordinate;  // kCoordinate or kVelocity only
  std::vector<int> indices;
  Eigen::VectorXd weights;
  Eigen::VectorXd targets;      // empty means 0
};

// A running term of any smooth function, g = f(q, v, lambda, u) (the integrand of J itself, no
// one-half), with its gradient for non-null outputs (sized by the callee): the functional of an
// integral constraint (constraint_terms.h), solved as the running cost of its own adjoint.
using RunningFunction = std::function<double(
    const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& lambda,
    const Eigen::VectorXd& u, Eigen::VectorXd* g_q, Eigen::VectorXd* g_v,
    Eigen::VectorXd* g_lambda, Eigen::VectorXd* g_u)>;

// ---- building terms by name (throw common::InputError naming the unknown joint/coordinate) ----

// r = sum_j w_j u_j^2 over all inputs (weights: size nu) ...
RunningTerm ControlSquares(const dae::DescriptorModel& model, const Eigen::VectorXd& weights);
// ... or with one weight for every input.
RunningTerm ControlSquares(const dae::DescriptorModel& model, double weight);
// r = w * sum lambda_i^2 over the multipliers of the joint `joint` (its constraint name);
// `components` selects some of them by suffix ("fx", "fy"; empty: all).
RunningTerm ReactionSquares(const dae::DescriptorModel& model, const std::string& joint,
                            double weight, const std::vector<std::string>& components = {});
// r = w * |lambda|^2 over every multiplier of the model.
RunningTerm AllReactionSquares(const dae::DescriptorModel& model, double weight);
// r = sum w_i (x_i - target_i)^2 over named coordinates ("rod.theta") or velocities ("rod.omega").
RunningTerm CoordinateTracking(const dae::DescriptorModel& model,
                               const std::vector<std::string>& coordinates,
                               const Eigen::VectorXd& weights, const Eigen::VectorXd& targets);
RunningTerm VelocityTracking(const dae::DescriptorModel& model,
                             const std::vector<std::string>& velocities,
                             const Eigen::VectorXd& weights, const Eigen::VectorXd& targets);
// h = 1/2 sum w_i (q_i(tf) - target_i)^2 over named coordinates; names empty: all coordinates.
TerminalTerm TerminalCoordinates(const dae::DescriptorModel& model,
                                 const std::vector<std::string>& coordinates,
                                 const Eigen::VectorXd& weights, const Eigen::VectorXd& targets);
// h = 1/2 sum w_i (v_i(tf) - target_i)^2 over named velocities; names empty: all velocities.
TerminalTerm TerminalVelocities(const dae::DescriptorModel& model,
                                const std::vector<std::string>& velocities,
                                const Eigen::VectorXd& weights, const Eigen::VectorXd& targets);

// Throws common::InputError (where = "cost term '<name>'") on out-of-range indices, size
// mismatches, negative or non-finite weights, non-finite targets.
void ValidateTerm(const RunningTerm& term, int nq, int nlambda, int nu);
void ValidateTerm(const TerminalTerm& term, int nq);

// All terms of a problem, evaluated together. g and h and their gradients as above.
class CostFunctional {
 public:
  CostFunctional(std::vector<RunningTerm> running, std::vector<TerminalTerm> terminal, int nq,
                 int nlambda, int nu);

  // g = r / 2, the integrand of J.
  double Running(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                 const Eigen::VectorXd& lambda, const Eigen::VectorXd& u) const;
  // Gradients of g (row vectors stored as columns); each output may be null.
  void RunningGradient(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                       const Eigen::VectorXd& lambda, const Eigen::VectorXd& u,
                       Eigen::VectorXd* g_q, Eigen::VectorXd* g_v, Eigen::VectorXd* g_lambda,
                       Eigen::VectorXd* g_u) const;
  // Time derivative of g_lambda along a trajectory with rates (q', v', lambda', u'): the
  // squares give W lambda'; general terms (AddGeneral) a central difference along the rates
  // with time step `step` (needed by the hidden adjoint constraints at projections).
  Eigen::VectorXd LambdaGradientRate(const Eigen::VectorXd& lambda_dot) const;
  Eigen::VectorXd LambdaGradientRate(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                     const Eigen::VectorXd& lambda, const Eigen::VectorXd& u,
                                     const Eigen::VectorXd& v_dot,
                                     const Eigen::VectorXd& lambda_dot,
                                     const Eigen::VectorXd& u_dot, double step = 1e-5) const;
  bool depends_on_lambda() const { return depends_on_lambda_; }
  // Adds a general running term g = f(q, v, lambda, u) (counted as depending on lambda). The
  // adjoint integrates its part of integral g_u phi_k dt by its Gauss rule (adjoint_solver.h).
  void AddGeneral(RunningFunction f);
  const std::vector<RunningFunction>& general_terms() const { return general_; }

  double Terminal(const Eigen::VectorXd& q, const Eigen::VectorXd& v) const;
  void TerminalGradient(const Eigen::VectorXd& q, const Eigen::VectorXd& v, Eigen::VectorXd* h_q,
                        Eigen::VectorXd* h_v) const;

  const std::vector<RunningTerm>& running_terms() const { return running_; }
  const std::vector<TerminalTerm>& terminal_terms() const { return terminal_; }

 private:
  std::vector<RunningTerm> running_;
  std::vector<TerminalTerm> terminal_;
  std::vector<RunningFunction> general_;
  int nq_, nlambda_, nu_;
  bool depends_on_lambda_ = false;
};

}  // namespace ocp
