#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/QR>
#include <fmt/format.h>

#include "optim/constrained_minimizer.h"

namespace optim {

namespace {

double Violation(const std::vector<ConstraintInfo>& info, const Eigen::VectorXd& c) {
  double v = 0.0;
  for (int i = 0; i < c.size(); ++i)
    v = std::max(v, info[i].equality ? std::abs(c[i]) : c[i]);
  return v;
}

// Equalities; inequalities with c_i >= -eps, of a parametric group only the relative maxima
// over its grid (ties included).
std::vector<int> ActiveSet(const std::vector<ConstraintInfo>& info, const Eigen::VectorXd& c,
                           double eps) {
  std::vector<int> active;
  const int m = static_cast<int>(c.size());
  for (int i = 0; i < m; ++i) {
    if (info[i].equality) {
      active.push_back(i);
      continue;
    }
    if (c[i] < -eps) continue;
    if (info[i].group >= 0) {
      auto same = [&](int k) { return k >= 0 && k < m && info[k].group == info[i].group; };
      if (same(i - 1) && c[i - 1] > c[i]) continue;
      if (same(i + 1) && c[i + 1] > c[i]) continue;
    }
    active.push_back(i);
  }
  return active;
}

// One row of the working set: a problem constraint or a bound on one variable.
struct WorkingRow {
  int constraint = -1;  // problem constraint index, or -1 for a bound
  int variable = -1;    // bound: variable index
  bool upper = false;   // bound: b_k <= upper (else lower <= b_k)
  bool equality = false;
  double value = 0.0;   // psi (<= 0 feasible)
  Eigen::VectorXd gradient;  // scaled
};

struct Iterate {
  Eigen::VectorXd b;
  double cost = 0.0;
  Eigen::VectorXd c;
  double violation = 0.0;
};

class GradientProjection {
 public:
  GradientProjection(ConstrainedProblem* p, const MinimizerOptions& o) : p_(p), o_(o) {
    n_ = p->num_variables();
    scale_ = o.scale.size() == n_ ? o.scale : Eigen::VectorXd::Ones(n_);
    lower_ = p->lower();
    upper_ = p->upper();
  }
  MinimizerSummary Run();

 private:
  bool EvaluateAt(const Eigen::VectorXd& b, Iterate* it, std::string* why) {
    it->b = b;
    if (!p_->Evaluate(b, &it->cost, &it->c, why)) return false;
    it->violation = Violation(p_->constraints(), it->c);
    return true;
  }
  std::vector<WorkingRow> WorkingSet(const Iterate& x, Eigen::VectorXd* g0);
  // Drops inequalities with negative multipliers that are not violated; returns the multipliers.
  Eigen::VectorXd Multipliers(std::vector<WorkingRow>* rows, const Eigen::VectorXd& g0);
  // -N (N^T N)^+ psi_A(trial), unscaled: the correction of the working rows at a trial point.
  Eigen::VectorXd SecondOrderCorrection(const std::vector<WorkingRow>& rows,
                                        const Eigen::MatrixXd& N, const Iterate& trial) const {
    Eigen::VectorXd values(rows.size());
    for (size_t r = 0; r < rows.size(); ++r) {
      const WorkingRow& w = rows[r];
      if (w.constraint >= 0)
        values[r] = trial.c[w.constraint];
      else
        values[r] = w.upper ? trial.b[w.variable] - upper_[w.variable]
                            : lower_[w.variable] - trial.b[w.variable];
    }
    return Eigen::VectorXd(-N.transpose().completeOrthogonalDecomposition().solve(values))
        .cwiseProduct(scale_);
  }
  bool LineSearch(const Iterate& x, const std::vector<WorkingRow>& rows, const Eigen::MatrixXd& N,
                  double penalty, double pg2, Eigen::VectorXd db, double* step, Iterate* trial,
                  bool* full);
  void FillSummary(const Iterate& x, const std::vector<WorkingRow>& rows,
                   const Eigen::VectorXd& mu, MinimizerSummary* s) const;
  Eigen::VectorXd Clamp(const Eigen::VectorXd& b) const {
    return b.cwiseMax(lower_).cwiseMin(upper_);
  }

