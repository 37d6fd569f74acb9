#include "ocp/objective/constrained_control_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/SVD>

#include "common/input_error.h"
#include "ocp/objective/point_functional.h"

namespace ocp {

ConstrainedControlProblem::ConstrainedControlProblem(const Problem& problem,
                                                     const dae::IntegratorOptions& integrator,
                                                     const Eigen::VectorXd& start,
                                                     const AdjointOptions& adjoint)
    : functionals_(problem.terminal_constraints), path_(problem.path_constraints),
      integral_(problem.integral_constraints),
      objective_(problem, integrator, adjoint), start_(start) {
  if (start_.size() != objective_.num_parameters())
    throw common::InputError("constrained problem", "the start has " +
                                                        std::to_string(start_.size()) +
                                                        " variables, the objective " +
                                                        std::to_string(num_variables()));
  const int intervals = objective_.parameterization().intervals();
  if (!path_.empty() && !integrator.restart_at_continuous_breakpoints)
    throw common::InputError("constraint '" + path_[0].name + "'",
                             "a path constraint needs a restart of the forward solve at every "
                             "control node (restart_at_continuous_breakpoints)");
  for (size_t k = 0; k < functionals_.size(); ++k) {
    const TerminalConstraint& c = functionals_[k];
    AddRows(c.name, static_cast<int>(k), c.lower, c.upper, -1, -1);
  }
  const double t0 = problem.t0, tf = problem.tf, h = (tf - t0) / intervals;
  for (size_t p = 0; p < path_.size(); ++p) {
    const PathConstraint& c = path_[p];
    const int grid = c.grid > 0 ? c.grid : intervals;
    const int first_point = static_cast<int>(points_.size());
    for (int i = 0; i <= grid; ++i) {
      const int f = static_cast<int>(functionals_.size() + points_.size());
      PathPoint pt;
      pt.constraint = static_cast<int>(p);
      pt.grid_index = i;
      pt.t = i == grid ? tf : t0 + (tf - t0) * i / double(grid);
      // The piece with t in (begin, end]: at a node the one before it.
      const double x = (pt.t - t0) / h, r = std::round(x);
      const int piece = std::abs(x - r) < 1e-9 ? static_cast<int>(r) - 1
                                               : static_cast<int>(std::floor(x));
      pt.segment = i == 0 ? -1 : std::clamp(piece, 0, intervals - 1);
      pt.piece = std::max(pt.segment, 0);
      points_.push_back(pt);
      times_.push_back(pt.t);
      if (!c.aggregated())
        AddRows(c.name + "[" + std::to_string(i) + "]", f, c.lower, c.upper,
                static_cast<int>(p), i);
    }
    if (c.aggregated()) AddAggregates(static_cast<int>(p), first_point);
  }
  for (size_t j = 0; j < integral_.size(); ++j) {
    const IntegralConstraint& c = integral_[j];
    AddRows(c.name, first_integral_functional() + static_cast<int>(j), c.lower, c.upper, -1, -1);
  }
  for (size_t a = 0; a < aggregates_.size(); ++a) {
    const Aggregate& ag = aggregates_[a];
    const PathConstraint& c = path_[ag.constraint];
    const std::string name = c.name + ".ks[" + std::to_string(a) + "]";
    info_.push_back({name + (ag.side > 0 ? " <= upper" : " >= lower"), false, -1, -1});
    rows_.push_back({first_aggregate_functional() + static_cast<int>(a), ag.side,
                     ag.side > 0 ? c.upper : c.lower});
  }
  if (!integral_.empty()) {
    // 8-point Gauss-Legendre (exact for degree 15): the integrand is smooth on every control
    // interval, and the value must be accurate far beyond its gradient checks (1e-6 of a
    // central difference; 4 points left lambda^2 integrands 3e-5 off there on 12 intervals).
    static constexpr double kX[4] = {0.1834346424956498, 0.5255324099163290,
                                     0.7966664774136267, 0.9602898564975363};
    static constexpr double kW[4] = {0.3626837833783620, 0.3137066458778873,
                                     0.2223810344533745, 0.1012285362903763};
    for (int k = 0; k < intervals; ++k)
      for (int i = 0; i < 8; ++i) {
        const double mid = t0 + (k + 0.5) * h;
        const double x = i < 4 ? -kX[3 - i] : kX[i - 4], w = i < 4 ? kW[3 - i] : kW[i - 4];
        quadrature_.push_back({0, k, mid + 0.5 * h * x, 0.5 * h * w});
        times_.push_back(quadrature_.back().t);
      }
  }
  std::sort(times_.begin(), times_.end());
  times_.erase(std::unique(times_.begin(), times_.end()), times_.end());
  auto index_of = [&](double t) {
    return static_cast<int>(std::lower_bound(times_.begin(), times_.end(), t) - times_.begin());
  };
  for (PathPoint& pt : points_) pt.time_index = index_of(pt.t);
  for (QuadraturePoint& qp : quadrature_) qp.time_index = index_of(qp.t);
  path_cache_.setZero(static_cast<Eigen::Index>(points_.size()), num_variables());
  path_cached_.assign(points_.size(), false);
}

void ConstrainedControlProblem::AddRows(const std::string& name, int f, double lower,
                                        double upper, int group, int grid_index) {
  if (lower == upper) {
    info_.push_back({name, true, group, grid_index});
    rows_.push_back({f, 1.0, upper});
    return;
  }
  if (std::isfinite(upper)) {
    info_.push_back({name + " <= upper", false, group, grid_index});
    rows_.push_back({f, 1.0, upper});
  }
  if (std::isfinite(lower)) {
    // A range's lower rows form their own group (relative maxima of lower - g).
    info_.push_back({name + " >= lower", false,
                     group < 0 ? -1 : group + static_cast<int>(path_.size()), grid_index});
    rows_.push_back({f, -1.0, lower});
  }
}

// The windows of path constraint p's points (from first_point on; sizes differ by at most
// one), one aggregate per window and finite bound.
void ConstrainedControlProblem::AddAggregates(int p, int first_point) {
  const PathConstraint& c = path_[p];
  const int n = static_cast<int>(points_.size()) - first_point;
  const int windows = std::clamp(c.windows, 1, n);
  for (double side : {1.0, -1.0}) {
    if (!std::isfinite(side > 0 ? c.upper : c.lower)) continue;
    for (int w = 0; w < windows; ++w) {
      const int begin = first_point + w * n / windows, end = first_point + (w + 1) * n / windows;
      aggregates_.push_back({p, begin, end - begin, side});
    }
  }
}

// softmax(rho side g_i) over the aggregate's points (g: the functional values) (shifted by the largest exponent), and
// *value = side KS(side g) = side (m + (1/rho) log sum exp(rho (side g_i - m))).
Eigen::VectorXd ConstrainedControlProblem::AggregateWeights(const Aggregate& a,
                                                            const Eigen::VectorXd& g,
                                                            double* value) const {
  const double rho = path_[a.constraint].aggregate_rho;
  const Eigen::VectorXd x = a.side * g.segment(num_terminal_functionals() + a.first, a.count);
  const double m = x.maxCoeff();
  Eigen::VectorXd w = (rho * (x.array() - m)).exp().matrix();
  const double sum = w.sum();
  if (value) *value = a.side * (m + std::log(sum) / rho);
  return w / sum;
}

std::vector<std::string> ConstrainedControlProblem::variable_names() const {
  std::vector<std::string> names;
  for (int k = 0; k < num_variables(); ++k) names.push_back("c" + std::to_string(k));
  return names;
}

void ConstrainedControlProblem::PointState(const PathPoint& p, Eigen::VectorXd* q,
                                           Eigen::VectorXd* v, Eigen::VectorXd* u) const {
  *q = grid_states_.q.col(p.time_index);
  *v = grid_states_.v.col(p.time_index);
  objective_.parameterization().Eval(z_, p.t, p.piece, u, nullptr);
}

// z_ must hold the coefficients of the last forward solve.
Eigen::VectorXd ConstrainedControlProblem::FunctionalValues() {
  dae::ForwardIntegrator& f = objective_.integrator();
  const dae::ConsistentState& xf = f.segment_end_state(f.num_segments() - 1);
  Eigen::VectorXd g(functionals_.size() + points_.size() + integral_.size() +
                    aggregates_.size());
  for (size_t k = 0; k < functionals_.size(); ++k)
    g[k] = functionals_[k].g(xf.q, xf.v, nullptr, nullptr);
  AugmentedSystem& aug = objective_.adjoint_solver().dae().augmented();
  for (size_t i = 0; i < points_.size(); ++i) {
    Eigen::VectorXd q, v, u;
    PointState(points_[i], &q, &v, &u);
    g[functionals_.size() + i] =
        EvaluatePointFunction(path_[points_[i].constraint].g, &aug, points_[i].t, q, v, u, nullptr);
  }
  const int first = first_integral_functional();
  for (size_t j = 0; j < integral_.size(); ++j) g[first + j] = 0.0;
  for (const QuadraturePoint& qp : quadrature_) {
    const Eigen::VectorXd q = grid_states_.q.col(qp.time_index);
    const Eigen::VectorXd v = grid_states_.v.col(qp.time_index);
    Eigen::VectorXd u, lambda;
    objective_.parameterization().Eval(z_, qp.t, qp.piece, &u, nullptr);
    aug.Solve(q, v, u, &lambda, nullptr);
    for (size_t j = 0; j < integral_.size(); ++j)
      g[first + j] +=
          qp.weight * integral_[j].g(q, v, lambda, u, nullptr, nullptr, nullptr, nullptr);
  }
  for (size_t a = 0; a < aggregates_.size(); ++a)
    AggregateWeights(aggregates_[a], g, &g[first_aggregate_functional() + static_cast<int>(a)]);
  return g;
}

bool ConstrainedControlProblem::Evaluate(const Eigen::VectorXd& z, double* cost,
                                         Eigen::VectorXd* values, std::string* why) {
  std::string error;
  dae::Trajectory states;
  const bool ok = times_.empty()
                      ? objective_.Evaluate(z, cost, nullptr, &error)
                      : objective_.Simulate(z, times_, &states, cost, nullptr, nullptr, &error);
  if (!ok) {
    if (why) *why = error;
    return false;
  }
  dae::ForwardIntegrator& f = objective_.integrator();
  if (!points_.empty() && f.num_segments() != objective_.parameterization().intervals()) {
    if (why) *why = "path constraints need a forward restart at every control node";
    return false;
  }
  const Eigen::VectorXd z_before = z_;
  dae::Trajectory states_before;
  std::swap(states_before, grid_states_);
  grid_states_ = std::move(states);
  z_ = z;
  try {
    g_ = FunctionalValues();
  } catch (const std::exception& e) {
    z_ = z_before;
    grid_states_ = std::move(states_before);
    if (why) *why = std::string("constraint functionals: ") + e.what();
    return false;
  }
  if (!g_.allFinite()) {
    z_ = z_before;
    grid_states_ = std::move(states_before);
    if (why) *why = "a constraint functional is not finite";
    return false;
  }
  values->resize(rows_.size());
  for (size_t r = 0; r < rows_.size(); ++r)
    (*values)[r] = rows_[r].sign * (g_[rows_[r].functional] - rows_[r].bound);
  return true;
}

// A failed solve (which Evaluate at the same z survived) leaves NaN gradients: the minimisers
// see an invalid number and stop there; gradient_error() says why.
void ConstrainedControlProblem::Gradients(const std::vector<int>& which,
                                          Eigen::VectorXd* cost_gradient,
                                          Eigen::MatrixXd* jacobian) {
  std::vector<int> needed;  // distinct functionals of the rows asked for
  for (int r : which)
    if (std::find(needed.begin(), needed.end(), rows_[r].functional) == needed.end())
      needed.push_back(rows_[r].functional);
  // 0 terminal, 1 path point, 2 integral, 3 aggregate
  auto kind = [&](int f) {
    return f < num_terminal_functionals() ? 0
           : f < first_integral_functional() ? 1
           : f < first_aggregate_functional() ? 2 : 3;
  };
  std::vector<int> lists[4];
  for (int f : needed) lists[kind(f)].push_back(f);
  const std::vector<int>&terminal = lists[0], &path = lists[1], &integral = lists[2];
  const int nq = objective_.problem().model->nq();
  auto gradients = [&](const dae::ConsistentState& xf) {
    Eigen::MatrixXd w(terminal.size(), 2 * nq);
    for (size_t k = 0; k < terminal.size(); ++k) {
      Eigen::VectorXd g_q, g_v;
      functionals_[terminal[k]].g(xf.q, xf.v, &g_q, &g_v);
      w.row(k) << g_q.transpose(), g_v.transpose();
    }
    return w;
  };
  Eigen::MatrixXd s_of[4];
  Eigen::MatrixXd &s_terminal = s_of[0], &s_path = s_of[1], &s_integral = s_of[2];
  gradient_error_.clear();
  jacobian->resize(which.size(), num_variables());
  bool ok = objective_.TerminalFunctionalGradients(z_, gradients, cost_gradient, &s_terminal,
                                                   &gradient_error_);
  if (ok && !path.empty()) ok = PathGradients(path, &s_path);
  if (ok && !integral.empty()) {
    std::vector<RunningFunction> functions;
    for (int f : integral) functions.push_back(integral_[f - first_integral_functional()].g);
    ok = objective_.IntegralFunctionalGradients(functions, &s_integral, &gradient_error_);
  }
  if (ok && !lists[3].empty()) ok = AggregateGradients(lists[3], &s_of[3]);
  if (!ok) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    cost_gradient->setConstant(num_variables(), nan);
    jacobian->setConstant(nan);
    return;
  }
  for (size_t i = 0; i < which.size(); ++i) {
    const Row& row = rows_[which[i]];
    const std::vector<int>& list = lists[kind(row.functional)];
    const Eigen::MatrixXd& s = s_of[kind(row.functional)];
    const int k = static_cast<int>(std::find(list.begin(), list.end(), row.functional) -
                                   list.begin());
    jacobian->row(i) = row.sign * s.row(k);
  }
}

