#include "ocp/collocation/collocation_nlp.h"

#include <cmath>
#include <limits>
#include <random>

#include "common/input_error.h"
#include "ocp/adjoint/augmented_system.h"
#include "ocp/collocation/collocation_nlp_internal.h"
#include "ocp/collocation/radau_iia.h"

namespace ocp {
namespace collocation {

namespace {

std::vector<int> Coordinates(const std::vector<int>& bodies) {
  std::vector<int> coords;
  for (int b : bodies)
    for (int d = 0; d < 3; ++d) coords.push_back(3 * b + d);
  return coords;
}

Eigen::VectorXd Gather(const Eigen::VectorXd& x, const std::vector<int>& idx) {
  Eigen::VectorXd out(idx.size());
  for (size_t a = 0; a < idx.size(); ++a) out[a] = x[idx[a]];
  return out;
}

}  // namespace

CollocationNlp::CollocationNlp(const Problem& problem, CollocationMesh mesh,
                               const dae::ConsistentState& x0, FreeFinalTime free_tf)
    : problem_(problem),
      model_(*problem.model),
      mesh_(std::move(mesh)),
      control_(problem.MakeParameterization()),
      cost_(problem.MakeCost()),
      q0_(x0.q),
      v0_(x0.v),
      nq_(model_.nq()),
      nl_(model_.nlambda()),
      nu_(model_.nu()),
      nc_(control_.num_parameters()),
      nt_(static_cast<int>(problem.terminal_constraints.size())),
      np_(static_cast<int>(problem.path_constraints.size())),
      ni_(static_cast<int>(problem.integral_constraints.size())),
      free_tf_(free_tf),
      horizon_(problem.tf - problem.t0),
      elements_(std::make_unique<Elements>()) {
  if (free_tf_.free && np_ + ni_ > 0)
    throw common::InputError("constraints", "the collocation transcription takes path and "
                                            "integral constraints on a fixed final time only");
  if (np_ > 0) {
    AugmentedSystem augmented(model_);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(nu_), lambda;
    augmented.Solve(q0_, v0_, u, &lambda0_, nullptr);
    lambda_u_.resize(nl_, nu_);
    for (int j = 0; j < nu_; ++j) {
      u.setZero();
      u[j] = 1.0;
      augmented.Solve(q0_, v0_, u, &lambda, nullptr);
      lambda_u_.col(j) = lambda - lambda0_;
    }
  }
  control_.BasisValues(problem_.t0, 0, initial_basis_.data());
  for (int e = 0; e < model_.num_constraints(); ++e) {
    const dae::Constraint& c = model_.constraint(e);
    elements_->constraints.push_back({Coordinates(c.bodies()), model_.constraint_offset(e), c.size()});
  }
  for (int e = 0; e < model_.num_force_elements(); ++e)
    elements_->forces.push_back(Coordinates(model_.force_element(e).bodies()));
  for (int i = 0; i < mesh_.size(); ++i) {
    for (int j = 0; j < 3; ++j) {
      const int k = mesh_.interval(i).control_interval;
      std::array<double, kMaxActiveBasis> values{};
      control_.BasisValues(mesh_.StageTime(i, j), k, values.data());
      first_basis_.push_back(control_.first_basis(k));
      basis_.push_back(values);
    }
  }
  start_ = Eigen::VectorXd::Zero(num_variables());
  if (free_tf_.free) start_[tf_index()] = problem_.tf;
  // The patterns: every element block is emitted whatever its values; the entries that are
  // zero at two generic points (fixed pseudo-random x, multipliers) are structural zeros and
  // left out (triplet_assembler.h).
  std::mt19937 rng(20261220);
  std::uniform_real_distribution<> generic(-1.0, 1.0);
  auto random = [&](int n) {
    Eigen::VectorXd r(n);
    for (int k = 0; k < n; ++k) r[k] = generic(rng);
    return r;
  };
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::VectorXd x = random(num_variables());
    const Eigen::VectorXd y = random(num_constraints());
    if (free_tf_.free) x[tf_index()] = problem_.tf * (1.0 + 0.25 * x[tf_index()]);
    jacobian_.BeginRecord();
    EmitJacobian(x);
    jacobian_.EndRecord();
    hessian_.BeginRecord();
    EmitHessian(x, 1.0 + generic(rng) * 0.5, y);
    hessian_.EndRecord();
  }
}

CollocationNlp::~CollocationNlp() = default;

Eigen::VectorXd CollocationNlp::Pack(const Eigen::MatrixXd& q, const Eigen::MatrixXd& v,
                                     const Eigen::MatrixXd& lambda,
                                     const Eigen::VectorXd& c) const {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(num_variables());
  for (int s = 0; s < num_points(); ++s) {
    x.segment(q_index(s), nq_) = q.col(s);
    x.segment(v_index(s), nq_) = v.col(s);
    x.segment(lambda_index(s), nl_) = lambda.col(s);
  }
  x.segment(control_index(), nc_) = c;
  if (free_tf_.free) x[tf_index()] = problem_.tf;
  return x;
}

double CollocationNlp::FinalTime(const Eigen::VectorXd& x) const {
  return free_tf_.free ? x[tf_index()] : problem_.tf;
}

double CollocationNlp::Step(const Eigen::VectorXd& x, int interval) const {
  const double h = mesh_.interval(interval).h;
  return free_tf_.free ? h * ((x[tf_index()] - problem_.t0) / horizon_) : h;
}

Eigen::VectorXd CollocationNlp::Coefficients(const Eigen::VectorXd& x) const {
  return x.segment(control_index(), nc_);
}

Eigen::VectorXd CollocationNlp::ControlAt(const Eigen::VectorXd& x, int point) const {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(nu_);
  for (int b = 0; b < control_.num_active(); ++b)
    for (int j = 0; j < nu_; ++j)
      u[j] += basis_[point][b] * x[control_index() + control_.index(first_basis_[point] + b, j)];
  return u;
}

void CollocationNlp::Evaluate(const Eigen::VectorXd& x, int point, Stage* stage) const {
  EvaluateAt(x.segment(q_index(point), nq_), x.segment(v_index(point), nq_),
             x.segment(lambda_index(point), nl_), x.segment(mu_index(point), nl_),
             ControlAt(x, point), stage);
}

void CollocationNlp::EvaluateAt(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                const Eigen::VectorXd& lambda, const Eigen::VectorXd& mu,
                                const Eigen::VectorXd& u, Stage* stage) const {
  stage->q = q;
  stage->v = v;
  stage->lambda = lambda;
  stage->mu = mu;
  stage->u = u;
  if (stage->data.f.size() == 0) stage->data = model_.CreateData();
  model_.Calc(stage->q, stage->v, stage->u, &stage->data);
  const auto& cmaps = elements_->constraints;
  stage->constraint.resize(cmaps.size());
  stage->cq.resize(cmaps.size());
  stage->cv.resize(cmaps.size());
  for (size_t e = 0; e < cmaps.size(); ++e) {
    stage->cq[e] = Gather(stage->q, cmaps[e].coords);
    stage->cv[e] = Gather(stage->v, cmaps[e].coords);
    model_.constraint(static_cast<int>(e)).Calc(stage->cq[e], &stage->constraint[e]);
  }
  const auto& fmaps = elements_->forces;
  stage->force.resize(fmaps.size());
  stage->fq.resize(fmaps.size());
  stage->fv.resize(fmaps.size());
  for (size_t e = 0; e < fmaps.size(); ++e) {
    stage->fq[e] = Gather(stage->q, fmaps[e]);
    stage->fv[e] = Gather(stage->v, fmaps[e]);
    model_.force_element(static_cast<int>(e)).Calc(stage->fq[e], stage->fv[e], &stage->force[e]);
  }
}

void CollocationNlp::Dynamics(const Stage& stage, const Eigen::VectorXd& dq,
                              const Eigen::VectorXd& dv, Eigen::VectorXd* rq,
                              Eigen::VectorXd* rv) const {
  *rq = dq - stage.v;
  *rv = model_.mass_diagonal().cwiseProduct(dv) - stage.data.f;
  for (size_t e = 0; e < elements_->constraints.size(); ++e) {
    const auto& map = elements_->constraints[e];
    const dae::ConstraintData& d = stage.constraint[e];
    const Eigen::VectorXd jt_mu = d.jac.transpose() * stage.mu.segment(map.offset, map.size);
    const Eigen::VectorXd jt_lam = d.jac.transpose() * stage.lambda.segment(map.offset, map.size);
    for (size_t a = 0; a < map.coords.size(); ++a) {
      (*rq)[map.coords[a]] += jt_mu[a];
      (*rv)[map.coords[a]] -= jt_lam[a];
    }
  }
}

void CollocationNlp::Bounds(Eigen::VectorXd* x_lower, Eigen::VectorXd* x_upper,
                            Eigen::VectorXd* g_lower, Eigen::VectorXd* g_upper) const {
  const double inf = std::numeric_limits<double>::infinity();
  *x_lower = Eigen::VectorXd::Constant(num_variables(), -inf);
  *x_upper = Eigen::VectorXd::Constant(num_variables(), inf);
  x_lower->segment(control_index(), nc_) = control_.ExpandBounds(problem_.control.lower, -inf);
  x_upper->segment(control_index(), nc_) = control_.ExpandBounds(problem_.control.upper, inf);
  if (free_tf_.free) {
    (*x_lower)[tf_index()] = free_tf_.lower;
    (*x_upper)[tf_index()] = free_tf_.upper;
  }
  *g_lower = Eigen::VectorXd::Zero(num_constraints());
  *g_upper = Eigen::VectorXd::Zero(num_constraints());
  for (int k = 0; k < nt_; ++k) {
    (*g_lower)[terminal_row(k)] = problem_.terminal_constraints[k].lower;
    (*g_upper)[terminal_row(k)] = problem_.terminal_constraints[k].upper;
  }
  for (int k = 0; k < np_; ++k) {
    const PathConstraint& c = problem_.path_constraints[k];
    g_lower->segment(path_row(k, -1), num_points() + 1).setConstant(c.lower);
    g_upper->segment(path_row(k, -1), num_points() + 1).setConstant(c.upper);
  }
  for (int k = 0; k < ni_; ++k) {
    (*g_lower)[integral_row(k)] = problem_.integral_constraints[k].lower;
    (*g_upper)[integral_row(k)] = problem_.integral_constraints[k].upper;
  }
}

double CollocationNlp::RunningCost(const Eigen::VectorXd& x) const {
  double sum = 0.0;
  for (int s = 0; s < num_points(); ++s) {
    const double w = Step(x, s / 3) * Radau().b[s % 3];
    sum += w * cost_.Running(x.segment(q_index(s), nq_), x.segment(v_index(s), nq_),
                             x.segment(lambda_index(s), nl_), ControlAt(x, s));
  }
  return sum;
}

double CollocationNlp::TerminalCost(const Eigen::VectorXd& x) const {
  const int last = num_points() - 1;
  return cost_.Terminal(x.segment(q_index(last), nq_), x.segment(v_index(last), nq_)) +
         problem_.final_time_weight * (FinalTime(x) - problem_.t0);
}

double CollocationNlp::Objective(const Eigen::VectorXd& x) {
  return RunningCost(x) + TerminalCost(x);
}

void CollocationNlp::ObjectiveGradient(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) {
  gradient->setZero(num_variables());
  Eigen::VectorXd gq, gv, gl, gu;
  for (int s = 0; s < num_points(); ++s) {
    const double w = Step(x, s / 3) * Radau().b[s % 3];
    cost_.RunningGradient(x.segment(q_index(s), nq_), x.segment(v_index(s), nq_),
                          x.segment(lambda_index(s), nl_), ControlAt(x, s), &gq, &gv, &gl, &gu);
    gradient->segment(q_index(s), nq_) += w * gq;
    gradient->segment(v_index(s), nq_) += w * gv;
    gradient->segment(lambda_index(s), nl_) += w * gl;
    for (int b = 0; b < control_.num_active(); ++b)
      for (int j = 0; j < nu_; ++j)
        (*gradient)[control_index() + control_.index(first_basis_[s] + b, j)] +=
            w * basis_[s][b] * gu[j];
  }
  const int last = num_points() - 1;
  cost_.TerminalGradient(x.segment(q_index(last), nq_), x.segment(v_index(last), nq_), &gq, &gv);
  gradient->segment(q_index(last), nq_) += gq;
  gradient->segment(v_index(last), nq_) += gv;
  // The running cost is proportional to tf - t0 (every h_i is).
  if (free_tf_.free)
    (*gradient)[tf_index()] =
        RunningCost(x) / (FinalTime(x) - problem_.t0) + problem_.final_time_weight;
}

void CollocationNlp::Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* g) {
  g->resize(num_constraints());
  const RadauIIA& rule = Radau();
  Stage stage;
  Eigen::VectorXd rq, rv;
  for (int s = 0; s < num_points(); ++s) {
    const int i = s / 3, j = s % 3;
    const double h = Step(x, i);
    Evaluate(x, s, &stage);
    Eigen::VectorXd dq = Eigen::VectorXd::Zero(nq_), dv = Eigen::VectorXd::Zero(nq_);
    for (int k = 0; k < 4; ++k) {
      const double coef = rule.D(j, k) / h;
      dq += coef * NodeQ(x, i, k);
      dv += coef * NodeV(x, i, k);
    }
    Dynamics(stage, dq, dv, &rq, &rv);
    const int r = row_index(s);
    for (size_t e = 0; e < elements_->constraints.size(); ++e) {
      const auto& map = elements_->constraints[e];
      const dae::ConstraintData& d = stage.constraint[e];
      g->segment(r + 2 * nq_ + map.offset, map.size) = d.phi;
      g->segment(r + 2 * nq_ + nl_ + map.offset, map.size) = d.jac * stage.cv[e];
    }
    g->segment(r, nq_) = rq;
    g->segment(r + nq_, nq_) = rv;
  }
  const int last = num_points() - 1;
  for (int k = 0; k < nt_; ++k)
    (*g)[terminal_row(k)] = problem_.terminal_constraints[k].g(
        x.segment(q_index(last), nq_), x.segment(v_index(last), nq_), nullptr, nullptr);
  FunctionalValues(x, g);
}

