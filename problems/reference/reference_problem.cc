#include "problems/reference/reference_problem.h"

#include <cmath>

#include "common/input_error.h"
#include "problems/minimal/minimal_chain.h"
#include "problems/minimal/minimal_pendulum.h"
#include "problems/minimal/minimal_sliding_masses.h"
#include "problems/minimal/minimal_two_link_arm.h"

namespace problems {

ReferenceProblem ReferenceProblem::Catalogue(const std::string& id) {
  ReferenceProblem p;
  p.id = id;
  p.tf = 1.0;
  if (id == "SM-1a" || id == "SM-1b" || id == "SM-1c") {
    p.family = ProblemFamily::kSlidingMasses;
    if (id == "SM-1c") {
      p.sm = {0.5, 1.0, 0.5, 10.0};
      p.x0 = Eigen::Vector2d(1.0, 0.0);
    } else {
      p.x0 = Eigen::Vector2d(1.0, 2.0);
    }
    p.lambda_weight = id == "SM-1a" ? 0.0 : 1.0;
  } else if (id == "PD-2a" || id == "PD-2b") {
    p.family = ProblemFamily::kPendulum;
    p.x0 = Eigen::Vector2d(-0.5236, 1.0);
    p.theta_target = Eigen::VectorXd::Constant(1, -1.57);
    if (id == "PD-2b") {
      p.lambda_weight = 1.0;
      p.alpha = p.beta = 100.0;
    }
  } else if (id == "MP-3a" || id == "MP-3b") {
    p.family = ProblemFamily::kTwoLinkArm;
    p.x0 = Eigen::Vector4d(-M_PI / 3.0, -M_PI / 6.0, 0.0, 0.0);
    p.theta_target = Eigen::Vector2d::Zero();
    if (id == "MP-3b") {
      p.lambda_weight = 0.1;
      p.alpha = p.beta = 100.0;
    }
  } else if (id.rfind("CH-", 0) == 0) {
    int n = 0;
    try {
      n = std::stoi(id.substr(3));
    } catch (...) {
      n = 0;
    }
    if (n < 1 || n > 8 || id != "CH-" + std::to_string(n))
      throw common::InputError("ReferenceProblem", "unknown catalogue id '" + id +
                                                    "' (CH-N needs 1 <= N <= 8)");
    p.family = ProblemFamily::kChain;
    p.ch.links = n;
    p.x0 = Eigen::VectorXd::Zero(2 * n);
    p.x0.head(n).setConstant(-M_PI / 2.0 + 0.3);
    p.theta_target = Eigen::VectorXd::Constant(n, -M_PI / 2.0);
    p.lambda_weight = 0.01;
    p.alpha = p.beta = 100.0;
  } else {
    throw common::InputError("ReferenceProblem", "unknown catalogue id '" + id + "'");
  }
  return p;
}

std::unique_ptr<MinimalModel> ReferenceProblem::MakeModel() const {
  switch (family) {
    case ProblemFamily::kSlidingMasses:
      return std::make_unique<MinimalSlidingMasses>(sm.m1, sm.k1, sm.m2, sm.k2, gravity);
    case ProblemFamily::kPendulum:
      return std::make_unique<MinimalPendulum>(pd.mass, pd.half_length, gravity);
    case ProblemFamily::kTwoLinkArm:
      return std::make_unique<MinimalTwoLinkArm>(mp.m1, mp.l1, mp.m2, mp.l2, gravity);
    case ProblemFamily::kChain:
      return std::make_unique<MinimalChain>(ch.links, ch.mass, ch.half_length, gravity);
  }
  throw common::InputError("ReferenceProblem " + id, "unknown family");
}

PontryaginCost ReferenceProblem::MakeCost(const MinimalModel& model, double terminal_scale,
                                          double lambda_scale) const {
  const std::string where = "ReferenceProblem " + id;
  const int nq = model.nq(), nl = model.nlambda(), n = model.nx() / 2;
  if (x0.size() != model.nx())
    throw common::InputError(where, "x0 has size " + std::to_string(x0.size()) + ", expected " +
                                     std::to_string(model.nx()));
  if (!(control_weight > 0.0)) throw common::InputError(where, "control_weight must be positive");
  if (!(lambda_weight >= 0.0) || !(alpha >= 0.0) || !(beta >= 0.0))
    throw common::InputError(where, "lambda_weight, alpha and beta must be non-negative");
  if (!(tf > 0.0)) throw common::InputError(where, "tf must be positive");

  PontryaginCost c;
  c.control_weight = Eigen::VectorXd::Constant(model.nu(), control_weight);
  c.lambda_weight = Eigen::VectorXd::Zero(nl);
  if (family == ProblemFamily::kSlidingMasses)
    c.lambda_weight[MinimalSlidingMasses::kTieIndex] = lambda_scale * lambda_weight;
  else
    c.lambda_weight.setConstant(lambda_scale * lambda_weight);

  c.q_weight = Eigen::VectorXd::Zero(nq);
  c.v_weight = Eigen::VectorXd::Zero(nq);
  c.q_target = Eigen::VectorXd::Zero(nq);
  c.v_target = Eigen::VectorXd::Zero(nq);
  if (family != ProblemFamily::kSlidingMasses && (alpha > 0.0 || beta > 0.0)) {
    if (theta_target.size() != n)
      throw common::InputError(where, "theta_target has size " +
                                       std::to_string(theta_target.size()) + ", expected " +
                                       std::to_string(n));
    Eigen::VectorXd xd = Eigen::VectorXd::Zero(2 * n);
    xd.head(n) = theta_target;
    c.q_target = model.DescriptorPositions(xd);
    for (int i = 0; i < nq; ++i) {
      // CH penalises the link angles only (every third descriptor coordinate).
      const bool counted = family != ProblemFamily::kChain || i % 3 == 2;
      if (!counted) continue;
      c.q_weight[i] = terminal_scale * alpha;
      c.v_weight[i] = terminal_scale * beta;
    }
  }
  return c;
}

}  // namespace problems
