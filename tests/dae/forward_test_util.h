// Shared by the forward-integration tests: run the descriptor integrator and the independent
// minimal-coordinate model (problems/minimal, CVODE at 1e-12) on the same grid and measure the
// differences. Header-only: each tests/dae/*_test.cc is its own binary.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "dae/control_function.h"
#include "dae/descriptor_model.h"
#include "dae/forward_integrator.h"
#include "problems/minimal/minimal_model.h"

namespace dae {
namespace testing {

using Signal = std::function<Eigen::VectorXd(double)>;

inline std::vector<double> Grid(double t0, double tf, int n) {
  std::vector<double> t(n + 1);
  for (int k = 0; k <= n; ++k) t[k] = t0 + (tf - t0) * k / n;
  t[n] = tf;
  return t;
}

inline IntegratorOptions Options(Formulation f, double rtol, double atol) {
  IntegratorOptions o;
  o.formulation = f;
  o.rtol = rtol;
  o.atol = atol;
  return o;
}

// Piecewise-constant control: value c[k] on [t[k], t[k+1]) (t[0] = t0 .. t[n] = tf), breakpoints
// t[1..n-1]. On segment k Eval returns c[k], also at the segment's end (one-sided limit).
class PiecewiseConstant : public ControlFunction {
 public:
  PiecewiseConstant(std::vector<double> t, std::vector<Eigen::VectorXd> c)
      : t_(std::move(t)), c_(std::move(c)) {}
  int nu() const override { return static_cast<int>(c_[0].size()); }
  std::vector<double> Breakpoints() const override {
    return std::vector<double>(t_.begin() + 1, t_.end() - 1);
  }
  void Eval(double, int segment, Eigen::VectorXd* u, Eigen::VectorXd* u_dot) const override {
    *u = c_[std::min<int>(segment, static_cast<int>(c_.size()) - 1)];
    if (u_dot) u_dot->setZero(u->size());
  }
  const std::vector<double>& times() const { return t_; }
  const Eigen::VectorXd& value(int k) const { return c_[k]; }

