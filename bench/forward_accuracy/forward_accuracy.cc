// Forward accuracy of the descriptor integration against the minimal-coordinate models
// (CVODE at rtol 1e-13): max theta error, max lambda error relative to max |lambda|, constraint
// drift, steps and failures, for both formulations with their default settings (atol = rtol/100).
// Prints a Markdown table: bench/results/forward_accuracy.md (docs/benchmarks.md §2).
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "testing/catalogue_models.h"
#include "dae/forward_integrator.h"
#include "problems/minimal/minimal_chain.h"
#include "problems/minimal/minimal_pendulum.h"
#include "problems/minimal/minimal_two_link_arm.h"

namespace {

using Signal = std::function<Eigen::VectorXd(double)>;

struct Case {
  std::string name;
  dae::DescriptorModel model;
  const problems::MinimalModel* minimal;
  Eigen::VectorXd x0;
  Signal u, u_dot;
};

struct Errors {
  bool ok = false;
  double theta = 0, lambda_rel = 0, phi = 0, phi_dot = 0;
  long steps = 0;
  std::string message;
};

Errors Run(Case& c, const dae::IntegratorOptions& options) {
  std::vector<double> ts;
  for (int k = 0; k <= 100; ++k) ts.push_back(0.01 * k);
  const auto ref = problems::SimulateMinimal(*c.minimal, c.u, c.x0, ts, 1e-13, 1e-15);
  dae::FunctionControl u(c.model.nu(), c.u, c.u_dot);
  dae::ForwardIntegrator integrator(c.model, options);
  const auto x0 = integrator.MakeConsistent(0.0, c.model.InitialPositions(),
                                            c.model.InitialVelocities(), u);
  dae::Trajectory tr;
  const auto result = integrator.Solve(x0, 1.0, u, ts, nullptr, &tr);
  Errors e;
  if (result.status != dae::IntegrationStatus::kSuccess) {
    e.message = result.message;
    return e;
  }
  e.ok = true;
  double lambda_max = 0;
  for (size_t k = 0; k < ts.size(); ++k) {
    const Eigen::VectorXd q = c.minimal->DescriptorPositions(ref.x.col(k));
    const Eigen::VectorXd lambda = c.minimal->ReactionForces(ts[k], ref.x.col(k), c.u(ts[k]));
    for (int i = 2; i < q.size(); i += 3) e.theta = std::max(e.theta, std::abs(q[i] - tr.q(i, k)));
    e.lambda_rel = std::max(e.lambda_rel, (lambda - tr.lambda.col(k)).cwiseAbs().maxCoeff());
    lambda_max = std::max(lambda_max, lambda.cwiseAbs().maxCoeff());
    e.phi = std::max(e.phi, tr.phi_norm[k]);
    e.phi_dot = std::max(e.phi_dot, tr.phi_dot_norm[k]);
  }
  e.lambda_rel /= lambda_max;
  e.steps = tr.stats.steps;
  return e;
}

Eigen::VectorXd Vec(std::initializer_list<double> v) {
  Eigen::VectorXd x(v.size());
  int i = 0;
  for (double a : v) x[i++] = a;
  return x;
}

}  // namespace

int main() {
  problems::MinimalPendulum pendulum(10, 1);
  problems::MinimalTwoLinkArm arm;
  problems::MinimalChain chain4(4);
  const Signal zero1 = [](double) { return Eigen::VectorXd::Zero(1); };
  const Signal zero2 = [](double) { return Eigen::VectorXd::Zero(2); };
  const Signal zero4 = [](double) { return Eigen::VectorXd::Zero(4); };
  Eigen::VectorXd chain_x0 = Eigen::VectorXd::Zero(8);
  chain_x0.head(4).setConstant(-M_PI / 2 + 0.3);
  std::vector<Case> cases;
  cases.push_back({"PD-2a u=0", dae::MakePendulum(10, 1, -0.5236, 1), &pendulum,
                   Vec({-0.5236, 1.0}), zero1, zero1});
  cases.push_back({"PD-2a u=5sin3t", dae::MakePendulum(10, 1, -0.5236, 1), &pendulum,
                   Vec({-0.5236, 1.0}), [](double t) { return Vec({5 * std::sin(3 * t)}); },
                   [](double t) { return Vec({15 * std::cos(3 * t)}); }});
  cases.push_back({"MP-3a u=0", dae::MakeTwoLinkArm(1, 0.5, 1, 0.5, -M_PI / 3, -M_PI / 6), &arm,
                   Vec({-M_PI / 3, -M_PI / 6, 0, 0}), zero2, zero2});
  cases.push_back({"MP-3a torque", dae::MakeTwoLinkArm(1, 0.5, 1, 0.5, -M_PI / 3, -M_PI / 6),
                   &arm, Vec({-M_PI / 3, -M_PI / 6, 0, 0}),
                   [](double t) { return Vec({2 * std::sin(2 * t), std::cos(3 * t)}); },
                   [](double t) { return Vec({4 * std::cos(2 * t), -3 * std::sin(3 * t)}); }});
  cases.push_back({"CH-4 u=0", dae::MakeChain(4), &chain4, chain_x0, zero4, zero4});

  std::printf("| formulation | rtol | case | max theta error | max lambda error / max|lambda| "
              "| max |Phi| | max |Phi_q v| | steps |\n|---|---|---|---|---|---|---|---|\n");
  for (auto formulation : {dae::Formulation::kGGL, dae::Formulation::kIndex3}) {
    for (double rtol : {1e-6, 1e-8, 1e-9, 1e-10, 1e-12}) {  // 1e-9: the default
      for (auto& c : cases) {
        dae::IntegratorOptions options;
        options.formulation = formulation;
        options.rtol = rtol;
        options.atol = rtol / 100;
        const Errors e = Run(c, options);
        if (e.ok) {
          std::printf("| %s | %.0e | %s | %.1e | %.1e | %.1e | %.1e | %ld |\n",
                      dae::FormulationName(formulation), rtol, c.name.c_str(), e.theta,
                      e.lambda_rel, e.phi, e.phi_dot, e.steps);
        } else {
          std::printf("| %s | %.0e | %s | failed: %s | | | | |\n", dae::FormulationName(formulation),
                      rtol, c.name.c_str(), e.message.substr(0, 120).c_str());
        }
      }
    }
  }
  return 0;
}