// Whether every row of path functional f lies more than the margin inside its bound.
bool ConstrainedControlProblem::FarInside(int functional) const {
  const double g = g_[functional];
  for (const Row& r : rows_) {
    if (r.functional != functional) continue;
    const double margin = path_active_margin * std::max(1.0, std::abs(r.bound));
    if (!(r.sign * (g - r.bound) < -margin)) return false;
  }
  return true;
}

// The gradients of the path points `needed` (functional indices) on the recording that
// TerminalFunctionalGradients just made at z_: the state part by one backward solve each from
// the point, the direct part h_u times the basis functions active at t (left piece); a point
// far inside its bounds with a gradient computed before keeps that one (the header).
bool ConstrainedControlProblem::PathGradients(const std::vector<int>& needed,
                                              Eigen::MatrixXd* rows) {
  AugmentedSystem& aug = objective_.adjoint_solver().dae().augmented();
  const ControlParameterization& param = objective_.parameterization();
  const int nt = num_terminal_functionals();
  std::vector<int> fresh;  // indices into needed
  std::vector<OcpObjective::PointStart> starts;
  std::vector<Eigen::VectorXd> direct;
  try {
    for (size_t k = 0; k < needed.size(); ++k) {
      const int i = needed[k] - nt;
      if (path_cached_[i] && FarInside(needed[k])) continue;
      const PathPoint& p = points_[i];
      OcpObjective::PointStart st;
      Eigen::VectorXd u;
      PointState(p, &st.q, &st.v, &u);
      PointGradient pg;
      EvaluatePointFunction(path_[p.constraint].g, &aug, p.t, st.q, st.v, u, &pg);
      st.segment = p.segment;
      st.t = p.t;
      st.h_q = pg.h_q;
      st.h_v = pg.h_v;
      starts.push_back(st);
      direct.push_back(pg.h_u);
      fresh.push_back(static_cast<int>(k));
    }
  } catch (const std::exception& e) {
    gradient_error_ = std::string("path constraint gradient: ") + e.what();
    return false;
  }
  Eigen::MatrixXd computed;
  if (!objective_.PointFunctionalGradients(starts, &computed, &gradient_error_)) return false;
  path_gradient_solves_ += static_cast<int>(starts.size());
  double phi[kMaxActiveBasis];
  for (size_t j = 0; j < fresh.size(); ++j) {
    const int i = needed[fresh[j]] - nt;
    const PathPoint& p = points_[i];
    param.BasisValues(p.t, p.piece, phi);
    for (int a = 0; a < param.num_active(); ++a)
      for (int in = 0; in < param.nu(); ++in)
        computed(static_cast<Eigen::Index>(j), param.index(param.first_basis(p.piece) + a, in)) +=
            phi[a] * direct[j][in];
    path_cache_.row(i) = computed.row(static_cast<Eigen::Index>(j));
    path_cached_[i] = true;
  }
  rows->resize(static_cast<Eigen::Index>(needed.size()), num_variables());
  for (size_t k = 0; k < needed.size(); ++k)
    rows->row(static_cast<Eigen::Index>(k)) = path_cache_.row(needed[k] - nt);
  return true;
}

