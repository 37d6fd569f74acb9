// The lifted transcription of an ocp::Problem (docs/lifted-transcription.md §2): direct
// collocation of the descriptor DAE in its stabilised index-2 form (GGL, as the forward
// integrator's default)
//
//     q' = v - Phi_q^T mu,   M v' = Phi_q^T lambda + f(q, v, u),   Phi(q) = 0,   Phi_q v = 0,
//
// (the residual of docs/design.md §2.1, so that its multipliers estimate the adjoint a) with
// the 3-stage Radau IIA rule on a mesh that refines the control grid. The unknowns are
// (q, v, lambda, mu) at every stage of every mesh interval (the last stage is the next mesh
// node; the first node is the consistent initial state, fixed) and the problem's own control
// coefficients c, so u at a stage is the parameterisation's u(t) there and the solution is a
// control of the same space the shooting path optimises over. At each stage (rows in this
// order, per stage):
//
//     R_q = (1/h) sum_k D_jk q_k - v_j + Phi_q^T mu_j                      (nq)
//     R_v = M (1/h) sum_k D_jk v_k - Phi_q^T lambda_j - f(q_j, v_j, u_j)   (nq)
//     R_p = Phi(q_j),   R_w = Phi_q(q_j) v_j                               (nlambda each)
//
// J = h(q_N, v_N) + w_T (tf - t0) + sum_i h_i sum_j b_j g(q_ij, v_ij, lambda_ij, u_ij) (the
// running cost by the rule's quadrature). After the stage rows, one row per terminal constraint
// of the problem, lower_k <= g_k(q_N, v_N) <= upper_k; per path constraint one row at t0 (g of
// the fixed initial state, u(t0) and the augmented system's lambda there) and one at every stage
// point (g of the stage's unknowns); per integral constraint one row, its integrand by the
// rule's quadrature (docs/lifted-transcription.md §9). With a
// free final time, tf is the last unknown: the mesh is fixed in s = (t - t0) / (tf - t0) and
// every h_i scales with tf - t0 (the control's grid does too, so its basis values at the stages
// do not change). First derivatives from the elements' Jacobians and Hessians, second
// derivatives from their AddThirdOrder / AddSecondOrder, all exact; the patterns are the
// elements' local blocks, so the size of everything grows linearly with the mesh.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "dae/forward_integrator.h"
#include "ocp/collocation/collocation_mesh.h"
#include "optim/sparse_nlp.h"
#include "ocp/collocation/triplet_assembler.h"
#include "ocp/problem/problem.h"

namespace ocp {
namespace collocation {

// A free final time: tf an unknown within [lower, upper] (problem.tf: its start, the mesh's).
struct FreeFinalTime {
  bool free = false;
  double lower = 0.0, upper = 0.0;
};

class CollocationNlp : public optim::SparseNlp {
 public:
  // problem: validated; x0: its consistent initial state (q, v at t0).
  CollocationNlp(const Problem& problem, CollocationMesh mesh, const dae::ConsistentState& x0,
                 FreeFinalTime free_tf = {});
  ~CollocationNlp() override;

  // ---- layout ----
  const CollocationMesh& mesh() const { return mesh_; }
  int num_points() const { return 3 * mesh_.size(); }  // stage points, in time order
  int stage_size() const { return 2 * nq_ + 2 * nl_; }
  int q_index(int point) const { return point * stage_size(); }
  int v_index(int point) const { return q_index(point) + nq_; }
  int lambda_index(int point) const { return q_index(point) + 2 * nq_; }
  int mu_index(int point) const { return q_index(point) + 2 * nq_ + nl_; }
  int control_index() const { return num_points() * stage_size(); }
  // The final time's unknown (free_final_time() only).
  int tf_index() const { return control_index() + nc_; }
  bool free_final_time() const { return free_tf_.free; }
  // The row of terminal constraint k (after every stage's rows).
  int terminal_row(int k) const { return num_points() * stage_size() + k; }
  int num_terminal_rows() const { return nt_; }
  // The rows of path constraint k: point -1 is t0, 0 .. num_points() - 1 the stage points.
  int path_row(int k, int point) const { return terminal_row(nt_) + k * (num_points() + 1) + point + 1; }
  int integral_row(int k) const { return path_row(np_, -1) + k; }
  // tf at x (the problem's when it is fixed) and the length of mesh interval i there.
  double FinalTime(const Eigen::VectorXd& x) const;
  double Step(const Eigen::VectorXd& x, int interval) const;
  // Rows of stage point s: R_q at s * stage_size(), R_v + nq, R_p + 2 nq, R_w + 2 nq + nlambda.
  int row_index(int point) const { return point * stage_size(); }

  // x from states at the stage points (columns, nq / nq / nlambda x num_points(); mu = 0) and c
  // (and tf = the problem's).
  Eigen::VectorXd Pack(const Eigen::MatrixXd& q, const Eigen::MatrixXd& v,
                       const Eigen::MatrixXd& lambda, const Eigen::VectorXd& c) const;
  Eigen::VectorXd Coefficients(const Eigen::VectorXd& x) const;
  void set_starting_point(const Eigen::VectorXd& x) { start_ = x; }
  // The residual (R_q, R_v) of the collocated dynamics at tau = s in [0, 1] of mesh interval
  // `interval`: q, v the interval's cubic, lambda, mu the quadratic through its stages, u the
  // control there (collocation_nlp_defect.cc). Zero at the stages; between them it is the
  // local defect that the mesh refinement weighs (mesh_refinement.h).
  Eigen::VectorXd Defect(const Eigen::VectorXd& x, int interval, double s) const;
  // The running and terminal parts of the NLP's J at x.
  double RunningCost(const Eigen::VectorXd& x) const;
  double TerminalCost(const Eigen::VectorXd& x) const;

