#include "optim/sparse_ipopt_solver.h"

#include <cmath>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

namespace optim {

namespace {

using Clock = std::chrono::steady_clock;

class SparseTnlp : public Ipopt::TNLP {
 public:
  SparseTnlp(SparseNlp* nlp, const IpoptSettings& settings,
             const std::function<void(const IpoptIteration&)>& on_iteration, IpoptOutcome* out)
      : nlp_(nlp), settings_(settings), on_iteration_(on_iteration), out_(out),
        start_(Clock::now()) {}

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = nlp_->num_variables();
    m = nlp_->num_constraints();
    nnz_jac = static_cast<Ipopt::Index>(nlp_->JacobianRows().size());
    nnz_h = static_cast<Ipopt::Index>(nlp_->HessianRows().size());
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override {
    Eigen::VectorXd xl, xu, gl, gu;
    nlp_->Bounds(&xl, &xu, &gl, &gu);
    // IPOPT's infinity is +-1e19 (nlp_lower/upper_bound_inf).
    for (int k = 0; k < n; ++k) {
      x_l[k] = std::isfinite(xl[k]) ? xl[k] : -2e19;
      x_u[k] = std::isfinite(xu[k]) ? xu[k] : 2e19;
    }
    for (int k = 0; k < m; ++k) {
      g_l[k] = std::isfinite(gl[k]) ? gl[k] : -2e19;
      g_u[k] = std::isfinite(gu[k]) ? gu[k] : 2e19;
    }
    return true;
  }
  bool get_starting_point(Ipopt::Index n, bool, Ipopt::Number* x, bool, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool, Ipopt::Number*) override {
    Eigen::Map<Eigen::VectorXd>(x, n) = nlp_->StartingPoint();
    return true;
  }
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = nlp_->Objective(Map(n, x));
    return std::isfinite(f);
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    Eigen::VectorXd grad;
    nlp_->ObjectiveGradient(Map(n, x), &grad);
    Eigen::Map<Eigen::VectorXd>(g, n) = grad;
    return grad.allFinite();
  }
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m,
              Ipopt::Number* g) override {
    Eigen::VectorXd values;
    nlp_->Constraints(Map(n, x), &values);
    Eigen::Map<Eigen::VectorXd>(g, m) = values;
    return values.allFinite();
  }
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index nnz,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      for (int e = 0; e < nnz; ++e) {
        rows[e] = nlp_->JacobianRows()[e];
        cols[e] = nlp_->JacobianCols()[e];
      }
      return true;
    }
    nlp_->JacobianValues(Map(n, x), values);
    return true;
  }
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number sigma, Ipopt::Index m,
              const Ipopt::Number* lambda, bool, Ipopt::Index nnz, Ipopt::Index* rows,
              Ipopt::Index* cols, Ipopt::Number* values) override {
    if (values == nullptr) {
      for (int e = 0; e < nnz; ++e) {
        rows[e] = nlp_->HessianRows()[e];
        cols[e] = nlp_->HessianCols()[e];
      }
      return true;
    }
    nlp_->HessianValues(Map(n, x), sigma, Eigen::Map<const Eigen::VectorXd>(lambda, m), values);
    return true;
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number obj,
                             Ipopt::Number inf_pr, Ipopt::Number inf_du, Ipopt::Number mu,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number alpha_pr,
                             Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    IpoptIteration it;
    it.iteration = iter;
    it.objective = obj;
    it.primal_infeasibility = inf_pr;
    it.dual_infeasibility = inf_du;
    it.barrier = mu;
    it.step = alpha_pr;
    it.seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    out_->log.push_back(it);
    out_->iterations = iter;
    if (on_iteration_) on_iteration_(it);
    if (Clock::now() > settings_.deadline) {
      out_->time_limit = true;
      return false;
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index m,
                         const Ipopt::Number*, const Ipopt::Number* lambda, Ipopt::Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    out_->x = Eigen::Map<const Eigen::VectorXd>(x, n);
    out_->y = Eigen::Map<const Eigen::VectorXd>(lambda, m);
    out_->objective = obj;
  }

 private:
  static Eigen::Map<const Eigen::VectorXd> Map(int n, const double* x) {
    return Eigen::Map<const Eigen::VectorXd>(x, n);
  }
  SparseNlp* nlp_;
  const IpoptSettings& settings_;
  const std::function<void(const IpoptIteration&)>& on_iteration_;
  IpoptOutcome* out_;
  Clock::time_point start_;
};

const char* StatusText(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "optimal solution found";
    case Ipopt::Solved_To_Acceptable_Level: return "solved to acceptable level";
    case Ipopt::Infeasible_Problem_Detected: return "infeasible problem detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "search direction becomes too small";
    case Ipopt::Diverging_Iterates: return "diverging iterates";
    case Ipopt::User_Requested_Stop: return "stopped at the time limit";
    case Ipopt::Maximum_Iterations_Exceeded: return "maximum number of iterations exceeded";
    case Ipopt::Restoration_Failed: return "restoration phase failed";
    case Ipopt::Error_In_Step_Computation: return "error in step computation";
    case Ipopt::Invalid_Number_Detected: return "invalid number detected";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "not enough degrees of freedom";
    default: return "failed";
  }
}

}  // namespace

IpoptOutcome SolveWithIpopt(SparseNlp* nlp, const IpoptSettings& settings,
                            const std::function<void(const IpoptIteration&)>& on_iteration) {
  const Clock::time_point start = Clock::now();
  IpoptOutcome out;
  Ipopt::SmartPtr<SparseTnlp> tnlp = new SparseTnlp(nlp, settings, on_iteration, &out);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetNumericValue("tol", settings.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", settings.constraint_tolerance);
  app->Options()->SetIntegerValue("max_iter", settings.max_iterations);
  app->Options()->SetStringValue("hessian_approximation", "exact");
  app->Options()->SetIntegerValue("print_level", settings.print_level);
  app->Options()->SetStringValue("sb", "yes");
  // The KKT matrices of a collocation are block-banded chains (one interval's blocks coupled
  // to the next through a node). MUMPS with PORD's ordering factors them with less fill than
  // its automatic choice (AMF/QAMD here), and the least-squares estimate of the starting
  // multipliers (a factorisation of a second matrix, for a start that is feasible anyway: the
  // simulated trajectory) is skipped: y0 = 0. Measured: IPOPT's CPU time on MP-3b with 120
  // intervals 1.25 -> 0.6 s, CH-4 with 40 intervals 0.51 -> 0.25 s, same iterations and J
  // (docs/lifted-transcription.md §3).
  app->Options()->SetIntegerValue("mumps_pivot_order", 4);
  app->Options()->SetNumericValue("constr_mult_init_max", 0.0);
  app->Options()->SetNumericValue("bound_relax_factor", settings.bound_relax_factor);
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    out.status = "IPOPT: initialisation failed";
    return out;
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::GetRawPtr(tnlp));
  out.status = std::string("IPOPT: ") + StatusText(status);
  out.converged = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  out.iteration_limit = status == Ipopt::Maximum_Iterations_Exceeded;
  out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

}  // namespace optim
