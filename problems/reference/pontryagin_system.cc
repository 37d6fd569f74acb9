#include "problems/reference/pontryagin_system.h"

#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "common/input_error.h"
#include "problems/minimal/minimal_chain.h"
#include "problems/minimal/minimal_pendulum.h"
#include "problems/minimal/minimal_sliding_masses.h"
#include "problems/minimal/minimal_two_link_arm.h"
#include "problems/reference/dual.h"

namespace problems {
namespace {

// N >= nx + nu: the number of dual directions (x and u together for the Hessian).
template <class Model, int N>
class ModelPontryagin : public PontryaginSystem {
  using D1 = Dual<double, N>;
  using D2 = Dual<D1, N>;

 public:
  ModelPontryagin(const Model& model, const PontryaginCost& cost)
      : model_(model), cost_(cost), n_(model.ndof()), nx_(2 * n_), nu_(model.nu()),
        nl_(model.nlambda()), nq_(model.nq()) {}

  int nx() const override { return nx_; }
  int nu() const override { return nu_; }
  const MinimalModel& model() const override { return model_; }

  Eigen::VectorXd Control(const double* y) const override {
    // F and lambda are affine in u: their values at u = 0 and u-derivatives give u* exactly.
    std::vector<D1> x(nx_), u(nu_), acc(n_), lambda(nl_);
    for (int i = 0; i < nx_; ++i) x[i] = D1(y[i]);
    for (int k = 0; k < nu_; ++k) u[k] = D1::Variable(0.0, k);
    model_.Accelerations(x.data(), u.data(), acc.data());
    model_.Reactions(x.data(), u.data(), lambda.data());
    Eigen::MatrixXd a = cost_.control_weight.asDiagonal();
    Eigen::VectorXd b = Eigen::VectorXd::Zero(nu_);
    const double* p = y + nx_;
    for (int k = 0; k < nu_; ++k) {
      for (int i = 0; i < n_; ++i) b[k] -= acc[i].d[k] * p[n_ + i];  // F_u^T p
      for (int j = 0; j < nl_; ++j) {
        const double w = cost_.lambda_weight[j];
        if (w == 0.0) continue;
        b[k] -= lambda[j].d[k] * w * lambda[j].v;
        for (int l = 0; l < nu_; ++l) a(k, l) += lambda[j].d[k] * w * lambda[j].d[l];
      }
    }
    return a.llt().solve(b);
  }

  void Rhs(const double* y, double* ydot) const override {
    const Eigen::VectorXd us = Control(y);
    std::vector<D1> x(nx_), u(nu_);
    for (int i = 0; i < nx_; ++i) x[i] = D1::Variable(y[i], i);
    for (int k = 0; k < nu_; ++k) u[k] = D1(us[k]);
    std::vector<D1> f(nx_);
    const D1 h = Hamiltonian(x.data(), u.data(), y + nx_, f.data());
    for (int i = 0; i < nx_; ++i) {
      ydot[i] = f[i].v;
      ydot[nx_ + i] = -h.d[i];
    }
  }

  void Jacobian(const double* y, double* ydot, Eigen::MatrixXd* jac) const override {
    const Eigen::VectorXd us = Control(y);
    const int nz = nx_ + nu_;
    std::vector<D2> z(nz);
    for (int a = 0; a < nz; ++a) {
      const double value = a < nx_ ? y[a] : us[a - nx_];
      z[a].v = D1::Variable(value, a);
      z[a].d[a] = D1(1.0);
    }
    std::vector<D2> f(nx_);
    const D2 h = Hamiltonian(z.data(), z.data() + nx_, y + nx_, f.data());
    Eigen::MatrixXd hzz(nz, nz), fz(nx_, nz);
    for (int a = 0; a < nz; ++a)
      for (int b = 0; b < nz; ++b) hzz(a, b) = h.d[a].d[b];
    for (int i = 0; i < nx_; ++i) {
      ydot[i] = f[i].v.v;
      ydot[nx_ + i] = -h.v.d[i];
      for (int a = 0; a < nz; ++a) fz(i, a) = f[i].v.d[a];
    }
    const Eigen::MatrixXd fx = fz.leftCols(nx_), fu = fz.rightCols(nu_);
    const Eigen::MatrixXd hxx = hzz.topLeftCorner(nx_, nx_);
    const Eigen::MatrixXd hxu = hzz.topRightCorner(nx_, nu_);
    const Eigen::LLT<Eigen::MatrixXd> huu(hzz.bottomRightCorner(nu_, nu_));
    const Eigen::MatrixXd ux = -huu.solve(hxu.transpose());
    const Eigen::MatrixXd up = -huu.solve(fu.transpose());
    jac->resize(2 * nx_, 2 * nx_);
    jac->topLeftCorner(nx_, nx_) = fx + fu * ux;
    jac->topRightCorner(nx_, nx_) = fu * up;
    jac->bottomLeftCorner(nx_, nx_) = -(hxx + hxu * ux);
    jac->bottomRightCorner(nx_, nx_) = -(fx.transpose() + hxu * up);
  }

  double RunningCost(const double* y) const override {
    const Eigen::VectorXd u = Control(y);
    std::vector<double> lambda(nl_);
    model_.Reactions(y, u.data(), lambda.data());
    double r = 0.0;
    for (int k = 0; k < nu_; ++k) r += cost_.control_weight[k] * u[k] * u[k];
    for (int j = 0; j < nl_; ++j) r += cost_.lambda_weight[j] * lambda[j] * lambda[j];
    return r;
  }

