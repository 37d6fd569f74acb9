// Analytic objectives with known minimisers for the optimiser tests (header-only, shared by
// the tests in this folder). Each counts one forward solve per Evaluate and one backward solve
// per gradient, like the adjoint objectives of the real problems.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "ocp/objective/objective.h"

namespace ocp_test {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Control basis on [0, T]: piecewise constant (N coefficients, G = diag(h)) or piecewise
// linear hat functions (N + 1 coefficients, G tridiagonal), on a grid graded geometrically
// by `grading` (ratio of the last to the first interval; 1 = uniform).
struct ControlBasis {
  enum Kind { kPiecewiseConstant, kPiecewiseLinear };
  ControlBasis(Kind kind, int intervals, double T, double grading = 1.0) : kind(kind), T(T) {
    std::vector<double> widths(intervals);
    const double r = intervals > 1 ? std::pow(grading, 1.0 / (intervals - 1)) : 1.0;
    double total = 0.0;
    for (int k = 0; k < intervals; ++k) total += widths[k] = std::pow(r, k);
    nodes.assign(1, 0.0);
    for (int k = 0; k < intervals; ++k) nodes.push_back(nodes.back() + widths[k] * T / total);
    nodes.back() = T;
    const int n = size();
    gram = Eigen::MatrixXd::Zero(n, n);
    for (int k = 0; k < intervals; ++k) {
      const double h = nodes[k + 1] - nodes[k];
      if (kind == kPiecewiseConstant) {
        gram(k, k) = h;
      } else {
        gram(k, k) += h / 3.0;
        gram(k + 1, k + 1) += h / 3.0;
        gram(k, k + 1) += h / 6.0;
        gram(k + 1, k) += h / 6.0;
      }
    }
    gram_llt.compute(gram);
  }
  int intervals() const { return static_cast<int>(nodes.size()) - 1; }
  int size() const { return kind == kPiecewiseConstant ? intervals() : intervals() + 1; }
  // Time at which coefficient k is the control value (interval midpoint or node).
  double Time(int k) const {
    return kind == kPiecewiseConstant ? 0.5 * (nodes[k] + nodes[k + 1]) : nodes[k];
  }
  // integral_0^T phi_k(s) w(s) ds for w(s) = a + b s (exact: Simpson per interval).
  Eigen::VectorXd Moments(double a, double b) const {
    Eigen::VectorXd m = Eigen::VectorXd::Zero(size());
    for (int k = 0; k < intervals(); ++k) {
      const double t0 = nodes[k], t1 = nodes[k + 1], tm = 0.5 * (t0 + t1), h = t1 - t0;
      auto w = [&](double s) { return a + b * s; };
      if (kind == kPiecewiseConstant) {
        m[k] += h * w(tm);
      } else {  // phi_k falls 1 -> 0, phi_{k+1} rises 0 -> 1 on this interval
        m[k] += h / 6.0 * (w(t0) + 4.0 * 0.5 * w(tm));
        m[k + 1] += h / 6.0 * (4.0 * 0.5 * w(tm) + w(t1));
      }
    }
    return m;
  }
  Kind kind;
  double T;
  std::vector<double> nodes;
  Eigen::MatrixXd gram;
  Eigen::LLT<Eigen::MatrixXd> gram_llt;
};

// Counts like an adjoint objective and holds the bounds.
class CountingObjective : public ocp::Objective {
 public:
  explicit CountingObjective(int n)
      : lower_(Eigen::VectorXd::Constant(n, -kInf)), upper_(Eigen::VectorXd::Constant(n, kInf)) {}
  int num_parameters() const override { return static_cast<int>(lower_.size()); }
  Eigen::VectorXd lower_bounds() const override { return lower_; }
  Eigen::VectorXd upper_bounds() const override { return upper_; }
  const ocp::EvaluationCounters& counters() const override { return counters_; }
  void SetBounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
    lower_ = lower;
    upper_ = upper;
  }
  bool Evaluate(const Eigen::VectorXd& c, double* cost, Eigen::VectorXd* gradient,
                std::string* error) override {
    ++counters_.forward_solves;
    if (gradient) ++counters_.backward_solves;
    return Compute(c, cost, gradient, error);
  }