// The gradients of the aggregates `needed` (functional indices) on the recording of
// TerminalFunctionalGradients at z_: sum_i w_i dg_i/dz with w the softmax weights, the state
// part by one backward solve per aggregate with the jumps w_i (h_q, h_v)_i, the direct part
// sum_i w_i h_u,i phi(t_i). Points of weight below 1e-16 are left out (their share of the sum
// is below rounding).
bool ConstrainedControlProblem::AggregateGradients(const std::vector<int>& needed,
                                                   Eigen::MatrixXd* rows) {
  AugmentedSystem& aug = objective_.adjoint_solver().dae().augmented();
  const ControlParameterization& param = objective_.parameterization();
  rows->setZero(static_cast<Eigen::Index>(needed.size()), num_variables());
  double phi[kMaxActiveBasis];
  for (size_t k = 0; k < needed.size(); ++k) {
    const Aggregate& a = aggregates_[needed[k] - first_aggregate_functional()];
    const Eigen::VectorXd w = AggregateWeights(a, g_, nullptr);
    std::vector<OcpObjective::PointStart> starts;
    Eigen::VectorXd direct = Eigen::VectorXd::Zero(num_variables());
    try {
      for (int j = 0; j < a.count; ++j) {
        if (!(w[j] >= 1e-16)) continue;
        const PathPoint& p = points_[a.first + j];
        OcpObjective::PointStart st;
        Eigen::VectorXd u;
        PointState(p, &st.q, &st.v, &u);
        PointGradient pg;
        EvaluatePointFunction(path_[p.constraint].g, &aug, p.t, st.q, st.v, u, &pg);
        st.segment = p.segment;
        st.t = p.t;
        st.h_q = w[j] * pg.h_q;
        st.h_v = w[j] * pg.h_v;
        starts.push_back(st);
        param.BasisValues(p.t, p.piece, phi);
        for (int b = 0; b < param.num_active(); ++b)
          for (int in = 0; in < param.nu(); ++in)
            direct[param.index(param.first_basis(p.piece) + b, in)] += w[j] * phi[b] * pg.h_u[in];
      }
    } catch (const std::exception& e) {
      gradient_error_ = std::string("aggregated path constraint gradient: ") + e.what();
      return false;
    }
    Eigen::VectorXd state_part;
    if (!objective_.PointSumGradient(starts, &state_part, &gradient_error_)) return false;
    rows->row(static_cast<Eigen::Index>(k)) = (state_part + direct).transpose();
  }
  return true;
}