  ConstrainedProblem* p_;
  MinimizerOptions o_;
  int n_ = 0;
  Eigen::VectorXd scale_, lower_, upper_;
};

std::vector<WorkingRow> GradientProjection::WorkingSet(const Iterate& x, Eigen::VectorXd* g0) {
  const auto& info = p_->constraints();
  const double eps = std::max(o_.active_epsilon, o_.active_fraction * std::abs(x.cost));
  const std::vector<int> active = ActiveSet(info, x.c, eps);
  Eigen::MatrixXd jac;
  p_->Gradients(active, g0, &jac);
  *g0 = g0->cwiseProduct(scale_);
  std::vector<WorkingRow> rows;
  for (size_t r = 0; r < active.size(); ++r) {
    WorkingRow w;
    w.constraint = active[r];
    w.equality = info[active[r]].equality;
    w.value = x.c[active[r]];
    w.gradient = jac.row(r).transpose().cwiseProduct(scale_);
    rows.push_back(w);
  }
  for (int k = 0; k < n_; ++k) {
    const double tol = 1e-12 * (1.0 + std::abs(x.b[k]));
    for (bool up : {false, true}) {
      const double gap = up ? upper_[k] - x.b[k] : x.b[k] - lower_[k];
      if (!(gap <= tol)) continue;
      WorkingRow w;
      w.variable = k;
      w.upper = up;
      w.value = -gap;
      w.gradient = Eigen::VectorXd::Zero(n_);
      w.gradient[k] = up ? scale_[k] : -scale_[k];
      rows.push_back(w);
    }
  }
  return rows;
}

Eigen::MatrixXd Columns(const std::vector<WorkingRow>& rows, int n) {
  Eigen::MatrixXd N(n, rows.size());
  for (size_t r = 0; r < rows.size(); ++r) N.col(r) = rows[r].gradient;
  return N;
}

Eigen::VectorXd GradientProjection::Multipliers(std::vector<WorkingRow>* rows,
                                                const Eigen::VectorXd& g0) {
  for (;;) {
    if (rows->empty()) return Eigen::VectorXd();
    const Eigen::MatrixXd N = Columns(*rows, n_);
    const Eigen::VectorXd mu = -N.completeOrthogonalDecomposition().solve(g0);
    int drop = -1;
    double most_negative = 0.0;
    for (size_t r = 0; r < rows->size(); ++r) {
      const WorkingRow& w = (*rows)[r];
      if (w.equality || w.value > o_.constraint_tolerance) continue;
      if (mu[r] < most_negative) {
        most_negative = mu[r];
        drop = static_cast<int>(r);
      }
    }
    if (drop < 0) return mu;
    rows->erase(rows->begin() + drop);
  }
}

// Backtracking on the merit psi_0 + penalty * violation from x along db (halved up to 50
// times; *step, the gradient part's length, with it). Returns false when no trial is accepted;
// *full says whether the first trial was.
bool GradientProjection::LineSearch(const Iterate& x, const std::vector<WorkingRow>& rows,
                                    const Eigen::MatrixXd& N, double penalty, double pg2,
                                    Eigen::VectorXd db, double* step, Iterate* trial, bool* full) {
  const double merit = x.cost + penalty * x.violation;
  auto acceptable = [&](const Iterate& t) {
    const double decrease = *step * pg2 + penalty * x.violation;
    return t.cost + penalty * t.violation <= merit - 1e-4 * decrease;
  };
  std::string why;
  for (int cut = 0; cut < 50; ++cut) {
    if (EvaluateAt(Clamp(x.b + db.cwiseProduct(scale_)), trial, &why)) {
      if (o_.verbose)
        fmt::print("   trial cost {:.10g} viol {:.3g} merit {:.10g} vs {:.10g} |db| {:.3g}\n",
                   trial->cost, trial->violation, trial->cost + penalty * trial->violation, merit,
                   db.norm());
      if (acceptable(*trial)) return true;
      // Second-order correction: the step along the tangent space leaves the curved active
      // constraints; correct them once more at the trial point with the same N (one analysis,
      // no gradients) before cutting the step.
      Iterate corrected;
      if (!rows.empty() &&
          EvaluateAt(Clamp(trial->b + SecondOrderCorrection(rows, N, *trial)), &corrected, &why) &&
          acceptable(corrected)) {
        *trial = corrected;
        return true;
      }
    }
    db *= 0.5;
    *step *= 0.5;
    *full = false;
  }
  return false;
}

void GradientProjection::FillSummary(const Iterate& x, const std::vector<WorkingRow>& rows,
                                     const Eigen::VectorXd& mu, MinimizerSummary* s) const {
  s->b = x.b;
  s->cost = x.cost;
  s->constraint_values = x.c;
  s->max_violation = x.violation;
  s->multipliers = Eigen::VectorXd::Zero(x.c.size());
  const auto names = p_->variable_names();
  for (size_t r = 0; r < rows.size(); ++r) {
    const WorkingRow& w = rows[r];
    ActiveConstraint a;
    a.multiplier = mu[r];  // scaling each gradient by the variable scales leaves mu unchanged
    a.value = w.value;
    if (w.constraint >= 0) {
      a.index = w.constraint;
      a.name = p_->constraints()[w.constraint].name;
      s->multipliers[w.constraint] = mu[r];
    } else {
      a.index = -1;
      a.name = std::string(w.upper ? "upper bound " : "lower bound ") + names[w.variable];
    }
    s->active.push_back(a);
  }
  s->analyses = p_->analyses();
  s->adjoint_solves = p_->adjoint_solves();
}

MinimizerSummary GradientProjection::Run() {
  const auto t0 = std::chrono::steady_clock::now();
  MinimizerSummary s;
  s.method = "gradient_projection";
  Iterate x;
  std::string why;
  if (!EvaluateAt(Clamp(p_->start()), &x, &why)) {
    s.stop_reason = "the start design cannot be evaluated: " + why;
    s.b = x.b;
    return s;
  }
  double penalty = 1.0, delta = o_.initial_step, fraction = o_.cost_fraction;
  std::vector<WorkingRow> rows;
  Eigen::VectorXd mu;
  for (s.iterations = 0;; ++s.iterations) {
    Eigen::VectorXd g0;
    rows = WorkingSet(x, &g0);
    mu = Multipliers(&rows, g0);
    const Eigen::MatrixXd N = Columns(rows, n_);
    const Eigen::VectorXd projected = rows.empty() ? g0 : Eigen::VectorXd(g0 + N * mu);
    Eigen::VectorXd values(rows.size());
    for (size_t r = 0; r < rows.size(); ++r) values[r] = rows[r].value;
    const Eigen::VectorXd correction =
        rows.empty() ? Eigen::VectorXd::Zero(n_)
                     : Eigen::VectorXd(-N.transpose().completeOrthogonalDecomposition().solve(values));
    if (o_.verbose)
      fmt::print("gp {:4d} cost {:.10g} viol {:.3g} |Pg| {:.3g} active {} delta {:.3g}\n",
                 s.iterations, x.cost, x.violation, projected.norm(), rows.size(), delta);
    s.projected_gradient = projected.norm();
    if (x.violation <= o_.constraint_tolerance &&
        projected.norm() <= o_.optimality_tolerance * (1.0 + g0.norm())) {
      s.converged = true;
      s.stop_reason = "projected gradient and constraint violation below tolerance";
      break;
    }
    if (s.iterations >= o_.max_iterations) {
      s.stop_reason = "iteration limit";
      break;
    }
    if (mu.size() > 0) penalty = std::max(penalty, 2.0 * mu.cwiseAbs().sum());
    // A projected gradient at rounding level (as many independent active constraints as
    // variables) gives no direction: the step is the constraint correction alone.
    const double pg2 =
        projected.norm() > 1e-13 * (1.0 + g0.norm()) ? projected.squaredNorm() : 0.0;
    // Step length: the bound delta on |s P grad psi_0| and, with cost_fraction > 0, a predicted
    // cost decrease s |P grad psi_0|^2 of at most that fraction of |psi_0| (Haug & Arora's rule).
    double step = pg2 > 0.0 ? delta / std::sqrt(pg2) : 0.0;
    if (pg2 > 0.0 && fraction > 0.0 && x.cost != 0.0)
      step = std::min(step, fraction * std::abs(x.cost) / pg2);
    Eigen::VectorXd db = -step * projected + correction;
    if (db.norm() > o_.max_step) db *= o_.max_step / db.norm();
    Iterate trial;
    bool full = true;
    const bool accepted = LineSearch(x, rows, N, penalty, pg2, db, &step, &trial, &full);
    if (!accepted) {
      s.stop_reason = "no decrease of the merit function along the step (cut 50 times)";
      s.converged = x.violation <= o_.constraint_tolerance;
      break;
    }
    const double db_norm = (trial.b - x.b).cwiseQuotient(scale_).norm();
    delta = full ? std::min(o_.max_step, 2.0 * delta) : std::max(step * std::sqrt(pg2), 1e-12);
    if (x.cost != 0.0)
      fraction = full ? std::min(o_.cost_fraction, 2.0 * fraction)
                      : std::max(step * pg2 / std::abs(x.cost), 1e-12);
    x = trial;
    if (full && db_norm <= o_.step_tolerance * (1.0 + x.b.cwiseQuotient(scale_).norm()) &&
        x.violation <= o_.constraint_tolerance) {
      s.converged = true;
      s.stop_reason = "step and constraint violation below tolerance";
      ++s.iterations;
      Eigen::VectorXd g;
      rows = WorkingSet(x, &g);
      mu = Multipliers(&rows, g);
      s.projected_gradient =
          rows.empty() ? g.norm() : (g + Columns(rows, n_) * mu).norm();
      break;
    }
  }
  FillSummary(x, rows, mu, &s);
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace

MinimizerSummary MinimizeGradientProjection(ConstrainedProblem* problem,
                                            const MinimizerOptions& options) {
  return GradientProjection(problem, options).Run();
}

MinimizerSummary Minimize(ConstrainedProblem* problem, const MinimizerOptions& options) {
  return options.method == MinimizerMethod::kIpopt ? MinimizeIpopt(problem, options)
                                                   : MinimizeGradientProjection(problem, options);
}

#ifndef DMOC_HAVE_IPOPT
bool HaveIpopt() { return false; }
MinimizerSummary MinimizeIpopt(ConstrainedProblem*, const MinimizerOptions&) {
  throw std::runtime_error("dmoc was built without IPOPT (pkg-config ipopt not found)");
}
#endif

}  // namespace optim
