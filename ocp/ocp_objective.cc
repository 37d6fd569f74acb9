#include "ocp/ocp_objective.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <thread>

#include "dae/input_error.h"
#include "ocp/augmented_system.h"

namespace ocp {

namespace {

const Problem& Validated(const Problem& p) {
  p.Validate();
  return p;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

// g = r / 2 as the forward quadrature, divided by a scale S ~ J. IDAS's quadrature error test
// uses the forward atol as an absolute tolerance and the integral restarts from 0 at every
// control node, so the error of J is about N atol S: with S = 1 an integral of size 1e3
// (PD-2b) forces first steps so small that the higher-index components no longer converge;
// with S fixed at the initial guess, J loses accuracy as it falls (SM-1c, J0 = 91 -> J* = 4.1:
// 1e-7 relative at rtol 1e-9 instead of 1e-8). S(c) is a smooth estimate of the running cost
// (RunningCostScale). A lambda-dependent cost is evaluated with the augmented-system
// multipliers lambda(q, v, u) (augmented_system.h), the ones the adjoint uses: IDAS's lambda
// after its first tiny steps is too rough for an error-controlled integral (index 3 fails to
// start at rtol 1e-8..1e-10 without this, README "Adjoint").
class OcpObjective::RunningIntegrand : public dae::QuadratureIntegrand {
 public:
  RunningIntegrand(const CostFunctional& cost, const dae::DescriptorModel& model)
      : cost_(cost), augmented_(model) {}
  int size() const override { return 1; }
  void Eval(double, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
            const Eigen::VectorXd& lambda, const Eigen::VectorXd& u,
            Eigen::VectorXd* out) const override {
    out->resize(1);
    if (use_augmented && cost_.depends_on_lambda()) {
      augmented_.Solve(q, v, u, &lambda_, nullptr);
      (*out)[0] = cost_.Running(q, v, lambda_, u) / scale;
    } else {
      (*out)[0] = cost_.Running(q, v, lambda, u) / scale;
    }
  }
  double scale = 0.0;  // 0: not yet set
  bool use_augmented = true;

 private:
  const CostFunctional& cost_;
  mutable AugmentedSystem augmented_;
  mutable Eigen::VectorXd lambda_;
};

OcpObjective::OcpObjective(const Problem& problem, const dae::IntegratorOptions& integrator,
                           const AdjointOptions& adjoint)
    : problem_(Validated(problem)), param_(problem_.MakeParameterization()),
      cost_(problem_.MakeCost()), adjoint_options_(adjoint) {
  integrand_ = std::make_unique<RunningIntegrand>(cost_, *problem_.model);
  scale_system_ = std::make_unique<AugmentedSystem>(*problem_.model);
  forward_ = std::make_unique<dae::ForwardIntegrator>(*problem_.model, integrator);
  adjoint_ = std::make_unique<AdjointSolver>(forward_.get(), cost_, param_, adjoint);
}

OcpObjective::~OcpObjective() = default;

int OcpObjective::num_parameters() const { return param_.num_parameters(); }

Eigen::VectorXd OcpObjective::lower_bounds() const {
  return param_.ExpandBounds(problem_.control.lower, -INFINITY);
}

Eigen::VectorXd OcpObjective::upper_bounds() const {
  return param_.ExpandBounds(problem_.control.upper, INFINITY);
}

void OcpObjective::SetDeadline(std::chrono::steady_clock::time_point deadline) {
  forward_->set_deadline(deadline);
  adjoint_->set_deadline(deadline);
  if (row_helper_) row_helper_->SetDeadline(deadline);
}

Eigen::VectorXd OcpObjective::ApplyInverseGram(const Eigen::VectorXd& b) const {
  return param_.ApplyInverseGram(b);
}

// (tf - t0) times the mean over the control coefficients c_k of g at the initial state with
// u = c_k: smooth in c, ~ the running cost, cheap (one augmented solve per coefficient). Floored
// at 1e-8 of its first value (J -> 0 on SM-1a, b: the integral then needs no relative accuracy).
double OcpObjective::RunningCostScale(const dae::ConsistentState& x0, const Eigen::VectorXd& c) {
  const int nu = param_.nu(), nb = param_.num_basis();
  double sum = 0.0;
  Eigen::VectorXd lambda = x0.lambda;
  for (int k = 0; k < nb; ++k) {
    const Eigen::VectorXd u = c.segment(k * nu, nu);
    if (cost_.depends_on_lambda()) scale_system_->Solve(x0.q, x0.v, u, &lambda, nullptr);
    sum += cost_.Running(x0.q, x0.v, lambda, u);
  }
  double s = (problem_.tf - problem_.t0) * sum / nb;
  // g = 0 at the initial state says nothing about g later (tracking terms, u = 0): then the
  // first scale, or 1.
  if (!(s > 0.0) || !std::isfinite(s)) s = first_scale_ > 0.0 ? first_scale_ : 1.0;
  if (first_scale_ == 0.0) first_scale_ = s;
  return std::max(s, 1e-8 * first_scale_);
}

bool OcpObjective::Evaluate(const Eigen::VectorXd& c, double* cost, Eigen::VectorXd* gradient,
                            std::string* error) {
  return Simulate(c, {}, nullptr, cost, gradient, nullptr, error);
}

bool OcpObjective::Simulate(const Eigen::VectorXd& c, const std::vector<double>& times,
                            dae::Trajectory* trajectory, double* cost, Eigen::VectorXd* gradient,
                            AdjointTrajectory* adjoint, std::string* error) {
  if (c.size() != num_parameters())
    throw dae::InputError("control coefficients", "expected " +
                                                      std::to_string(num_parameters()) +
                                                      " values, got " + std::to_string(c.size()));
  const auto start = std::chrono::steady_clock::now();
  control_ = std::make_unique<ParameterizedControl>(param_, c);
  dae::Trajectory local;
  dae::Trajectory* traj = trajectory ? trajectory : &local;
  ++counters_.forward_solves;
  dae::IntegrationResult fr;
  try {
    const dae::ConsistentState x0 = forward_->MakeConsistent(
        problem_.t0, problem_.InitialPositions(), problem_.InitialVelocities(), *control_,
        problem_.held_q, problem_.held_v, problem_.max_initial_correction);
    integrand_->scale = RunningCostScale(x0, c);
    fr = forward_->Solve(x0, problem_.tf, *control_, times, integrand_.get(), traj,
                         gradient != nullptr);
  } catch (const dae::InputError& e) {
    // The initial state is the problem's, so this is an input error, but Evaluate must not
    // throw for numerical trouble: report it.
    if (error) *error = e.what();
    return false;
  }
  forward_stats_.Add(traj->stats);
  forward_seconds_ += Seconds(start);
  if (fr.status != dae::IntegrationStatus::kSuccess) {
    if (error) *error = fr.message;
    return false;
  }
  const int last = forward_->num_segments() - 1;
  const dae::ConsistentState& xf = forward_->segment_end_state(last);
  terminal_cost_ = cost_.Terminal(xf.q, xf.v);
  running_cost_ = traj->quadratures.empty() ? 0.0 : integrand_->scale * traj->quadratures[0];
  *cost = terminal_cost_ + running_cost_;
  if (!std::isfinite(*cost)) {
    if (error) *error = "the cost is not finite";
    return false;
  }
  if (!gradient) return true;

  const auto bstart = std::chrono::steady_clock::now();
  ++counters_.backward_solves;
  last_adjoint_ = adjoint_->Solve(*control_, gradient, adjoint ? times : std::vector<double>(),
                                  adjoint);
  backward_stats_.Add(last_adjoint_.stats);
  backward_seconds_ += Seconds(bstart);
  if (!last_adjoint_.ok) {
    if (error) *error = last_adjoint_.message;
    return false;
  }
  if (!gradient->allFinite()) {
    if (error) *error = "the gradient is not finite";
    return false;
  }
  return true;
}

bool OcpObjective::GaussNewton(const Eigen::VectorXd& c, GaussNewtonModel* model,
                               std::string* error) {
  if (error) error->clear();
  const int nu = param_.nu(), n = num_parameters();
  // B: the control terms' weights per input; every input needs one (else B is singular).
  Eigen::VectorXd input_weight = Eigen::VectorXd::Zero(nu);
  for (const RunningTerm& t : cost_.running_terms()) {
    if (t.variable != Variable::kControl) continue;
    for (size_t i = 0; i < t.indices.size(); ++i) input_weight[t.indices[i]] += t.weights[i];
  }
  if (!(input_weight.minCoeff() > 0.0)) return false;
  std::vector<TerminalResidual> residuals;
  for (const TerminalTerm& t : cost_.terminal_terms())
    for (size_t i = 0; i < t.indices.size(); ++i)
      if (t.weights[i] > 0.0) residuals.push_back({t.variable, t.indices[i], std::sqrt(t.weights[i])});
  if (residuals.empty()) return false;
  model->control_weights.resize(n);
  for (int k = 0; k < param_.num_basis(); ++k)
    for (int j = 0; j < nu; ++j) model->control_weights[param_.index(k, j)] = input_weight[j];
  model->R.resize(static_cast<int>(residuals.size()), n);

  // With a thread budget the second half of the rows comes from a helper objective (its own
  // integrators, its own recording at c), on a borrowed thread when one is free, else here
  // after the first half. Always in two halves: an adjoint solve's rounding depends on the
  // solver's history (CH-4: rows 6e-7 apart on a fresh solver), so the result must not depend
  // on whether a thread was free (threads_test.cc). Without a budget, one recording as before.
  const int rows = static_cast<int>(residuals.size());
  if (!thread_budget_ || rows < 2) return SolveGaussNewtonRows(c, residuals, 0, rows, &model->R, error);
  if (!row_helper_) {
    row_helper_ = std::make_unique<OcpObjective>(problem_, forward_->options(), adjoint_options_);
    row_helper_->SetDeadline(forward_->deadline());
  }
  const int split = (rows + 1) / 2;
  bool ok = false, helper_ok = false;
  std::string helper_error;
  auto helper_half = [&] {
    try {  // an exception must not leave the helper thread
      helper_ok = row_helper_->SolveGaussNewtonRows(c, residuals, split, rows, &model->R,
                                                    &helper_error);
    } catch (const std::exception& e) {
      helper_error = std::string("Gauss-Newton model: ") + e.what();
    }
  };
  {
    ThreadBudget::Lease lease(thread_budget_);
    if (lease.held()) {
      std::thread helper(helper_half);
      ok = SolveGaussNewtonRows(c, residuals, 0, split, &model->R, error);
      helper.join();
    } else {
      ok = SolveGaussNewtonRows(c, residuals, 0, split, &model->R, error);
      if (ok) helper_half();
    }
  }
  // The helper's work is this objective's.
  counters_.forward_solves += row_helper_->counters_.forward_solves;
  counters_.backward_solves += row_helper_->counters_.backward_solves;
  forward_stats_.Add(row_helper_->forward_stats_);
  backward_stats_.Add(row_helper_->backward_stats_);
  forward_seconds_ += row_helper_->forward_seconds_;
  backward_seconds_ += row_helper_->backward_seconds_;
  row_helper_->counters_ = EvaluationCounters();
  row_helper_->forward_stats_ = dae::IntegratorStats();
  row_helper_->backward_stats_ = dae::IntegratorStats();
  row_helper_->forward_seconds_ = row_helper_->backward_seconds_ = 0.0;
  if (ok && !helper_ok && error) *error = helper_error;
  return ok && helper_ok;
}

bool OcpObjective::SolveGaussNewtonRows(const Eigen::VectorXd& c,
                                        const std::vector<TerminalResidual>& residuals,
                                        int begin, int end, Eigen::MatrixXd* R,
                                        std::string* error) {
  // A fresh forward recording at c without the running-cost quadrature (see the header).
  control_ = std::make_unique<ParameterizedControl>(param_, c);
  {
    const auto fstart = std::chrono::steady_clock::now();
    ++counters_.forward_solves;
    dae::Trajectory traj;
    dae::IntegrationResult fr;
    try {
      const dae::ConsistentState x0 = forward_->MakeConsistent(
          problem_.t0, problem_.InitialPositions(), problem_.InitialVelocities(), *control_,
          problem_.held_q, problem_.held_v, problem_.max_initial_correction);
      fr = forward_->Solve(x0, problem_.tf, *control_, {}, nullptr, &traj, true);
    } catch (const dae::InputError& e) {
      if (error) *error = e.what();
      return false;
    }
    forward_stats_.Add(traj.stats);
    forward_seconds_ += Seconds(fstart);
    if (fr.status != dae::IntegrationStatus::kSuccess) {
      if (error) *error = "Gauss-Newton model: " + fr.message;
      return false;
    }
  }

  // The adjoint solver reads the cost through a reference to cost_: swap in h = x_k(tf) (as a
  // square with target x_k(tf) - 1, so that h_x = 1 at the recorded end state), restore after.
  const dae::DescriptorModel& dm = *problem_.model;
  const dae::ConsistentState& xf = forward_->segment_end_state(forward_->num_segments() - 1);
  const CostFunctional saved = cost_;
  struct Restore {
    CostFunctional& cost;
    const CostFunctional& saved;
    ~Restore() { cost = saved; }
  } restore{cost_, saved};
  const auto bstart = std::chrono::steady_clock::now();
  bool ok = true;
  for (int r = begin; r < end && ok; ++r) {
    const TerminalResidual& res = residuals[r];
    TerminalTerm unit;
    unit.name = "Gauss-Newton row " + std::to_string(r);
    unit.variable = res.variable;
    unit.indices = {res.index};
    unit.weights = Eigen::VectorXd::Ones(1);
    const double x = res.variable == Variable::kCoordinate ? xf.q[res.index] : xf.v[res.index];
    unit.targets = Eigen::VectorXd::Constant(1, x - 1.0);
    cost_ = CostFunctional({}, {unit}, dm.nq(), dm.nlambda(), dm.nu());
    Eigen::VectorXd row;
    ++counters_.backward_solves;
    const AdjointResult ar = adjoint_->Solve(*control_, &row);
    backward_stats_.Add(ar.stats);
    if (!ar.ok || !row.allFinite()) {
      if (error) *error = "Gauss-Newton model: " + (ar.ok ? std::string("row not finite") : ar.message);
      ok = false;
      break;
    }
    R->row(r) = res.sqrt_weight * row.transpose();
  }
  backward_seconds_ += Seconds(bstart);
  return ok;
}

}  // namespace ocp
