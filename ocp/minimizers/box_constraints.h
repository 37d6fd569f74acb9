// The box l <= c <= u on the control coefficients, as the optimisers use it: projection, the
// longest feasible step, and the two active sets of a projected (two-metric) method.
//
//  - binding set B(c, g): c_i at a bound with the gradient pushing out of the box
//    (c_i = l_i and g_i > 0, or c_i = u_i and g_i < 0). g_F = g with B zeroed vanishes exactly
//    at a KKT point, which makes sqrt(g_F^T G^-1 g_F) the stationarity norm of every solver.
//  - epsilon-active set A(c, g): as B, but within epsilon_i of the bound (Bertsekas' projected
//    Newton), epsilon_i = min(1e-3 * scale_i, |c_i - P(c - G^-1 g)_i|). Holding A at its bounds
//    and taking a (quasi-)Newton step in the remaining free subspace gives a descent direction
//    and identifies the active set in finitely many iterations.
#pragma once

#include <Eigen/Core>

namespace ocp {

class BoxConstraints {
 public:
  BoxConstraints(Eigen::VectorXd lower, Eigen::VectorXd upper);

  int size() const { return static_cast<int>(lower_.size()); }
  bool bounded() const { return bounded_; }  // some bound is finite
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }

  Eigen::VectorXd Project(const Eigen::VectorXd& c) const;
  // The largest t >= 0 with c + t d inside the box (+inf when no bound is met).
  double MaxFeasibleStep(const Eigen::VectorXd& c, const Eigen::VectorXd& d) const;

  // 1 where free, 0 on the binding set B(c, g).
  Eigen::VectorXd FreeMask(const Eigen::VectorXd& c, const Eigen::VectorXd& g) const;
  // 1 where free, 0 on the epsilon-active set A(c, g); metric_gradient = G^-1 g.
  Eigen::VectorXd EpsilonFreeMask(const Eigen::VectorXd& c, const Eigen::VectorXd& g,
                                  const Eigen::VectorXd& metric_gradient) const;
  // Completes a free-subspace direction d (zero where free_mask is 0): the epsilon-active
  // components move onto their bound at t = 1, and components sitting at a bound with d
  // pointing out are zeroed (the projection would hold them anyway), so every breakpoint of
  // c + t d is > 0 and g^T d only decreases.
  void CompleteDirection(const Eigen::VectorXd& c, const Eigen::VectorXd& g,
                         const Eigen::VectorXd& free_mask, Eigen::VectorXd* d) const;

 private:
  Eigen::VectorXd lower_, upper_;
  bool bounded_ = false;
};

}  // namespace ocp
