#include "ocp/objective/ocp_objective.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>

#include <Eigen/SVD>
#include <thread>

#include <idas/idas.h>

#include "common/format_number.h"
#include "common/input_error.h"
#include "dae/idas_util.h"

namespace ocp {

namespace {

// Singular values of the constraint Jacobian below this fraction of the largest count as zero
// (the tangent space's dimension); Phi_q of a valid model has full row rank, far above it.
constexpr double kTangentRankRatio = 1e-10;

const Problem& Validated(const Problem& p) {
  p.Validate();
  return p;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Puts a CostFunctional back on scope exit. The adjoint solver reads the cost through a
// reference to cost_, so a backward solve of another functional swaps it in for that solve.
class ScopedCostRestore {
 public:
  explicit ScopedCostRestore(CostFunctional* cost) : cost_(cost), saved_(*cost) {}
  ~ScopedCostRestore() { *cost_ = saved_; }
  ScopedCostRestore(const ScopedCostRestore&) = delete;
  ScopedCostRestore& operator=(const ScopedCostRestore&) = delete;

 private:
  CostFunctional* cost_;
  const CostFunctional saved_;
};

// Sets the adjoint solver's sensitivities for a scope, then puts the objective's back.
class ScopedSensitivities {
 public:
  ScopedSensitivities(AdjointSolver* adjoint, const Problem* problem,
                      const std::vector<ProblemTangent>* tangents, bool time_scaling,
                      const std::vector<ProblemTangent>* restore, bool restore_time_scaling)
      : adjoint_(adjoint), problem_(problem), restore_(restore),
        restore_time_scaling_(restore_time_scaling) {
    adjoint_->set_sensitivities(problem, tangents, time_scaling);
  }
  ~ScopedSensitivities() { adjoint_->set_sensitivities(problem_, restore_, restore_time_scaling_); }
  ScopedSensitivities(const ScopedSensitivities&) = delete;
  ScopedSensitivities& operator=(const ScopedSensitivities&) = delete;

 private:
  AdjointSolver* adjoint_;
  const Problem* problem_;
  const std::vector<ProblemTangent>* restore_;
  bool restore_time_scaling_;
};

}  // namespace

OcpObjective::OcpObjective(const Problem& problem, const dae::IntegratorOptions& integrator,
                           const AdjointOptions& adjoint)
    : problem_(Validated(problem)), param_(problem_.MakeParameterization()),
      cost_(problem_.MakeCost()), adjoint_options_(adjoint) {
  forward_ = std::make_unique<dae::ForwardIntegrator>(*problem_.model, integrator);
  evaluator_ = std::make_unique<CostEvaluator>(problem_, cost_, forward_.get());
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

bool OcpObjective::Evaluate(const Eigen::VectorXd& c, double* cost, Eigen::VectorXd* gradient,
                            std::string* error) {
  return Simulate(c, {}, nullptr, cost, gradient, nullptr, error);
}

bool OcpObjective::Simulate(const Eigen::VectorXd& c, const std::vector<double>& times,
                            dae::Trajectory* trajectory, double* cost, Eigen::VectorXd* gradient,
                            AdjointTrajectory* adjoint, std::string* error) {
  if (c.size() != num_parameters())
    throw common::InputError("control coefficients", "expected " +
                                                      std::to_string(num_parameters()) +
                                                      " values, got " + std::to_string(c.size()));
  const auto start = std::chrono::steady_clock::now();
  control_ = std::make_unique<ParameterizedControl>(param_, c);
  dae::Trajectory local;
  dae::Trajectory* traj = trajectory ? trajectory : &local;
  ++counters_.forward_solves;
  const CostEvaluation e = evaluator_->Evaluate(*control_, times, traj, gradient != nullptr);
  if (!e.integrated) {
    if (error) *error = e.message;
    return false;
  }
  forward_stats_.Add(traj->stats);
  forward_seconds_ += Seconds(start);
  if (e.evaluated) {
    terminal_cost_ = e.terminal_cost;
    running_cost_ = e.running_cost;
    final_time_cost_ = e.final_time_cost;
    initial_ = e.initial;
    *cost = e.cost;
  }
  if (!e.ok) {
    if (error) *error = e.message;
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
  // on whether a thread was free (threads_test.cc). Without a budget, one recording for all.
  const int rows = static_cast<int>(residuals.size());
  GaussNewtonRows first, second;
  if (!thread_budget_ || rows < 2) {
    if (!SolveGaussNewtonRows(c, residuals, -1, &first, error)) return false;
    model->R.setZero();
    first.AddTo(&model->R);
    return true;
  }
  if (!row_helper_) {
    row_helper_ = std::make_unique<OcpObjective>(problem_, forward_->options(), adjoint_options_);
    row_helper_->SetDeadline(forward_->deadline());
  }
  bool ok = false, helper_ok = false;
  std::string helper_error;
  auto helper_half = [&] {
    try {  // an exception must not leave the helper thread
      helper_ok = row_helper_->SolveGaussNewtonRows(c, residuals, 1, &second, &helper_error);
    } catch (const std::exception& e) {
      helper_error = std::string("Gauss-Newton model: ") + e.what();
    }
  };
  {
    ThreadBudget::Lease lease(thread_budget_);
    if (lease.held()) {
      std::thread helper(helper_half);
      ok = SolveGaussNewtonRows(c, residuals, 0, &first, error);
      helper.join();
    } else {
      ok = SolveGaussNewtonRows(c, residuals, 0, &first, error);
      if (ok) helper_half();
    }
  }
  TakeWorkOf(row_helper_.get());
  if (ok && !helper_ok && error) *error = helper_error;
  if (!ok || !helper_ok) return false;
  // Both halves were recorded at the same c: the same end state, the same functionals.
  model->R.setZero();
  first.AddTo(&model->R);
  second.AddTo(&model->R);
  return true;
}

// The helper's counters, statistics and times become this objective's (and its own start over).
void OcpObjective::TakeWorkOf(OcpObjective* helper) {
  counters_.forward_solves += helper->counters_.forward_solves;
  counters_.backward_solves += helper->counters_.backward_solves;
  forward_stats_.Add(helper->forward_stats_);
  backward_stats_.Add(helper->backward_stats_);
  forward_seconds_ += helper->forward_seconds_;
  backward_seconds_ += helper->backward_seconds_;
  helper->counters_ = EvaluationCounters();
  helper->forward_stats_ = helper->backward_stats_ = dae::IntegratorStats();
  helper->forward_seconds_ = helper->backward_seconds_ = 0.0;
}

void OcpObjective::GaussNewtonRows::AddTo(Eigen::MatrixXd* R) const {
  const int count = static_cast<int>(S.rows());
  if (count == 0) return;
  if (reduced) {
    *R += M.middleCols(begin, count) * S;
  } else {  // M diagonal: row k is residual k's
    R->middleRows(begin, count) += M.diagonal().segment(begin, count).asDiagonal() * S;
  }
}

// The functionals behind the rows, at the recorded end state xf. R = E X, X = d(q, v)(tf)/dc,
// E the weighted selection of the residuals. X's columns lie in the tangent space of the
// constraint manifold, {Phi_q dq = 0, (Phi_q v)_q dq + Phi_q dv = 0}, of dimension 2 (nq - m)
// (the degrees of freedom; integration error aside): with an orthonormal basis T of it,
// X = T T^T X and R = (E T) (T^T X), so d backward solves (one per column of T) give R where the
// residuals outnumber the degrees of freedom (MP-3b: 12 residuals, d = 4). Otherwise (chains:
// one angle and one rate per link, d = the residuals) one unit functional per residual.
OcpObjective::RowFunctionals OcpObjective::GaussNewtonFunctionals(
    const dae::ConsistentState& xf, const std::vector<TerminalResidual>& residuals) const {
  const dae::DescriptorModel& dm = *problem_.model;
  const int nq = dm.nq(), m = dm.nlambda(), nres = static_cast<int>(residuals.size());
  RowFunctionals f;
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(nres, 2 * nq);
  for (int r = 0; r < nres; ++r)
    E(r, residuals[r].index + (residuals[r].variable == Variable::kCoordinate ? 0 : nq)) =
        residuals[r].sqrt_weight;
  const int dof = 2 * (nq - m);
  if (m > 0 && dof < nres) {
    dae::ModelData data = dm.CreateData();
    const Eigen::VectorXd u = Eigen::VectorXd::Zero(dm.nu());  // the constraints ignore u
    dm.CalcDerivatives(xf.q, xf.v, xf.lambda, u, &data);
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2 * m, 2 * nq);
    C.block(0, 0, m, nq) = Eigen::MatrixXd(data.phi_q);
    C.block(m, 0, m, nq) = Eigen::MatrixXd(data.phi_q_v_q);
    C.block(m, nq, m, nq) = Eigen::MatrixXd(data.phi_q);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(C, Eigen::ComputeFullV);
    const Eigen::VectorXd& sv = svd.singularValues();
    int rank = 0;
    while (rank < sv.size() && sv[rank] > kTangentRankRatio * sv[0]) ++rank;
    if (2 * nq - rank == dof) {  // full row rank, as Validate checked at t0
      f.W = svd.matrixV().rightCols(dof);
      f.M = E * f.W;
      f.reduced = true;
      return f;
    }
  }
  f.M = Eigen::MatrixXd::Identity(nres, nres);
  for (int r = 0; r < nres; ++r) f.M(r, r) = residuals[r].sqrt_weight;
  return f;
}

// A fresh forward recording at c without the running-cost quadrature (see the header).
bool OcpObjective::RecordWithoutCost(const Eigen::VectorXd& c, const char* what,
                                     std::string* error) {
  control_ = std::make_unique<ParameterizedControl>(param_, c);
  const auto fstart = std::chrono::steady_clock::now();
  ++counters_.forward_solves;
  dae::Trajectory traj;
  dae::IntegrationResult fr;
  try {
    const dae::ConsistentState x0 = forward_->MakeConsistent(
        problem_.t0, problem_.InitialPositions(), problem_.InitialVelocities(), *control_,
        problem_.held_q, problem_.held_v, problem_.max_initial_correction);
    fr = forward_->Solve(x0, problem_.tf, *control_, {}, nullptr, &traj, true);
  } catch (const common::InputError& e) {
    if (error) *error = e.what();
    return false;
  }
  forward_stats_.Add(traj.stats);
  forward_seconds_ += Seconds(fstart);
  if (fr.status != dae::IntegrationStatus::kSuccess) {
    if (error) *error = std::string(what) + ": " + fr.message;
    return false;
  }
  return true;
}

// The terminal functional of row k, at the recorded end state xf. Unit functional h = x_k(tf):
// a square with target x_k(tf) - 1, so that h_x = 1 at xf; a tangent direction w: squares over
// all of q and v with targets x(tf) - w, so that h_x = w.
std::vector<TerminalTerm> OcpObjective::RowFunctional(
    const RowFunctionals& f, const std::vector<TerminalResidual>& residuals,
    const dae::ConsistentState& xf, int k) const {
  const int nq = problem_.model->nq();
  if (f.reduced) {
    std::vector<int> all(nq);
    for (int i = 0; i < nq; ++i) all[i] = i;
    TerminalTerm on_q, on_v;
    on_q.name = on_v.name = "Gauss-Newton direction " + std::to_string(k);
    on_q.variable = Variable::kCoordinate;
    on_v.variable = Variable::kVelocity;
    on_q.indices = on_v.indices = all;
    on_q.weights = on_v.weights = Eigen::VectorXd::Ones(nq);
    on_q.targets = xf.q - f.W.col(k).head(nq);
    on_v.targets = xf.v - f.W.col(k).tail(nq);
    return {on_q, on_v};
  }
  const TerminalResidual& res = residuals[k];
  TerminalTerm unit;
  unit.name = "Gauss-Newton row " + std::to_string(k);
  unit.variable = res.variable;
  unit.indices = {res.index};
  unit.weights = Eigen::VectorXd::Ones(1);
  const double x = res.variable == Variable::kCoordinate ? xf.q[res.index] : xf.v[res.index];
  unit.targets = Eigen::VectorXd::Constant(1, x - 1.0);
  return {unit};
}

bool OcpObjective::SolveGaussNewtonRows(const Eigen::VectorXd& c,
                                        const std::vector<TerminalResidual>& residuals, int half,
                                        GaussNewtonRows* out, std::string* error) {
  if (!RecordWithoutCost(c, "Gauss-Newton model", error)) return false;
  const dae::DescriptorModel& dm = *problem_.model;
  const dae::ConsistentState& xf = forward_->segment_end_state(forward_->num_segments() - 1);
  const RowFunctionals f = GaussNewtonFunctionals(xf, residuals);
  const int count = static_cast<int>(f.M.cols()), split = (count + 1) / 2;
  const int begin = half == 1 ? split : 0, end = half == 0 ? split : count;
  out->M = f.M;
  out->reduced = f.reduced;
  out->begin = begin;
  out->S.resize(end - begin, num_parameters());

  // The adjoint solver reads the cost through a reference to cost_: swap in the functional,
  // restore after.
  const ScopedCostRestore restore(&cost_);
  const auto bstart = std::chrono::steady_clock::now();
  bool ok = true;
  for (int k = begin; k < end && ok; ++k) {
    cost_ = CostFunctional({}, RowFunctional(f, residuals, xf, k), dm.nq(), dm.nlambda(), dm.nu());
    Eigen::VectorXd row;
    ++counters_.backward_solves;
    const AdjointResult ar = adjoint_->Solve(*control_, &row);
    backward_stats_.Add(ar.stats);
    if (!ar.ok || !row.allFinite()) {
      if (error) *error = "Gauss-Newton model: " + (ar.ok ? std::string("row not finite") : ar.message);
      ok = false;
      break;
    }
    out->S.row(k - begin) = row.transpose();
  }
  backward_seconds_ += Seconds(bstart);
  return ok;
}

bool OcpObjective::TerminalFunctionalGradients(
    const Eigen::VectorXd& c,
    const std::function<Eigen::MatrixXd(const dae::ConsistentState&)>& gradients,
    Eigen::VectorXd* cost_gradient, Eigen::MatrixXd* jacobian, std::string* error) {
  if (!RecordWithoutCost(c, "constraint gradients", error)) return false;
  const dae::DescriptorModel& dm = *problem_.model;
  const int nq = dm.nq();
  const dae::ConsistentState& xf = forward_->segment_end_state(forward_->num_segments() - 1);
  const auto bstart = std::chrono::steady_clock::now();
  functional_adjoints_.clear();
  auto backward = [&](const char* what, Eigen::VectorXd* g, AdjointResult* ar) {
    ++counters_.backward_solves;
    *ar = adjoint_->Solve(*control_, g);
    backward_stats_.Add(ar->stats);
    if (ar->ok && g->allFinite()) return true;
    if (error)
      *error = std::string(what) + ": " + (ar->ok ? std::string("not finite") : ar->message);
    return false;
  };
  bool ok = !cost_gradient || backward("cost gradient", cost_gradient, &last_adjoint_);
  const Eigen::MatrixXd w = gradients(xf);
  jacobian->resize(w.rows(), num_parameters());
  if (ok && w.rows() > 0) {
    // The adjoint solver reads the cost through a reference to cost_: swap in each functional
    // (squares over all of q and v with targets x(tf) - w, so that h_x = w at xf, as
    // RowFunctional), restore after; the same for the sensitivities (set_sensitivities).
    const ScopedCostRestore restore(&cost_);
    const ScopedSensitivities functional_sensitivities(
        adjoint_.get(), &problem_, tangents_ ? &functional_tangents_ : nullptr, time_scaling_,
        tangents_, time_scaling_);
    std::vector<int> all(nq);
    for (int i = 0; i < nq; ++i) all[i] = i;
    for (int k = 0; k < w.rows() && ok; ++k) {
      TerminalTerm on_q, on_v;
      on_q.name = on_v.name = "constraint functional " + std::to_string(k);
      on_q.variable = Variable::kCoordinate;
      on_v.variable = Variable::kVelocity;
      on_q.indices = on_v.indices = all;
      on_q.weights = on_v.weights = Eigen::VectorXd::Ones(nq);
      on_q.targets = xf.q - w.row(k).head(nq).transpose();
      on_v.targets = xf.v - w.row(k).tail(nq).transpose();
      cost_ = CostFunctional({}, {on_q, on_v}, nq, dm.nlambda(), dm.nu());
      Eigen::VectorXd row;
      functional_adjoints_.emplace_back();
      ok = backward("constraint gradient", &row, &functional_adjoints_.back());
      if (ok) jacobian->row(k) = row.transpose();
    }
  }
  backward_seconds_ += Seconds(bstart);
  return ok;
}

void OcpObjective::set_sensitivities(const std::vector<ProblemTangent>* tangents,
                                     bool time_scaling) {
  tangents_ = tangents && !tangents->empty() ? tangents : nullptr;
  time_scaling_ = time_scaling;
  functional_tangents_.clear();
  if (tangents_)
    for (const ProblemTangent& t : *tangents_) functional_tangents_.push_back(WithoutCostTangent(t));
  adjoint_->set_sensitivities(&problem_, tangents_, time_scaling_);
}

bool OcpObjective::LagrangianAdjoint(
    const Eigen::VectorXd& c,
    const std::function<Eigen::MatrixXd(const dae::ConsistentState&)>& gradients,
    const Eigen::VectorXd& nu, const std::vector<double>& output_times,
    AdjointTrajectory* adjoint, std::string* error) {
  if (!RecordWithoutCost(c, "Lagrangian adjoint", error)) return false;
  const dae::DescriptorModel& dm = *problem_.model;
  const int nq = dm.nq();
  const dae::ConsistentState& xf = forward_->segment_end_state(forward_->num_segments() - 1);
  const Eigen::MatrixXd w = gradients(xf);
  if (w.rows() != nu.size()) {
    if (error) *error = "Lagrangian adjoint: " + std::to_string(nu.size()) + " multipliers for " +
                        std::to_string(w.rows()) + " functionals";
    return false;
  }
  const Eigen::VectorXd sum = w.transpose() * nu;
  // J's terms plus one square per entry of q and v with targets x(tf) - sum, whose gradient
  // at xf is sum (as in TerminalFunctionalGradients); no sensitivities are needed.
  std::vector<TerminalTerm> terminal = problem_.terminal_cost;
  TerminalTerm on_q, on_v;
  on_q.name = on_v.name = "Lagrangian terminal functionals";
  on_q.variable = Variable::kCoordinate;
  on_v.variable = Variable::kVelocity;
  for (int i = 0; i < nq; ++i) on_q.indices.push_back(i);
  on_v.indices = on_q.indices;
  on_q.weights = on_v.weights = Eigen::VectorXd::Ones(nq);
  on_q.targets = xf.q - sum.head(nq);
  on_v.targets = xf.v - sum.tail(nq);
  terminal.push_back(on_q);
  terminal.push_back(on_v);
  const ScopedCostRestore restore(&cost_);
  const ScopedSensitivities none(adjoint_.get(), &problem_, nullptr, false, tangents_,
                                 time_scaling_);
  cost_ = CostFunctional(problem_.running_cost, terminal, nq, dm.nlambda(), dm.nu());
  const auto bstart = std::chrono::steady_clock::now();
  ++counters_.backward_solves;
  Eigen::VectorXd gradient;
  const AdjointResult ar = adjoint_->Solve(*control_, &gradient, output_times, adjoint);
  backward_stats_.Add(ar.stats);
  backward_seconds_ += Seconds(bstart);
  if (!ar.ok && error) *error = "Lagrangian adjoint: " + ar.message;
  return ar.ok;
}

// IDAS's adjoint module interpolates the recorded forward solution by cubic Hermite
// interpolation between its stored steps (IDAAdjInit with IDA_HERMITE); the steps of a
// segment's checkpoint interval are stored during the forward solve and stay loaded while no
// backward solve needs another interval. IDAGetAdjY would read them, but its search starts from
// an index shared by all IDAS memories (a static in IDAS) and may read past this memory's data;
// so the stored points are read with IDAGetAdjDataPointHermite (from the first, at the
// segment's begin, up to the first at or after t) and interpolated here by the same formula.
// False when the loaded interval does not start at the segment's begin or ends before t (a
// segment of several checkpoint intervals).
bool OcpObjective::RecordedState(int segment, double t, Eigen::VectorXd* q, Eigen::VectorXd* v) {
  void* mem = forward_->segment_memory(segment);
  const int n = forward_->size(), nq = problem_.model->nq();
  dae::NVectorPtr y0 = dae::MakeNVector(n, forward_->sun_context());
  dae::NVectorPtr d0 = dae::MakeNVector(n, forward_->sun_context());
  dae::NVectorPtr y1 = dae::MakeNVector(n, forward_->sun_context());
  dae::NVectorPtr d1 = dae::MakeNVector(n, forward_->sun_context());
  const double begin = forward_->segment_begin(segment), end = forward_->segment_end(segment);
  const double eps = 1e-12 * std::max(1.0, std::abs(end));
  double t0 = 0.0, t1 = 0.0;
  if (IDAGetAdjDataPointHermite(mem, 0, &t0, y0.get(), d0.get()) != IDA_SUCCESS ||
      std::abs(t0 - begin) > eps)
    return false;
  const int most = forward_->options().checkpoint_steps + 1;
  for (int which = 1; which < most; ++which) {
    if (IDAGetAdjDataPointHermite(mem, which, &t1, y1.get(), d1.get()) != IDA_SUCCESS) return false;
    if (!(t1 > t0) || t1 > end + eps) return false;
    if (t1 >= t) {
      const double delta = t1 - t0, s = (t - t0) / delta;
      const auto a = dae::AsEigen(y0.get()), b = dae::AsEigen(y1.get());
      const auto da = dae::AsEigen(d0.get()), db = dae::AsEigen(d1.get());
      const Eigen::VectorXd y = a + (t - t0) * da + s * s * (b - a - delta * da) +
                                s * s * (t - t1) / delta * (delta * (db + da) - 2.0 * (b - a));
      *q = y.segment(0, nq);
      *v = y.segment(nq, nq);
      return true;
    }
    std::swap(y0, y1);
    std::swap(d0, d1);
    t0 = t1;
  }
  return false;
}

// The backward problem of a point starts from the forward state IDAS's adjoint module
// interpolates at t, not from another solve's dense output: a start off it by more than the
// backward tolerances is inconsistent with the adjoint constraints there and fails IDAS's
// first steps (RecordedState; a point it cannot read is a failure, not a guess).
bool OcpObjective::RecordedStarts(std::vector<PointStart>* starts, std::string* error) {
  for (PointStart& p : *starts) {
    if (p.segment < 0 || p.segment >= forward_->num_segments()) continue;
    if (p.t >= forward_->segment_end(p.segment)) {
      p.q = forward_->segment_end_state(p.segment).q;
      p.v = forward_->segment_end_state(p.segment).v;
    } else if (!RecordedState(p.segment, p.t, &p.q, &p.v)) {
      if (error)
        *error = "path constraint gradient: the point t = " + common::FormatShort(p.t) +
                 " lies in a forward segment of several checkpoint intervals (more than " +
                 std::to_string(forward_->options().checkpoint_steps) +
                 " steps): raise solver.integrator.checkpoint_steps";
      return false;
    }
  }
  return true;
}

bool OcpObjective::PointSumGradient(const std::vector<PointStart>& points,
                                    Eigen::VectorXd* gradient, std::string* error) {
  const dae::DescriptorModel& dm = *problem_.model;
  gradient->setZero(num_parameters());
  if (!control_) {
    if (error) *error = "point functional gradients: no recording";
    return false;
  }
  std::vector<PointStart> starts = points;
  if (!RecordedStarts(&starts, error)) return false;
  std::vector<AdjointSolver::PointJump> jumps;
  for (const PointStart& p : starts) jumps.push_back({p.segment, p.t, p.q, p.v, p.h_q, p.h_v});
  const ScopedCostRestore restore(&cost_);
  cost_ = CostFunctional({}, {}, dm.nq(), dm.nlambda(), dm.nu());
  const auto bstart = std::chrono::steady_clock::now();
  ++counters_.backward_solves;
  const AdjointResult ar = adjoint_->SolveFromPoints(*control_, std::move(jumps), gradient);
  backward_stats_.Add(ar.stats);
  backward_seconds_ += Seconds(bstart);
  const bool ok = ar.ok && gradient->allFinite();
  if (!ok && error)
    *error = "aggregated path constraint gradient: " +
             (ar.ok ? std::string("not finite") : ar.message);
  return ok;
}

bool OcpObjective::PointFunctionalGradients(const std::vector<PointStart>& points,
                                            Eigen::MatrixXd* jacobian, std::string* error) {
  const dae::DescriptorModel& dm = *problem_.model;
  jacobian->setZero(static_cast<int>(points.size()), num_parameters());
  if (!control_) {
    if (error) *error = "point functional gradients: no recording";
    return false;
  }
  std::vector<PointStart> starts = points;
  if (!RecordedStarts(&starts, error)) return false;
  const ScopedCostRestore restore(&cost_);
  const ScopedSensitivities functional_sensitivities(
      adjoint_.get(), &problem_, tangents_ ? &functional_tangents_ : nullptr, time_scaling_,
      tangents_, time_scaling_);
  cost_ = CostFunctional({}, {}, dm.nq(), dm.nlambda(), dm.nu());
  const auto bstart = std::chrono::steady_clock::now();
  bool ok = true;
  point_adjoints_.assign(starts.size(), AdjointResult());
  for (size_t k = 0; k < starts.size() && ok; ++k) {
    if (starts[k].segment < 0) continue;
    Eigen::VectorXd row;
    ++counters_.backward_solves;
    const PointStart& p = starts[k];
    const AdjointResult ar = adjoint_->SolveFrom(*control_, p.segment, p.t, p.q, p.v, p.h_q,
                                                 p.h_v, &row);
    point_adjoints_[k] = ar;
    backward_stats_.Add(ar.stats);
    ok = ar.ok && row.allFinite();
    if (!ok && error)
      *error = "path constraint gradient: " + (ar.ok ? std::string("not finite") : ar.message);
    if (ok) jacobian->row(static_cast<Eigen::Index>(k)) = row.transpose();
  }
  backward_seconds_ += Seconds(bstart);
  return ok;
}

bool OcpObjective::IntegralFunctionalGradients(const std::vector<RunningFunction>& functions,
                                               Eigen::MatrixXd* jacobian, std::string* error) {
  const dae::DescriptorModel& dm = *problem_.model;
  jacobian->setZero(static_cast<int>(functions.size()), num_parameters());
  if (!control_) {
    if (error) *error = "integral functional gradients: no recording";
    return false;
  }
  const ScopedCostRestore restore(&cost_);
  const ScopedSensitivities functional_sensitivities(
      adjoint_.get(), &problem_, tangents_ ? &functional_tangents_ : nullptr, time_scaling_,
      tangents_, time_scaling_);
  const auto bstart = std::chrono::steady_clock::now();
  bool ok = true;
  integral_adjoints_.assign(functions.size(), AdjointResult());
  for (size_t k = 0; k < functions.size() && ok; ++k) {
    cost_ = CostFunctional({}, {}, dm.nq(), dm.nlambda(), dm.nu());
    cost_.AddGeneral(functions[k]);
    Eigen::VectorXd row;
    ++counters_.backward_solves;
    const AdjointResult ar = adjoint_->Solve(*control_, &row);
    integral_adjoints_[k] = ar;
    backward_stats_.Add(ar.stats);
    ok = ar.ok && row.allFinite();
    if (!ok && error)
      *error = "integral constraint gradient: " + (ar.ok ? std::string("not finite") : ar.message);
    if (ok) jacobian->row(static_cast<Eigen::Index>(k)) = row.transpose();
  }
  backward_seconds_ += Seconds(bstart);
  return ok;
}

}  // namespace ocp
