#include "design/design_evaluation.h"

#include <cmath>
#include <stdexcept>

#include "common/input_error.h"

namespace design {

InputGrid InputGrid::Uniform(double a0, double a1, int points, bool periodic) {
  if (points < 2) throw common::InputError("grid", "needs at least 2 points");
  if (!(a1 > a0)) throw common::InputError("grid", "the input range must be increasing");
  InputGrid g;
  g.periodic = periodic;
  const double h = (a1 - a0) / (periodic ? points : points - 1);
  g.weights = Eigen::VectorXd::Constant(points, h);
  for (int j = 0; j < points; ++j) g.alphas.push_back(a0 + j * h);
  if (!periodic) {
    g.alphas.back() = a1;
    g.weights[0] = g.weights[points - 1] = h / 2;
  }
  return g;
}

double InputGrid::range() const { return weights.sum(); }

DesignEvaluation::DesignEvaluation(const MechanismDefinition& mechanism, const InputGrid& grid,
                                   const Eigen::VectorXd& b, const AnalysisOptions& options,
                                   const Eigen::VectorXd& q_start)
    : mechanism_(mechanism), grid_(grid), b_(b) {
  if (b.size() != mechanism.num_design())
    throw common::InputError("design", "expected " + std::to_string(mechanism.num_design()) +
                                           " design variables, got " + std::to_string(b.size()));
  data_ = mechanism.Build(b);
  analysis_ = AnalyseMechanism(data_, grid.alphas, grid.rates, options, q_start);
  jacobians_.resize(grid.alphas.size());
  seeded_.resize(b.size());
}

const MechanismData<Dual>& DesignEvaluation::SeededData(int k) {
  if (!seeded_[k]) {
    Vector<Dual> bd = b_.cast<Dual>();
    bd[k].d = 1.0;
    seeded_[k] = std::make_unique<MechanismData<Dual>>(mechanism_.Build(bd));
  }
  return *seeded_[k];
}

namespace {

// U = [q; v; a; lambda] as one vector of Duals with entry `seed` (or none: -1) seeded.
Vector<Dual> StackedState(const GridState& s, int seed) {
  const int n = static_cast<int>(s.q.size());
  Vector<Dual> u(4 * n);
  u << s.q.cast<Dual>(), s.v.cast<Dual>(), s.a.cast<Dual>(), s.lambda.cast<Dual>();
  if (seed >= 0) u[seed].d = 1.0;
  return u;
}

}  // namespace

const DesignEvaluation::PointJacobians& DesignEvaluation::Jacobians(int j) {
  PointJacobians& jac = jacobians_[j];
  if (jac.ready) return jac;
  const GridState& s = analysis_.points[j];
  const int n = data_.nq(), nb = static_cast<int>(b_.size());
  const MechanismData<Dual> promoted = Promote(data_);
  jac.r_u.resize(4 * n, 4 * n);
  Vector<Dual> r;
  for (int k = 0; k < 4 * n; ++k) {
    const Vector<Dual> u = StackedState(s, k);
    StateResiduals<Dual, Dual>(promoted, Vector<Dual>(u.segment(0, n)), u.segment(n, n),
                               u.segment(2 * n, n), u.segment(3 * n, n), s.alpha, grid_.rates, &r);
    for (int i = 0; i < 4 * n; ++i) jac.r_u(i, k) = r[i].d;
  }
  jac.r_b.resize(4 * n, nb);
  const Vector<Dual> u = StackedState(s, -1);
  for (int k = 0; k < nb; ++k) {
    StateResiduals<Dual, Dual>(SeededData(k), Vector<Dual>(u.segment(0, n)), u.segment(n, n),
                               u.segment(2 * n, n), u.segment(3 * n, n), s.alpha, grid_.rates, &r);
    for (int i = 0; i < 4 * n; ++i) jac.r_b(i, k) = r[i].d;
  }
  jac.ready = true;
  return jac;
}

Eigen::VectorXd DesignEvaluation::Adjoint(int j, const Eigen::VectorXd& g) {
  const GridState& s = analysis_.points[j];
  const PointJacobians& jac = Jacobians(j);
  const int n = data_.nq();
  auto block = [&](int eq, int unknown) { return jac.r_u.block(eq * n, unknown * n, n, n); };
  // R_U^T eta = g, back to front: unknown lambda (only the force rows), a, v, q.
  Eigen::VectorXd eta(4 * n);
  eta.segment(3 * n, n) = -s.lu.solve(g.segment(3 * n, n));  // (-Phi_q^T)^T eta_4 = g_lambda
  for (int unknown = 2; unknown >= 0; --unknown) {
    Eigen::VectorXd rhs = g.segment(unknown * n, n);
    for (int eq = unknown + 1; eq < 4; ++eq)
      rhs.noalias() -= block(eq, unknown).transpose() * eta.segment(eq * n, n);
    eta.segment(unknown * n, n) = s.lu.transpose().solve(rhs);
  }
  ++adjoint_solves_;
  return eta;
}

void DesignEvaluation::PointPartials(const Functional& f, int j, Eigen::VectorXd* psi_u,
                                     Eigen::VectorXd* psi_b) {
  const GridState& s = analysis_.points[j];
  const int n = data_.nq(), nb = static_cast<int>(b_.size());
  const MechanismData<Dual> promoted = Promote(data_);
  const Vector<Dual> bd = b_.cast<Dual>();
  psi_u->resize(4 * n);
  for (int k = 0; k < 4 * n; ++k) {
    const Vector<Dual> u = StackedState(s, k);
    const Vector<Dual> q = u.segment(0, n), v = u.segment(n, n), a = u.segment(2 * n, n),
                       l = u.segment(3 * n, n);
    (*psi_u)[k] = f.point_dual()(PointArgs<Dual>{promoted, q, v, a, l, bd, s.alpha}).d;
  }
  psi_b->resize(nb);
  const Vector<Dual> u = StackedState(s, -1);
  const Vector<Dual> q = u.segment(0, n), v = u.segment(n, n), a = u.segment(2 * n, n),
                     l = u.segment(3 * n, n);
  for (int k = 0; k < nb; ++k) {
    Vector<Dual> bk = bd;
    bk[k].d = 1.0;
    (*psi_b)[k] = f.point_dual()(PointArgs<Dual>{SeededData(k), q, v, a, l, bk, s.alpha}).d;
  }
}

Eigen::VectorXd DesignEvaluation::PointValues(const Functional& f) const {
  if (f.kind() == FunctionalKind::kDesign)
    throw std::invalid_argument("'" + f.name() + "' is a function of the design alone");
  Eigen::VectorXd values(analysis_.points.size());
  for (size_t j = 0; j < analysis_.points.size(); ++j) {
    const GridState& s = analysis_.points[j];
    values[j] = f.point()(PointArgs<double>{data_, s.q, s.v, s.a, s.lambda, b_, s.alpha});
  }
  return values;
}

const Eigen::VectorXd& DesignEvaluation::WeightsOf(const Functional& f) const {
  if (f.weights().size() == 0) return grid_.weights;
  if (f.weights().size() != grid_.weights.size())
    throw common::InputError("functional '" + f.name() + "'",
                             "has " + std::to_string(f.weights().size()) + " weights for " +
                                 std::to_string(grid_.weights.size()) + " grid points");
  return f.weights();
}

double DesignEvaluation::Value(const Functional& f) const {
  switch (f.kind()) {
    case FunctionalKind::kDesign:
      return f.design()(b_);
    case FunctionalKind::kIntegral:
      return f.outer()(WeightsOf(f).dot(PointValues(f)), b_);
    case FunctionalKind::kGridPoint:
      break;
  }
  throw std::invalid_argument("'" + f.name() + "' has one value per grid point");
}

Eigen::VectorXd DesignEvaluation::PointGradient(const Functional& f, int j) {
  Eigen::VectorXd psi_u, psi_b;
  PointPartials(f, j, &psi_u, &psi_b);
  const Eigen::VectorXd eta = Adjoint(j, psi_u);
  return psi_b - Jacobians(j).r_b.transpose() * eta;
}

Eigen::VectorXd DesignEvaluation::Gradient(const Functional& f) {
  const int nb = static_cast<int>(b_.size());
  Vector<Dual> bd = b_.cast<Dual>();
  Eigen::VectorXd grad(nb);
  if (f.kind() == FunctionalKind::kDesign) {
    for (int k = 0; k < nb; ++k) {
      bd[k].d = 1.0;
      grad[k] = f.design_dual()(bd).d;
      bd[k].d = 0.0;
    }
    return grad;
  }
  if (f.kind() != FunctionalKind::kIntegral)
    throw std::invalid_argument("'" + f.name() + "' has one gradient per grid point");
  const Eigen::VectorXd& weights = WeightsOf(f);
  Eigen::VectorXd integral_gradient = Eigen::VectorXd::Zero(nb);
  for (size_t j = 0; j < analysis_.points.size(); ++j)
    if (weights[j] != 0.0) integral_gradient += weights[j] * PointGradient(f, static_cast<int>(j));
  const double integral = weights.dot(PointValues(f));
  const double g_i = f.outer_dual()(Dual(integral, 1.0), bd).d;
  for (int k = 0; k < nb; ++k) {
    bd[k].d = 1.0;
    grad[k] = g_i * integral_gradient[k] + f.outer_dual()(Dual(integral), bd).d;
    bd[k].d = 0.0;
  }
  return grad;
}

}  // namespace design