  // ---- SparseNlp ----
  int num_variables() const override { return tf_index() + (free_tf_.free ? 1 : 0); }
  int num_constraints() const override { return integral_row(ni_); }
  void Bounds(Eigen::VectorXd* x_lower, Eigen::VectorXd* x_upper, Eigen::VectorXd* g_lower,
              Eigen::VectorXd* g_upper) const override;
  Eigen::VectorXd StartingPoint() const override { return start_; }
  double Objective(const Eigen::VectorXd& x) override;
  void ObjectiveGradient(const Eigen::VectorXd& x, Eigen::VectorXd* gradient) override;
  void Constraints(const Eigen::VectorXd& x, Eigen::VectorXd* g) override;
  const std::vector<int>& JacobianRows() const override { return jacobian_.rows(); }
  const std::vector<int>& JacobianCols() const override { return jacobian_.cols(); }
  void JacobianValues(const Eigen::VectorXd& x, double* values) override;
  const std::vector<int>& HessianRows() const override { return hessian_.rows(); }
  const std::vector<int>& HessianCols() const override { return hessian_.cols(); }
  void HessianValues(const Eigen::VectorXd& x, double sigma, const Eigen::VectorXd& y,
                     double* values) override;

 private:
  struct Stage;     // one stage point's element evaluations
  struct Elements;  // global indices of every element's local coordinates
  void Evaluate(const Eigen::VectorXd& x, int point, Stage* stage) const;
  void EvaluateAt(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& lambda,
                  const Eigen::VectorXd& mu, const Eigen::VectorXd& u, Stage* stage) const;
  // R_q, R_v of a stage evaluated at (q, v, lambda, mu, u) with the state derivatives dq, dv.
  void Dynamics(const Stage& stage, const Eigen::VectorXd& dq, const Eigen::VectorXd& dv,
                Eigen::VectorXd* rq, Eigen::VectorXd* rv) const;
  // q, v at point k (0: the interval's first node, 1..3: its stages) of a mesh interval.
  Eigen::VectorXd NodeQ(const Eigen::VectorXd& x, int interval, int k) const;
  Eigen::VectorXd NodeV(const Eigen::VectorXd& x, int interval, int k) const;
  Eigen::VectorXd ControlAt(const Eigen::VectorXd& x, int point) const;
  void EmitJacobian(const Eigen::VectorXd& x);
  void EmitStageJacobian(int point, const Stage& stage, double ratio);
  // d(R_q, R_v)/dtf of a stage (free tf): the state derivatives scale with 1 / (tf - t0).
  void EmitTimeJacobian(const Eigen::VectorXd& x, int point);
  void EmitTerminalJacobian(const Eigen::VectorXd& x);
  void EmitTimeHessian(const Eigen::VectorXd& x, int point, double sigma, const Eigen::VectorXd& y);
  void EmitTerminalHessian(const Eigen::VectorXd& x, const Eigen::VectorXd& y);
  // ---- path and integral rows (collocation_nlp_functionals.cc) ----
  // A row's function of its point's local variables z = (q, v, lambda, u) (at t0: z = u), with
  // its gradient when non-null; and where each local variable sits in x (the control's entries
  // through the basis values at the point).
  using LocalMap = std::vector<std::vector<std::pair<int, double>>>;
  double Functional(int f, int point, const Eigen::VectorXd& x, const Eigen::VectorXd& z,
                    Eigen::VectorXd* gradient);
  Eigen::VectorXd LocalPoint(const Eigen::VectorXd& x, int point) const;
  LocalMap PointMap(int point) const;
  double PointTime(const Eigen::VectorXd& x, int point) const;
  void FunctionalValues(const Eigen::VectorXd& x, Eigen::VectorXd* g);
  void EmitFunctionalJacobian(const Eigen::VectorXd& x);
  void EmitFunctionalHessian(const Eigen::VectorXd& x, const Eigen::VectorXd& y);
  // The state derivatives (1/h) sum_k D_jk x_k of a stage point at x.
  void StageRates(const Eigen::VectorXd& x, int point, Eigen::VectorXd* dq,
                  Eigen::VectorXd* dv) const;
  void EmitHessian(const Eigen::VectorXd& x, double sigma, const Eigen::VectorXd& y);
  void EmitStageHessian(int point, const Stage& stage, double sigma, const Eigen::VectorXd& y,
                        double ratio);
  void EmitCostHessian(int point, double weight);

  const Problem& problem_;
  const dae::DescriptorModel& model_;
  CollocationMesh mesh_;
  ControlParameterization control_;
  CostFunctional cost_;
  Eigen::VectorXd q0_, v0_;
  int nq_, nl_, nu_, nc_;
  int nt_;  // terminal constraint rows
  int np_, ni_;  // path and integral constraints
  // lambda at t0 (the augmented system's, for the path rows there) = lambda0_ + lambda_u_ u:
  // affine in u, since the forces are.
  Eigen::VectorXd lambda0_;
  Eigen::MatrixXd lambda_u_;
  std::array<double, kMaxActiveBasis> initial_basis_{};
  FreeFinalTime free_tf_;
  double horizon_;  // the problem's tf - t0: the mesh's
  std::unique_ptr<Elements> elements_;
  // Per stage point: the control interval's first basis index and the basis values there.
  std::vector<int> first_basis_;
  std::vector<std::array<double, kMaxActiveBasis>> basis_;
  Eigen::VectorXd start_;
  TripletAssembler jacobian_{false}, hessian_{true};
};

}  // namespace collocation
}  // namespace ocp
