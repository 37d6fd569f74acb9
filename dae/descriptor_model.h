// DescriptorModel: a planar multibody system in Cartesian coordinates, the index-3 DAE
//
//     M q'' - Phi_q(q)^T lambda = f(q, q', u) = f_passive(q, q') + B u + M g_vec
//     Phi(q) = 0
//
// (Suh eq. 2.10). q stacks [x_i, y_i, theta_i] of every body (nq = 3 * bodies), M = diag(m_i,
// m_i, I_i) is constant, lambda stacks the multipliers of every constraint element in the order
// they were added, u the control inputs. B is constant: an input is a force along x or y at a
// body's centre of mass or a torque on a body (optionally with the reaction on a second body).
//
// The model holds data only; evaluations write into a ModelData workspace (one per thread):
// Calc() for values, CalcDerivatives() for every sparse Jacobian block the forward and the
// adjoint Newton matrices are assembled from. Sparsity patterns are fixed at Finalize().
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "dae/body.h"
#include "dae/constraint.h"
#include "dae/force_element.h"

namespace dae {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

enum class InputKind { kForceX, kForceY, kTorque };

struct Input {
  std::string name;        // e.g. "u" or "shoulder"
  InputKind kind = InputKind::kTorque;
  int body = kGround;      // body the input acts on (must be a body)
  int reaction_body = kGround;  // optional: receives the opposite force/torque
};

struct ModelData {
  // Calc():
  Eigen::VectorXd phi;  // nlambda
  Eigen::VectorXd f;    // nq: all applied forces, f_passive + B u + gravity
  // CalcDerivatives() (also fills the values above):
  SparseMatrix phi_q;          // nlambda x nq
  SparseMatrix phiT_lambda_q;  // nq x nq:      d/dq (Phi_q^T lambda), lambda as given
  SparseMatrix phi_q_v_q;      // nlambda x nq: d/dq (Phi_q v)   (= Phidot_q, docs/design.md §4.2)
  SparseMatrix f_q;            // nq x nq
  SparseMatrix f_v;            // nq x nq
  // Workspace owned by the model's implementation.
  std::vector<ConstraintData> constraint_data;
  std::vector<ForceData> force_data;
  // Local coordinates/velocities gathered for each element (sized by CreateData, no allocation
  // per call).
  std::vector<Eigen::VectorXd> constraint_q, constraint_v, force_q, force_v;
};

class DescriptorModel {
 public:
  DescriptorModel();
  ~DescriptorModel();
  DescriptorModel(DescriptorModel&&) noexcept;
  DescriptorModel& operator=(DescriptorModel&&) noexcept;

  // ---- building (throws common::InputError naming the body/joint on invalid data) ----
  int AddBody(const Body& body);  // returns the body index
  void AddConstraint(std::unique_ptr<Constraint> constraint);
  void AddForceElement(std::unique_ptr<ForceElement> force);
  int AddInput(const Input& input);  // returns the input index
  void SetGravity(const Eigen::Vector2d& g);  // default (0, -9.81)
  // Checks the model (names unique, masses positive, indices valid, constraint Jacobian of full
  // row rank at the initial configuration: a redundant constraint set throws an common::InputError that
  // names the joint whose rows are dependent) and fixes the sparsity patterns.
  void Finalize();

  // ---- dimensions and names ----
  int nq() const;  // = nv
  int nv() const { return nq(); }
  int nlambda() const;
  int nu() const;
  int num_bodies() const;
  const Body& body(int i) const;
  int FindBody(const std::string& name) const;  // -1 if absent
  const Constraint& constraint(int k) const;
  int num_constraints() const;
  int constraint_offset(int k) const;  // first multiplier row of element k
  const ForceElement& force_element(int k) const;
  int num_force_elements() const;
  const Eigen::Vector2d& gravity() const;
  const Input& input(int j) const;
  std::vector<std::string> coordinate_names() const;  // "rod.x", "rod.y", "rod.theta"
  std::vector<std::string> velocity_names() const;    // "rod.vx", "rod.vy", "rod.omega"
  std::vector<std::string> multiplier_names() const;  // "pin.fx", "pin.fy"
  std::vector<std::string> input_names() const;

  // ---- constant parts ----
  const Eigen::VectorXd& mass_diagonal() const;  // diag(M), nq
  const SparseMatrix& input_matrix() const;      // B = f_u, nq x nu
  Eigen::VectorXd InitialPositions() const;      // stacked q0 of the bodies
  Eigen::VectorXd InitialVelocities() const;     // stacked v0

  // ---- evaluation ----
  ModelData CreateData() const;
  void Calc(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& u,
            ModelData* data) const;
  void CalcDerivatives(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                       const Eigen::VectorXd& lambda, const Eigen::VectorXd& u,
                       ModelData* data) const;
  // The forward residual's terms only: phi, f and the values of phi_q (no second derivatives;
  // the other matrices of data are left as they were). No heap allocation per call. q and v may
  // be views into a longer vector (IDAS's y).
  void CalcResidualTerms(const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& v, const Eigen::VectorXd& u,
                         ModelData* data) const;
  // CalcDerivatives plus d/dq (Phi_q^T mu) into phiT_mu_q (pattern of phiT_lambda_q) from the
  // same element evaluations (the forward GGL Newton matrix needs both).
  void CalcDerivatives(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                       const Eigen::VectorXd& lambda, const Eigen::VectorXd& u,
                       const Eigen::VectorXd& mu, SparseMatrix* phiT_mu_q, ModelData* data) const;
  // d/dq (Phi_q^T w) for an arbitrary w (GGL's mu, adjoint multipliers), pattern of phiT_lambda_q.
  void PhiTransposeTimesQ(const Eigen::VectorXd& q, const Eigen::VectorXd& w, ModelData* data,
                          SparseMatrix* out) const;
  double KineticEnergy(const Eigen::VectorXd& v) const;
  double PotentialEnergy(const Eigen::VectorXd& q) const;  // gravity + springs

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dae