 protected:
  virtual bool Compute(const Eigen::VectorXd& c, double* cost, Eigen::VectorXd* gradient,
                       std::string* error) = 0;
  Eigen::VectorXd lower_, upper_;
  ocp::EvaluationCounters counters_;
};

// Discretised linear-quadratic control of the double integrator q'' = u on [0, T]:
//   J(c) = 1/2 integral u^2 dt + w/2 |x(T) - target|^2 - b^T c = 1/2 c^T G c + w/2 |B c - r|^2
//          - b^T c,
// x(T) = (q(T), q'(T)) = x_free(T) + B c exactly (B from moments of the basis). The minimiser
// solves (G + w B^T B) c = w B^T r + b. The linear term b places a known solution with active
// bounds (see BoundedSolution).
class LqObjective : public CountingObjective {
 public:
  LqObjective(const ControlBasis& basis, double weight, Eigen::Vector2d x0, Eigen::Vector2d target)
      : CountingObjective(basis.size()), basis_(basis), weight_(weight) {
    B_.resize(2, basis.size());
    B_.row(0) = basis.Moments(basis.T, -1.0).transpose();  // integral phi_k (T - s) ds
    B_.row(1) = basis.Moments(1.0, 0.0).transpose();       // integral phi_k ds
    const Eigen::Vector2d free_end(x0[0] + x0[1] * basis.T, x0[1]);
    r_ = target - free_end;
    b_ = Eigen::VectorXd::Zero(basis.size());
    hessian_ = basis.gram + weight * B_.transpose() * B_;
  }
  // J = ... - b^T c.
  void SetLinearTerm(const Eigen::VectorXd& b) { b_ = b; }
  void OfferHessian(bool offer) { offer_hessian_ = offer; }

  const Eigen::MatrixXd& hessian() const { return hessian_; }
  Eigen::VectorXd UnconstrainedSolution() const {
    return hessian_.ldlt().solve(weight_ * B_.transpose() * r_ + b_);
  }
  // Chooses b so that c* = clip(s, lower, upper) with s(t) = amplitude sin(2 pi t / T) is the
  // minimiser over [lower, upper]: grad J(c*) = diag(G) (c* - s) is >= 0 where c* is at the lower
  // bound, <= 0 at the upper bound and 0 elsewhere (KKT; J is strictly convex).
  Eigen::VectorXd PlaceBoundedSolution(double amplitude, double lower, double upper) {
    const int n = num_parameters();
    Eigen::VectorXd s(n), star(n);
    for (int k = 0; k < n; ++k) {
      s[k] = amplitude * std::sin(2.0 * M_PI * basis_.Time(k) / basis_.T);
      star[k] = std::min(upper, std::max(lower, s[k]));
    }
    // Lumped (diagonal) Gram weights keep the multiplier zero on every free coefficient.
    const Eigen::VectorXd multiplier = basis_.gram.diagonal().cwiseProduct(star - s);
    b_ = hessian_ * star - weight_ * B_.transpose() * r_ - multiplier;
    SetBounds(Eigen::VectorXd::Constant(n, lower), Eigen::VectorXd::Constant(n, upper));
    return star;
  }

  Eigen::VectorXd ApplyInverseGram(const Eigen::VectorXd& v) const override {
    return basis_.gram_llt.solve(v);
  }
  bool HessianVectorProduct(const Eigen::VectorXd& c, const Eigen::VectorXd& d,
                            Eigen::VectorXd* Hd) override {
    if (!offer_hessian_) return false;
    *Hd = hessian_ * d;
    return true;
  }

