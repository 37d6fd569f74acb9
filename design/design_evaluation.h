// A mechanism design evaluated at one b: the analyses over the input grid, the values of
// functionals, and their exact gradients d psi / d b by the adjoint method (docs/mechanism-design.md
// §1.5). With U = (q, q', q'', lambda) at a grid point and R(U, b) = 0 its four state
// equations (design/state_equations.h),
//
//   d psi / d b = psi_b - eta^T R_b,     R_U^T eta = psi_U^T.
//
// R_U is block lower triangular with Phi_q (position, velocity, acceleration rows) and -Phi_q^T
// (force rows) on the diagonal, so the adjoint runs through the equations in reverse order, four
// solves with the LU of Phi_q that the analysis factorised: eta_4 (forces), eta_3
// (accelerations), eta_2 (velocities), eta_1 (positions). The off-diagonal blocks of R_U (the
// second and third derivatives of Phi in q, the dependence of the forces on q) and R_b come from
// dual numbers, once per grid point and shared by every functional.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "design/analysis.h"
#include "design/functional.h"
#include "design/mechanism.h"

namespace design {

// The input grid, its rates and quadrature weights.
struct InputGrid {
  std::vector<double> alphas;
  InputRates rates;
  Eigen::VectorXd weights;  // quadrature weights for integrals over alpha
  bool periodic = false;

  // `points` equally spaced values. Non-periodic: end points included, trapezoid weights (h/2 at
  // the ends). Periodic: [a0, a1) with a1 - a0 one period, equal weights h (the periodic
  // trapezoid rule, spectrally accurate for smooth periodic integrands).
  static InputGrid Uniform(double a0, double a1, int points, bool periodic);
  double range() const;  // a1 - a0
};

class DesignEvaluation {
 public:
  // Builds the data at b and analyses the grid. Throws common::InputError (data) and
  // AssemblyError (a grid point that cannot be assembled).
  DesignEvaluation(const MechanismDefinition& mechanism, const InputGrid& grid,
                   const Eigen::VectorXd& b, const AnalysisOptions& options = {},
                   const Eigen::VectorXd& q_start = Eigen::VectorXd());

  const MechanismData<double>& data() const { return data_; }
  const MechanismAnalysis& analysis() const { return analysis_; }
  const Eigen::VectorXd& b() const { return b_; }
  const InputGrid& grid() const { return grid_; }

  // h at every grid point (grid-point and integral functionals).
  Eigen::VectorXd PointValues(const Functional& f) const;
  // The value of an integral or design functional (std::invalid_argument for a grid-point one).
  double Value(const Functional& f) const;
  // d psi_j / d b of a grid-point functional at grid point j (one adjoint solve).
  Eigen::VectorXd PointGradient(const Functional& f, int j);
  // d psi / d b of an integral (one adjoint solve per grid point) or design functional.
  Eigen::VectorXd Gradient(const Functional& f);

  int adjoint_solves() const { return adjoint_solves_; }

 private:
  struct PointJacobians {
    bool ready = false;
    Eigen::MatrixXd r_u;  // 4n x 4n
    Eigen::MatrixXd r_b;  // 4n x nb
  };
  const PointJacobians& Jacobians(int j);
  // psi_U (4n) and psi_b (nb) of h at grid point j.
  void PointPartials(const Functional& f, int j, Eigen::VectorXd* psi_u, Eigen::VectorXd* psi_b);
  Eigen::VectorXd Adjoint(int j, const Eigen::VectorXd& psi_u);
  // The data built with b seeded in direction k (built once per design).
  const MechanismData<Dual>& SeededData(int k);
  const Eigen::VectorXd& WeightsOf(const Functional& f) const;

  MechanismDefinition mechanism_;
  InputGrid grid_;
  Eigen::VectorXd b_;
  MechanismData<double> data_;
  MechanismAnalysis analysis_;
  std::vector<PointJacobians> jacobians_;
  std::vector<std::unique_ptr<MechanismData<Dual>>> seeded_;
  int adjoint_solves_ = 0;
};

}  // namespace design