// The tangent space {Phi_q dq = 0, (Phi_q v)_q dq + Phi_q dv = 0} at xf (an orthonormal basis
// T, as OcpObjective's Gauss-Newton functionals use it); equality k is dependent when adding
// T^T (g_q, g_v)_k to the kept ones does not raise their rank.
std::vector<int> ConstrainedControlProblem::DependentTerminalEqualities() {
  const dae::DescriptorModel& dm = *objective_.problem().model;
  const int nq = dm.nq(), m = dm.nlambda();
  dae::ForwardIntegrator& f = objective_.integrator();
  const dae::ConsistentState& xf = f.segment_end_state(f.num_segments() - 1);
  Eigen::MatrixXd T = Eigen::MatrixXd::Identity(2 * nq, 2 * nq);
  if (m > 0) {
    dae::ModelData data = dm.CreateData();
    dm.CalcDerivatives(xf.q, xf.v, xf.lambda, Eigen::VectorXd::Zero(dm.nu()), &data);
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2 * m, 2 * nq);
    C.block(0, 0, m, nq) = Eigen::MatrixXd(data.phi_q);
    C.block(m, 0, m, nq) = Eigen::MatrixXd(data.phi_q_v_q);
    C.block(m, nq, m, nq) = Eigen::MatrixXd(data.phi_q);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(C, Eigen::ComputeFullV);
    const Eigen::VectorXd& sv = svd.singularValues();
    int rank = 0;
    while (rank < sv.size() && sv[rank] > 1e-10 * sv[0]) ++rank;
    T = svd.matrixV().rightCols(2 * nq - rank);
  }
  std::vector<int> dependent;
  Eigen::MatrixXd kept(T.cols(), 0);
  int rank = 0;
  for (size_t k = 0; k < functionals_.size(); ++k) {
    if (!functionals_[k].equality()) continue;
    Eigen::VectorXd g_q, g_v;
    functionals_[k].g(xf.q, xf.v, &g_q, &g_v);
    Eigen::VectorXd w(2 * nq);
    w << g_q, g_v;
    Eigen::MatrixXd trial(T.cols(), kept.cols() + 1);
    trial << kept, T.transpose() * w;
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(trial);
    const Eigen::VectorXd& sv = svd.singularValues();
    int r = 0;
    while (r < sv.size() && sv[0] > 0.0 && sv[r] > 1e-8 * sv[0]) ++r;
    if (r > rank) {
      kept = trial;
      rank = r;
    } else {
      dependent.push_back(static_cast<int>(k));
    }
  }
  return dependent;
}

}  // namespace ocp