 protected:
  bool Compute(const Eigen::VectorXd& c, double* cost, Eigen::VectorXd* gradient,
               std::string*) override {
    const Eigen::Vector2d miss = B_ * c - r_;
    *cost = 0.5 * c.dot(basis_.gram * c) + 0.5 * weight_ * miss.squaredNorm() - b_.dot(c);
    if (gradient) *gradient = basis_.gram * c + weight_ * B_.transpose() * miss - b_;
    return true;
  }

 private:
  ControlBasis basis_;
  double weight_;
  Eigen::MatrixXd B_;
  Eigen::Vector2d r_;
  Eigen::VectorXd b_;
  Eigen::MatrixXd hessian_;
  bool offer_hessian_ = false;
};

// Extended Rosenbrock, sum_i 100 (c_{i+1} - c_i^2)^2 + (1 - c_i)^2, minimum 0 at c = 1; G = I.
class RosenbrockObjective : public CountingObjective {
 public:
  explicit RosenbrockObjective(int n) : CountingObjective(n) {}
  Eigen::VectorXd ApplyInverseGram(const Eigen::VectorXd& v) const override { return v; }

 protected:
  bool Compute(const Eigen::VectorXd& c, double* cost, Eigen::VectorXd* gradient,
               std::string*) override {
    const int n = static_cast<int>(c.size());
    *cost = 0.0;
    if (gradient) *gradient = Eigen::VectorXd::Zero(n);
    for (int i = 0; i + 1 < n; ++i) {
      const double a = c[i + 1] - c[i] * c[i], b = 1.0 - c[i];
      *cost += 100.0 * a * a + b * b;
      if (gradient) {
        (*gradient)[i] += -400.0 * a * c[i] - 2.0 * b;
        (*gradient)[i + 1] += 200.0 * a;
      }
    }
    return true;
  }
};

// Nonlinear pendulum, q'' = -k sin q + b u, discretised by symplectic Euler with `substeps`
// steps per piecewise-constant control interval, J = 1/2 integral u^2 dt + w/2 |x(T) - target|^2
// with the exact discrete adjoint gradient: a smooth optimal control problem with a non-quadratic
// J, for comparing evaluation counts. With k = 3 g / (4 l) and b = 3 / (4 m l^2) it is the rod of
// PD-2 in q = theta + pi/2 (docs/catalogue.md §3).
class PendulumObjective : public CountingObjective {
 public:
  PendulumObjective(const ControlBasis& basis, int substeps, double weight, Eigen::Vector2d x0,
                    Eigen::Vector2d target, double k = 1.0, double b = 1.0)
      : CountingObjective(basis.size()), basis_(basis), substeps_(substeps), weight_(weight),
        x0_(x0), target_(target), k_(k), b_(b) {}
  Eigen::VectorXd ApplyInverseGram(const Eigen::VectorXd& v) const override {
    return basis_.gram_llt.solve(v);
  }

 protected:
  bool Compute(const Eigen::VectorXd& c, double* cost, Eigen::VectorXd* gradient,
               std::string*) override {
    const int N = basis_.intervals();
    std::vector<double> q{x0_[0]}, v{x0_[1]}, dts, us;
    for (int k = 0; k < N; ++k) {
      const double dt = (basis_.nodes[k + 1] - basis_.nodes[k]) / substeps_;
      for (int j = 0; j < substeps_; ++j) {
        const double v1 = v.back() + dt * (-k_ * std::sin(q.back()) + b_ * c[k]);
        q.push_back(q.back() + dt * v1);
        v.push_back(v1);
        dts.push_back(dt);
      }
    }
    const Eigen::Vector2d miss(q.back() - target_[0], v.back() - target_[1]);
    *cost = 0.5 * c.dot(basis_.gram * c) + 0.5 * weight_ * miss.squaredNorm();
    if (!gradient) return true;
    *gradient = basis_.gram * c;
    double lq = weight_ * miss[0], lv = weight_ * miss[1];
    for (int n = static_cast<int>(dts.size()) - 1; n >= 0; --n) {
      const double dt = dts[n], cq = k_ * std::cos(q[n]);
      (*gradient)[n / substeps_] += b_ * (lq * dt * dt + lv * dt);
      const double lq_prev = lq * (1.0 - dt * dt * cq) - lv * dt * cq;
      const double lv_prev = lq * dt + lv;
      lq = lq_prev;
      lv = lv_prev;
    }
    return true;
  }

