// CollocationNlp's path and integral constraint rows (docs/lifted-transcription.md §9): their
// values, Jacobian and Hessian. Each row is a function of one point's local variables
// z = (q, v, lambda, u) (at t0: u, lambda affine in it; the integral: a weighted sum of such), so its derivatives are local
// blocks mapped into x, the control's entries through the basis values at the point. The
// functions give exact gradients (the expressions' dual mode) but no second derivatives: the
// Hessian is the symmetrised central difference of the gradients (relative step 1e-6); an entry
// whose gradient component does not depend on the variable differences to exactly 0, so the
// pattern's structural zeros hold.
#include <algorithm>
#include <cmath>

#include "common/input_error.h"
#include "ocp/collocation/collocation_nlp.h"
#include "ocp/collocation/radau_iia.h"

namespace ocp {
namespace collocation {

namespace {

Eigen::VectorXd Concatenate(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                            const Eigen::VectorXd& c, const Eigen::VectorXd& d) {
  Eigen::VectorXd out(a.size() + b.size() + c.size() + d.size());
  out << a, b, c, d;
  return out;
}

}  // namespace

double CollocationNlp::PointTime(const Eigen::VectorXd& x, int point) const {
  if (point < 0) return problem_.t0;
  const int i = point / 3;
  const double ratio = Step(x, i) / mesh_.interval(i).h;
  return problem_.t0 + (mesh_.StageTime(i, point % 3) - problem_.t0) * ratio;
}

Eigen::VectorXd CollocationNlp::LocalPoint(const Eigen::VectorXd& x, int point) const {
  if (point >= 0)
    return Concatenate(x.segment(q_index(point), nq_), x.segment(v_index(point), nq_),
                       x.segment(lambda_index(point), nl_), ControlAt(x, point));
  Eigen::VectorXd u = Eigen::VectorXd::Zero(nu_);
  for (int b = 0; b < control_.num_active(); ++b)
    for (int j = 0; j < nu_; ++j)
      u[j] += initial_basis_[b] * x[control_index() + control_.index(control_.first_basis(0) + b, j)];
  return u;
}

CollocationNlp::LocalMap CollocationNlp::PointMap(int point) const {
  LocalMap map;
  if (point >= 0) {
    for (int n = 0; n < nq_; ++n) map.push_back({{q_index(point) + n, 1.0}});
    for (int n = 0; n < nq_; ++n) map.push_back({{v_index(point) + n, 1.0}});
    for (int n = 0; n < nl_; ++n) map.push_back({{lambda_index(point) + n, 1.0}});
  }
  const int first = point >= 0 ? first_basis_[point] : control_.first_basis(0);
  for (int j = 0; j < nu_; ++j) {
    std::vector<std::pair<int, double>> entries;
    for (int b = 0; b < control_.num_active(); ++b)
      entries.push_back({control_index() + control_.index(first + b, j),
                         point >= 0 ? basis_[point][b] : initial_basis_[b]});
    map.push_back(entries);
  }
  return map;
}

// f < np_: path constraint f at `point`; else integral constraint f - np_'s integrand there.
double CollocationNlp::Functional(int f, int point, const Eigen::VectorXd& x,
                                  const Eigen::VectorXd& z, Eigen::VectorXd* gradient) {
  if (f < np_ && point < 0) {  // at t0: the fixed state, lambda from the augmented system
    Eigen::VectorXd gq, gv, gl, gu;
    const bool d = gradient != nullptr;
    const double value = problem_.path_constraints[f].g(
        problem_.t0, q0_, v0_, lambda0_ + lambda_u_ * z, z, d ? &gq : nullptr, d ? &gv : nullptr,
        d ? &gl : nullptr, d ? &gu : nullptr);
    if (d) *gradient = gu + lambda_u_.transpose() * gl;
    return value;
  }
  const Eigen::VectorXd q = z.head(nq_), v = z.segment(nq_, nq_), lambda = z.segment(2 * nq_, nl_),
                        u = z.tail(nu_);
  Eigen::VectorXd gq, gv, gl, gu;
  Eigen::VectorXd *pq = gradient ? &gq : nullptr, *pv = gradient ? &gv : nullptr,
                  *pl = gradient ? &gl : nullptr, *pu = gradient ? &gu : nullptr;
  const double value =
      f < np_ ? problem_.path_constraints[f].g(PointTime(x, point), q, v, lambda, u, pq, pv, pl, pu)
              : problem_.integral_constraints[f - np_].g(q, v, lambda, u, pq, pv, pl, pu);
  if (gradient) *gradient = Concatenate(gq, gv, gl, gu);
  return value;
}

void CollocationNlp::FunctionalValues(const Eigen::VectorXd& x, Eigen::VectorXd* g) {
  for (int k = 0; k < np_; ++k)
    for (int s = -1; s < num_points(); ++s)
      (*g)[path_row(k, s)] = Functional(k, s, x, LocalPoint(x, s), nullptr);
  for (int k = 0; k < ni_; ++k) {
    double sum = 0.0;
    for (int s = 0; s < num_points(); ++s)
      sum += Step(x, s / 3) * Radau().b[s % 3] * Functional(np_ + k, s, x, LocalPoint(x, s), nullptr);
    (*g)[integral_row(k)] = sum;
  }
}

void CollocationNlp::EmitFunctionalJacobian(const Eigen::VectorXd& x) {
  Eigen::VectorXd grad;
  auto emit = [&](int f, int row, int point, double weight) {
    Functional(f, point, x, LocalPoint(x, point), &grad);
    const LocalMap map = PointMap(point);
    for (size_t a = 0; a < map.size(); ++a)
      for (const auto& [column, coef] : map[a]) jacobian_.Add(row, column, weight * coef * grad[a]);
  };
  for (int k = 0; k < np_; ++k)
    for (int s = -1; s < num_points(); ++s) emit(k, path_row(k, s), s, 1.0);
  for (int k = 0; k < ni_; ++k)
    for (int s = 0; s < num_points(); ++s)
      emit(np_ + k, integral_row(k), s, Step(x, s / 3) * Radau().b[s % 3]);
}

void CollocationNlp::EmitFunctionalHessian(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  auto emit = [&](int f, int point, double weight) {
    const Eigen::VectorXd z = LocalPoint(x, point);
    const int n = static_cast<int>(z.size());
    Eigen::MatrixXd hess(n, n);
    Eigen::VectorXd gp, gm;
    for (int b = 0; b < n; ++b) {
      const double step = 1e-6 * std::max(1.0, std::abs(z[b]));
      Eigen::VectorXd plus = z, minus = z;
      plus[b] += step;
      minus[b] -= step;
      Functional(f, point, x, plus, &gp);
      Functional(f, point, x, minus, &gm);
      hess.col(b) = (gp - gm) / (plus[b] - minus[b]);
    }
    hess = (0.5 * weight) * (hess + hess.transpose()).eval();
    const LocalMap map = PointMap(point);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        for (const auto& [ra, ca] : map[a])
          for (const auto& [rb, cb] : map[b]) hessian_.AddSymmetric(ra, rb, ca * cb * hess(a, b));
  };
  for (int k = 0; k < np_; ++k)
    for (int s = -1; s < num_points(); ++s) emit(k, s, y[path_row(k, s)]);
  for (int k = 0; k < ni_; ++k)
    for (int s = 0; s < num_points(); ++s)
      emit(np_ + k, s, y[integral_row(k)] * Step(x, s / 3) * Radau().b[s % 3]);
}

}  // namespace collocation
}  // namespace ocp
