#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace dae {

struct IntegratorStats {
  long steps = 0;
  long residual_evals = 0;
  long jacobian_evals = 0;   // Newton-matrix assemblies
  long factorizations = 0;   // linear-solver setups
  long nonlinear_iters = 0;
  long error_test_fails = 0;
  long nonlinear_conv_fails = 0;
  void Add(const IntegratorStats& o);
};

// The forward solution sampled on the output grid. Columns are time points.
struct Trajectory {
  std::vector<double> t;
  Eigen::MatrixXd u;       // nu x nt
  Eigen::MatrixXd q;       // nq x nt
  Eigen::MatrixXd v;       // nq x nt
  Eigen::MatrixXd lambda;  // nlambda x nt (force exerted on body i, see constraint.h)
  Eigen::VectorXd phi_norm;     // max |Phi(q)| at each output time
  Eigen::VectorXd phi_dot_norm; // max |Phi_q v| at each output time
  std::vector<double> quadratures;  // integrals of the QuadratureIntegrand over [t0, tf]
  IntegratorStats stats;
  // The largest |Phi| and |Phi_q v| over the output grid (0 where neither was sampled).
  double MaxConstraintViolation() const;
};

}  // namespace dae
