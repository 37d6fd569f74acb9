// MinimizeIpopt: a ConstrainedProblem as an Ipopt::TNLP (dense Jacobian of every constraint,
// limited-memory Hessian). Values and gradients are cached per x (Ipopt's new_x).
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include <chrono>
#include <cmath>
#include <numeric>

#include "optim/constrained_minimizer.h"

namespace optim {

namespace {

class DesignTnlp : public Ipopt::TNLP {
 public:
  DesignTnlp(ConstrainedProblem* p, const MinimizerOptions& o) : p_(p), o_(o) {}

  bool get_scaling_parameters(Ipopt::Number& obj_scaling, bool& use_x_scaling, Ipopt::Index n,
                              Ipopt::Number* x_scaling, bool& use_g_scaling, Ipopt::Index,
                              Ipopt::Number*) override {
    obj_scaling = 1.0 / o_.cost_scale;
    use_x_scaling = o_.ipopt_scale_variables && o_.scale.size() == n;
    if (use_x_scaling)
      for (int k = 0; k < n; ++k) x_scaling[k] = 1.0 / o_.scale[k];
    use_g_scaling = false;
    return true;
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac,
                    Ipopt::Index& nnz_h, IndexStyleEnum& style) override {
    n = p_->num_variables();
    m = static_cast<Ipopt::Index>(p_->constraints().size());
    nnz_jac = n * m;
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    const Eigen::VectorXd lo = p_->lower(), up = p_->upper();
    for (int k = 0; k < n; ++k) {
      x_l[k] = std::isfinite(lo[k]) ? lo[k] : -1e20;
      x_u[k] = std::isfinite(up[k]) ? up[k] : 1e20;
    }
    for (int i = 0; i < m; ++i) {
      g_l[i] = p_->constraints()[i].equality ? 0.0 : -1e20;
      g_u[i] = 0.0;
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool, Ipopt::Number*) override {
    const Eigen::VectorXd s = p_->start();
    for (int k = 0; k < n; ++k) x[k] = s[k];
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number& f) override {
    if (!Values(n, x)) return false;
    f = cost_;
    return true;
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    if (!GradientsAt(n, x)) return false;
    for (int k = 0; k < n; ++k) g[k] = grad_[k];
    return true;
  }
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m,
              Ipopt::Number* g) override {
    if (!Values(n, x)) return false;
    for (int i = 0; i < m; ++i) g[i] = values_[i];
    return true;
  }
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Index,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* v) override {
    if (v == nullptr) {
      for (int i = 0, e = 0; i < m; ++i)
        for (int k = 0; k < n; ++k, ++e) {
          rows[e] = i;
          cols[e] = k;
        }
      return true;
    }
    if (!GradientsAt(n, x)) return false;
    for (int i = 0, e = 0; i < m; ++i)
      for (int k = 0; k < n; ++k, ++e) v[e] = jac_(i, k);
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_l, const Ipopt::Number* z_u, Ipopt::Index m,
                         const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    x_final_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    lambda_ = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    z_l_ = Eigen::Map<const Eigen::VectorXd>(z_l, n);
    z_u_ = Eigen::Map<const Eigen::VectorXd>(z_u, n);
  }

  Eigen::VectorXd x_final_, lambda_, z_l_, z_u_;
  int iterations_ = 0;

 private:
  bool Values(int n, const double* x) {
    const Eigen::Map<const Eigen::VectorXd> b(x, n);
    if (have_values_ && b == b_) return ok_;
    b_ = b;
    have_values_ = true;
    have_gradients_ = false;
    std::string why;
    ok_ = p_->Evaluate(b_, &cost_, &values_, &why);
    return ok_;
  }
  bool GradientsAt(int n, const double* x) {
    if (!Values(n, x)) return false;
    if (have_gradients_) return true;
    std::vector<int> all(p_->constraints().size());
    std::iota(all.begin(), all.end(), 0);
    p_->Gradients(all, &grad_, &jac_);
    have_gradients_ = true;
    return true;
  }

  ConstrainedProblem* p_;
  MinimizerOptions o_;
  Eigen::VectorXd b_, values_, grad_;
  Eigen::MatrixXd jac_;
  double cost_ = 0.0;
  bool have_values_ = false, have_gradients_ = false, ok_ = false;
};

const char* StatusText(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "IPOPT: optimal solution found";
    case Ipopt::Solved_To_Acceptable_Level: return "IPOPT: solved to acceptable level";
    case Ipopt::Infeasible_Problem_Detected: return "IPOPT: infeasible problem detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "IPOPT: search direction too small";
    case Ipopt::Maximum_Iterations_Exceeded: return "IPOPT: iteration limit";
    case Ipopt::Restoration_Failed: return "IPOPT: restoration failed";
    case Ipopt::Error_In_Step_Computation: return "IPOPT: error in step computation";
    case Ipopt::Invalid_Number_Detected: return "IPOPT: invalid number detected";
    default: return "IPOPT: failed";
  }
}

}  // namespace

bool HaveIpopt() { return true; }

MinimizerSummary MinimizeIpopt(ConstrainedProblem* problem, const MinimizerOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  Ipopt::SmartPtr<DesignTnlp> nlp = new DesignTnlp(problem, options);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetNumericValue("tol", options.optimality_tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", options.constraint_tolerance);
  // The cost scale and the variable scales through get_scaling_parameters.
  if (options.cost_scale != 1.0 || options.ipopt_scale_variables)
    app->Options()->SetStringValue("nlp_scaling_method", "user-scaling");
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetIntegerValue("print_level", options.verbose ? 5 : 0);
  app->Options()->SetStringValue("sb", "yes");
  MinimizerSummary s;
  s.method = "ipopt";
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    s.stop_reason = "IPOPT: initialisation failed";
    return s;
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::GetRawPtr(nlp));
  s.stop_reason = StatusText(status);
  s.converged = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  s.iterations = nlp->iterations_;
  if (nlp->x_final_.size() == problem->num_variables()) {
    s.b = nlp->x_final_;
    std::string why;
    if (problem->Evaluate(s.b, &s.cost, &s.constraint_values, &why)) {
      const auto& info = problem->constraints();
      s.multipliers = nlp->lambda_;
      for (int i = 0; i < s.constraint_values.size(); ++i)
        s.max_violation = std::max(s.max_violation, info[i].equality
                                                        ? std::abs(s.constraint_values[i])
                                                        : s.constraint_values[i]);
      // Active: within IPOPT's complementarity tolerance of the boundary (relative to the cost).
      const double eps = 1e-6 * std::max(1.0, std::abs(s.cost));
      for (int i = 0; i < s.constraint_values.size(); ++i)
        if (info[i].equality || s.constraint_values[i] >= -eps)
          s.active.push_back({i, info[i].name, s.constraint_values[i], s.multipliers[i]});
      const auto names = problem->variable_names();
      const Eigen::VectorXd lo = problem->lower(), up = problem->upper();
      for (int k = 0; k < s.b.size(); ++k) {
        if (s.b[k] - lo[k] <= eps)
          s.active.push_back({-1, "lower bound " + names[k], lo[k] - s.b[k], nlp->z_l_[k]});
        if (up[k] - s.b[k] <= eps)
          s.active.push_back({-1, "upper bound " + names[k], s.b[k] - up[k], nlp->z_u_[k]});
      }
    } else {
      s.converged = false;
      s.stop_reason += "; the final design cannot be evaluated: " + why;
    }
  }
  s.analyses = problem->analyses();
  s.adjoint_solves = problem->adjoint_solves();
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace optim