  double Terminal(const Eigen::VectorXd& xv, Eigen::VectorXd* grad,
                  Eigen::MatrixXd* hess) const override {
    std::vector<D2> x(nx_);
    for (int a = 0; a < nx_; ++a) {
      x[a].v = D1::Variable(xv[a], a);
      x[a].d[a] = D1(1.0);
    }
    std::vector<D2> q(nq_), v(nq_);
    model_.Positions(x.data(), q.data());
    model_.Velocities(x.data(), v.data());
    D2 h(0.0);
    for (int i = 0; i < nq_; ++i) {
      const D2 dq = q[i] - cost_.q_target[i], dv = v[i] - cost_.v_target[i];
      h += 0.5 * cost_.q_weight[i] * dq * dq + 0.5 * cost_.v_weight[i] * dv * dv;
    }
    if (grad) {
      grad->resize(nx_);
      for (int a = 0; a < nx_; ++a) (*grad)[a] = h.v.d[a];
    }
    if (hess) {
      hess->resize(nx_, nx_);
      for (int a = 0; a < nx_; ++a)
        for (int b = 0; b < nx_; ++b) (*hess)(a, b) = h.d[a].d[b];
    }
    return h.v.v;
  }

 private:
  // H = 1/2 r + p^T F on any scalar; also returns F.
  template <class T>
  T Hamiltonian(const T* x, const T* u, const double* p, T* f) const {
    std::vector<T> lambda(nl_);
    for (int i = 0; i < n_; ++i) f[i] = x[n_ + i];
    model_.Accelerations(x, u, f + n_);
    model_.Reactions(x, u, lambda.data());
    T h(0.0);
    for (int k = 0; k < nu_; ++k) h += 0.5 * cost_.control_weight[k] * u[k] * u[k];
    for (int j = 0; j < nl_; ++j)
      if (cost_.lambda_weight[j] != 0.0) h += 0.5 * cost_.lambda_weight[j] * lambda[j] * lambda[j];
    for (int i = 0; i < nx_; ++i) h += p[i] * f[i];
    return h;
  }

  Model model_;
  PontryaginCost cost_;
  int n_, nx_, nu_, nl_, nq_;
};

void CheckSize(const Eigen::VectorXd& v, int n, const std::string& name) {
  if (v.size() != n)
    throw common::InputError("PontryaginCost." + name,
                          "has size " + std::to_string(v.size()) + ", expected " +
                              std::to_string(n));
}

// The dual numbers carry exactly nx + nu directions for the catalogue sizes (the Hessian costs
// grow with the square of N), a few larger sizes serve longer chains.
template <class Model>
std::unique_ptr<PontryaginSystem> MakeFor(const Model& m, const PontryaginCost& cost) {
  const int nz = m.nx() + m.nu();
  if (nz == 3) return std::make_unique<ModelPontryagin<Model, 3>>(m, cost);
  if (nz == 6) return std::make_unique<ModelPontryagin<Model, 6>>(m, cost);
  if constexpr (std::is_same<Model, MinimalChain>::value) {
    if (nz == 9) return std::make_unique<ModelPontryagin<Model, 9>>(m, cost);
    if (nz == 12) return std::make_unique<ModelPontryagin<Model, 12>>(m, cost);
    if (nz <= 16) return std::make_unique<ModelPontryagin<Model, 16>>(m, cost);
    if (nz <= 24) return std::make_unique<ModelPontryagin<Model, 24>>(m, cost);
  }
  throw common::InputError("MakePontryaginSystem",
                        "model too large for the reference solver (nx + nu = " +
                            std::to_string(nz) + ", at most 24)");
}

}  // namespace

std::unique_ptr<PontryaginSystem> MakePontryaginSystem(const MinimalModel& model,
                                                       const PontryaginCost& cost) {
  CheckSize(cost.control_weight, model.nu(), "control_weight");
  CheckSize(cost.lambda_weight, model.nlambda(), "lambda_weight");
  CheckSize(cost.q_weight, model.nq(), "q_weight");
  CheckSize(cost.q_target, model.nq(), "q_target");
  CheckSize(cost.v_weight, model.nq(), "v_weight");
  CheckSize(cost.v_target, model.nq(), "v_target");
  if (!(cost.control_weight.minCoeff() > 0.0))
    throw common::InputError("PontryaginCost.control_weight", "must be positive (u* from H_u = 0)");
  if (cost.lambda_weight.size() > 0 && cost.lambda_weight.minCoeff() < 0.0)
    throw common::InputError("PontryaginCost.lambda_weight", "must be non-negative");
  if (auto* m = dynamic_cast<const MinimalPendulum*>(&model)) return MakeFor(*m, cost);
  if (auto* m = dynamic_cast<const MinimalTwoLinkArm*>(&model)) return MakeFor(*m, cost);
  if (auto* m = dynamic_cast<const MinimalChain*>(&model)) return MakeFor(*m, cost);
  if (auto* m = dynamic_cast<const MinimalSlidingMasses*>(&model)) return MakeFor(*m, cost);
  throw common::InputError("MakePontryaginSystem", "unsupported minimal model type");
}

}  // namespace problems
