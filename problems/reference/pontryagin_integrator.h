// CVODES integration of the state-costate system y' = G(y) of a PontryaginSystem over one
// shooting interval, with (optionally) the forward sensitivities Phi = dy(t1)/dy(t0) (CVODES
// forward sensitivity analysis, the sensitivity right-hand side and the Newton Jacobian both
// exact from the system's dG/dy), the quadrature int r/2 dt, and samples at given times.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "problems/reference/pontryagin_system.h"

namespace problems {

struct PontryaginIntegratorOptions {
  double rtol = 1e-12;
  double atol = 1e-12;
  bool adams = true;                    // Adams-Moulton (order <= 12) or BDF (order <= 5)
  bool sensitivity_error_control = true;  // sensitivities in the local error test
  // Per interval: a converging shooting iterate needs a few hundred steps at most; a trial
  // that needs far more is diverging and is cut off early.
  long max_steps = 5000;
  // Any |y_i| above this stops the integration as failed (a diverging trial of the shooting).
  double divergence_bound = 1e6;
};

struct PontryaginIntegratorStats {
  long integrations = 0;
  long steps = 0;
  long rhs_evals = 0;
  long jacobian_evals = 0;  // dG/dy evaluations (Newton matrix and sensitivity right-hand side)
};

class PontryaginIntegrator {
 public:
  PontryaginIntegrator(const PontryaginSystem& system, const PontryaginIntegratorOptions& options);
  ~PontryaginIntegrator();
  PontryaginIntegrator(const PontryaginIntegrator&) = delete;
  PontryaginIntegrator& operator=(const PontryaginIntegrator&) = delete;

  // Integrates from y(t0) = y0 to t1 > t0. Fills y1; phi (2nx x 2nx) if non-null; quad = the
  // integral of r/2 if non-null; samples.col(k) = y(sample_times[k]) if sample_times is non-null
  // (times within [t0, t1], nondecreasing). Returns false if CVODES fails (outputs undefined).
  bool Integrate(double t0, double t1, const Eigen::VectorXd& y0, Eigen::VectorXd* y1,
                 Eigen::MatrixXd* phi, double* quad,
                 const std::vector<double>* sample_times = nullptr,
                 Eigen::MatrixXd* samples = nullptr);

  const PontryaginIntegratorStats& stats() const { return stats_; }

  struct Impl;  // CVODES memory and callbacks (pontryagin_integrator.cc)

 private:
  Impl* impl_;
  PontryaginIntegratorStats stats_;
};

}  // namespace problems