 private:
  ControlBasis basis_;
  int substeps_;
  double weight_;
  Eigen::Vector2d x0_, target_;
  double k_, b_;
};

// Wraps an objective and fails to evaluate ("integration failed") wherever measure(c) > limit,
// like a forward solve that breaks down for large controls.
class FailingObjective : public ocp::Objective {
 public:
  using Measure = std::function<double(const Eigen::VectorXd&)>;
  static double MaxAbs(const Eigen::VectorXd& c) { return c.lpNorm<Eigen::Infinity>(); }
  static double Mean(const Eigen::VectorXd& c) { return c.mean(); }

  FailingObjective(ocp::Objective* inner, double limit, Measure measure = MaxAbs)
      : inner_(inner), limit_(limit), measure_(std::move(measure)) {}
  int num_parameters() const override { return inner_->num_parameters(); }
  Eigen::VectorXd lower_bounds() const override { return inner_->lower_bounds(); }
  Eigen::VectorXd upper_bounds() const override { return inner_->upper_bounds(); }
  const ocp::EvaluationCounters& counters() const override { return inner_->counters(); }
  Eigen::VectorXd ApplyInverseGram(const Eigen::VectorXd& v) const override {
    return inner_->ApplyInverseGram(v);
  }
  bool Evaluate(const Eigen::VectorXd& c, double* cost, Eigen::VectorXd* gradient,
                std::string* error) override {
    if (measure_(c) > limit_) {
      ++failures;
      *error = "integration failed: measure " + std::to_string(measure_(c)) + " > " +
               std::to_string(limit_);
      return false;
    }
    return inner_->Evaluate(c, cost, gradient, error);
  }
  int failures = 0;

 private:
  ocp::Objective* inner_;
  double limit_;
  Measure measure_;
};

// Wraps an objective and perturbs J by a relative `level` and each entry of dJ/dc by
// level * gradient_scale of deterministic noise (a function of c, as the integration error of
// a real evaluation is; it does not vanish at the optimum), so that line searches and
// difference Hessians meet the inexactness of adjoint gradients.
class NoisyObjective : public ocp::Objective {
 public:
  NoisyObjective(ocp::Objective* inner, double level, double gradient_scale)
      : inner_(inner), level_(level), gradient_scale_(gradient_scale) {}
  int num_parameters() const override { return inner_->num_parameters(); }
  Eigen::VectorXd lower_bounds() const override { return inner_->lower_bounds(); }
  Eigen::VectorXd upper_bounds() const override { return inner_->upper_bounds(); }
  const ocp::EvaluationCounters& counters() const override { return inner_->counters(); }
  Eigen::VectorXd ApplyInverseGram(const Eigen::VectorXd& v) const override {
    return inner_->ApplyInverseGram(v);
  }
  bool Evaluate(const Eigen::VectorXd& c, double* cost, Eigen::VectorXd* gradient,
                std::string* error) override {
    if (!inner_->Evaluate(c, cost, gradient, error)) return false;
    std::size_t seed = 0;
    for (int i = 0; i < c.size(); ++i)
      seed ^= std::hash<double>()(c[i]) + 0x9e3779b97f4a7c15ULL + (seed << 6) + (seed >> 2);
    std::mt19937_64 random(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    *cost *= 1.0 + level_ * unit(random);
    if (gradient) {
      const double scale = level_ * gradient_scale_;
      for (int i = 0; i < gradient->size(); ++i) (*gradient)[i] += scale * unit(random);
    }
    return true;
  }

 private:
  ocp::Objective* inner_;
  double level_, gradient_scale_;
};

}  // namespace ocp_test
