// CollocationNlp::Defect: the collocated dynamics' residual between the stages, the local error
// that the mesh refinement weighs (docs/lifted-transcription.md §6).
#include <array>

#include "ocp/collocation/collocation_nlp.h"
#include "ocp/collocation/collocation_nlp_internal.h"
#include "ocp/collocation/radau_iia.h"

namespace ocp {
namespace collocation {

namespace {

// The quadratic Lagrange basis on the three stages c_1, c_2, c_3 at s.
Eigen::Vector3d StageBasis(double s) {
  const Eigen::Vector3d& c = Radau().c;
  Eigen::Vector3d l;
  for (int k = 0; k < 3; ++k) {
    double prod = 1.0;
    for (int m = 0; m < 3; ++m)
      if (m != k) prod *= (s - c[m]) / (c[k] - c[m]);
    l[k] = prod;
  }
  return l;
}

}  // namespace

Eigen::VectorXd CollocationNlp::Defect(const Eigen::VectorXd& x, int interval, double s) const {
  const MeshInterval& mi = mesh_.interval(interval);
  const Eigen::Vector4d l = Radau().Basis(s), dl = Radau().BasisDerivative(s);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(nq_), v = q, dq = q, dv = q;
  for (int k = 0; k < 4; ++k) {
    const Eigen::VectorXd qk = NodeQ(x, interval, k), vk = NodeV(x, interval, k);
    q += l[k] * qk;
    v += l[k] * vk;
    dq += (dl[k] / Step(x, interval)) * qk;
    dv += (dl[k] / Step(x, interval)) * vk;
  }
  const Eigen::Vector3d ls = StageBasis(s);
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(nl_), mu = lambda;
  for (int j = 0; j < 3; ++j) {
    lambda += ls[j] * x.segment(lambda_index(3 * interval + j), nl_);
    mu += ls[j] * x.segment(mu_index(3 * interval + j), nl_);
  }
  std::array<double, kMaxActiveBasis> basis{};
  control_.BasisValues(mi.t + s * mi.h, mi.control_interval, basis.data());
  const int first = control_.first_basis(mi.control_interval);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(nu_);
  for (int b = 0; b < control_.num_active(); ++b)
    for (int j = 0; j < nu_; ++j) u[j] += basis[b] * x[control_index() + control_.index(first + b, j)];
  Stage stage;
  EvaluateAt(q, v, lambda, mu, u, &stage);
  Eigen::VectorXd rq, rv;
  Dynamics(stage, dq, dv, &rq, &rv);
  Eigen::VectorXd r(2 * nq_);
  r << rq, rv;
  return r;
}

}  // namespace collocation
}  // namespace ocp