void CollocationNlp::StageRates(const Eigen::VectorXd& x, int point, Eigen::VectorXd* dq,
                                Eigen::VectorXd* dv) const {
  const int i = point / 3, j = point % 3;
  const double h = Step(x, i);
  *dq = Eigen::VectorXd::Zero(nq_);
  *dv = Eigen::VectorXd::Zero(nq_);
  for (int k = 0; k < 4; ++k) {
    const double coef = Radau().D(j, k) / h;
    *dq += coef * NodeQ(x, i, k);
    *dv += coef * NodeV(x, i, k);
  }
}

Eigen::VectorXd CollocationNlp::NodeQ(const Eigen::VectorXd& x, int interval, int k) const {
  if (k == 0 && interval == 0) return q0_;
  return x.segment(q_index(3 * interval + k - 1), nq_);
}

Eigen::VectorXd CollocationNlp::NodeV(const Eigen::VectorXd& x, int interval, int k) const {
  if (k == 0 && interval == 0) return v0_;
  return x.segment(v_index(3 * interval + k - 1), nq_);
}

void CollocationNlp::JacobianValues(const Eigen::VectorXd& x, double* values) {
  jacobian_.BeginValues(values);
  EmitJacobian(x);
  jacobian_.EndValues();
}

void CollocationNlp::HessianValues(const Eigen::VectorXd& x, double sigma,
                                   const Eigen::VectorXd& y, double* values) {
  hessian_.BeginValues(values);
  EmitHessian(x, sigma, y);
  hessian_.EndValues();
}

}  // namespace collocation
}  // namespace ocp