 private:
  std::vector<double> t_;
  std::vector<Eigen::VectorXd> c_;
};

// Differences between the descriptor trajectory and the minimal reference on the same grid.
struct Comparison {
  double max_theta_error = 0.0;     // over all bodies' theta, absolute
  double max_position_error = 0.0;  // over all q, absolute
  double max_lambda_error = 0.0;    // absolute
  double max_lambda = 0.0;          // max |lambda| of the reference
  double max_phi = 0.0, max_phi_dot = 0.0;
  double relative_lambda_error() const { return max_lambda_error / max_lambda; }
};

inline Comparison Compare(const problems::MinimalModel& mm, const Trajectory& tr,
                          const Eigen::MatrixXd& x_ref, const std::vector<Eigen::VectorXd>& u_ref) {
  Comparison c;
  for (size_t k = 0; k < tr.t.size(); ++k) {
    const Eigen::VectorXd x = x_ref.col(k);
    const Eigen::VectorXd q = mm.DescriptorPositions(x);
    const Eigen::VectorXd lambda = mm.ReactionForces(tr.t[k], x, u_ref[k]);
    for (int i = 2; i < q.size(); i += 3)
      c.max_theta_error = std::max(c.max_theta_error, std::abs(q[i] - tr.q(i, k)));
    c.max_position_error =
        std::max(c.max_position_error, (q - tr.q.col(k)).lpNorm<Eigen::Infinity>());
    c.max_lambda_error =
        std::max(c.max_lambda_error, (lambda - tr.lambda.col(k)).lpNorm<Eigen::Infinity>());
    c.max_lambda = std::max(c.max_lambda, lambda.lpNorm<Eigen::Infinity>());
    c.max_phi = std::max(c.max_phi, tr.phi_norm[k]);
    c.max_phi_dot = std::max(c.max_phi_dot, tr.phi_dot_norm[k]);
  }
  return c;
}

// Integrates the descriptor model from its own initial state and the minimal model from x0
// with the smooth control u, both sampled on `times`.
// The acceptance check shared by the pendulum and arm tests (task: theta and positions 1e-7
// absolute, lambda lambda_tol relative to max |lambda|, |Phi| < 1e-10, |Phi_q v| < 1e-8).
constexpr double kAcceptanceThetaTol = 1e-7;
constexpr double kAcceptancePhiTol = 1e-10;
constexpr double kAcceptancePhiDotTol = 1e-8;
inline void ExpectMatchesMinimalModel(const Comparison& cmp, double lambda_tol) {
  EXPECT_LT(cmp.max_theta_error, kAcceptanceThetaTol);
  EXPECT_LT(cmp.max_position_error, kAcceptanceThetaTol);
  EXPECT_LT(cmp.relative_lambda_error(), lambda_tol);
  EXPECT_LT(cmp.max_phi, kAcceptancePhiTol);
  EXPECT_LT(cmp.max_phi_dot, kAcceptancePhiDotTol);
}

inline Comparison RunSmooth(const DescriptorModel& model, const problems::MinimalModel& mm,
                            const Eigen::VectorXd& x0, const Signal& u, const Signal& u_dot,
                            const IntegratorOptions& options, const std::vector<double>& times,
                            Trajectory* tr = nullptr) {
  FunctionControl control(model.nu(), u, u_dot);
  ForwardIntegrator integrator(model, options);
  const ConsistentState s0 = integrator.MakeConsistent(
      times.front(), model.InitialPositions(), model.InitialVelocities(), control);
  Trajectory local;
  Trajectory* out = tr ? tr : &local;
  const IntegrationResult r =
      integrator.Solve(s0, times.back(), control, times, nullptr, out);
  EXPECT_EQ(r.status, IntegrationStatus::kSuccess) << r.message;
  const problems::MinimalSolution ref = problems::SimulateMinimal(mm, u, x0, times);
  EXPECT_TRUE(ref.ok);
  std::vector<Eigen::VectorXd> u_ref;
  for (double t : times) u_ref.push_back(u(t));
  return Compare(mm, *out, ref.x, u_ref);
}

// The minimal reference for a piecewise-constant control, integrated segment by segment (so that
// CVODE does not step across a jump either), sampled on `times`. At a breakpoint the value from
// the right (the new segment) is reported, as ForwardIntegrator does.
inline Eigen::MatrixXd SimulatePiecewise(const problems::MinimalModel& mm,
                                         const PiecewiseConstant& u, const Eigen::VectorXd& x0,
                                         const std::vector<double>& times,
                                         std::vector<Eigen::VectorXd>* u_ref) {
  const std::vector<double>& tk = u.times();
  Eigen::MatrixXd x(mm.nx(), times.size());
  u_ref->assign(times.size(), Eigen::VectorXd());
  Eigen::VectorXd state = x0;
  size_t next = 0;
  for (size_t k = 0; k + 1 < tk.size(); ++k) {
    const bool last = k + 2 == tk.size();
    std::vector<double> seg = {tk[k]};
    std::vector<size_t> cols;
    for (; next < times.size() && (times[next] < tk[k + 1] || (last && times[next] <= tk[k + 1]));
         ++next) {
      if (times[next] > tk[k]) seg.push_back(times[next]);
      cols.push_back(next);
    }
    seg.push_back(tk[k + 1]);
    const Eigen::VectorXd c = u.value(static_cast<int>(k));
    const problems::MinimalSolution s =
        problems::SimulateMinimal(mm, [c](double) { return c; }, state, seg);
    EXPECT_TRUE(s.ok);
    for (size_t j = 0; j < cols.size(); ++j) {
      // times[cols[j]] is seg[0] (== tk[k]) or the next entries in order.
      const double t = times[cols[j]];
      const auto it = std::find(seg.begin(), seg.end(), t);
      x.col(cols[j]) = s.x.col(it - seg.begin());
      (*u_ref)[cols[j]] = c;
    }
    state = s.x.col(seg.size() - 1);
  }
  return x;
}

}  // namespace testing
}  // namespace dae
