#include "ocp/objective/parametric_path_functionals.h"

#include <algorithm>
#include <cmath>

#include "ocp/objective/multiplier_tangent.h"
#include "ocp/objective/point_functional.h"

namespace ocp {

ParametricPathFunctionals::ParametricPathFunctionals(const Problem& problem)
    : num_integrals_(static_cast<int>(problem.integral_constraints.size())) {
  const int intervals = problem.control.intervals;
  for (size_t p = 0; p < problem.path_constraints.size(); ++p) {
    const int grid = problem.path_constraints[p].grid > 0 ? problem.path_constraints[p].grid
                                                          : intervals;
    for (int i = 0; i <= grid; ++i) {
      Point pt;
      pt.constraint = static_cast<int>(p);
      pt.grid_index = i;
      pt.s = i == grid ? 1.0 : double(i) / grid;
      // The piece with s in (begin, end]: at a node the one before it.
      const double x = pt.s * intervals, r = std::round(x);
      const int piece = std::abs(x - r) < 1e-9 ? static_cast<int>(r) - 1
                                               : static_cast<int>(std::floor(x));
      pt.segment = i == 0 ? -1 : std::clamp(piece, 0, intervals - 1);
      pt.piece = std::max(pt.segment, 0);
      points_.push_back(pt);
      s_.push_back(pt.s);
    }
  }
  if (num_integrals_ > 0) {
    // 8-point Gauss-Legendre on every control interval, as ConstrainedControlProblem's (the
    // integrand is smooth there; docs/constrained-control.md §6.2).
    static constexpr double kX[4] = {0.1834346424956498, 0.5255324099163290,
                                     0.7966664774136267, 0.9602898564975363};
    static constexpr double kW[4] = {0.3626837833783620, 0.3137066458778873,
                                     0.2223810344533745, 0.1012285362903763};
    const double h = 1.0 / intervals;
    for (int k = 0; k < intervals; ++k)
      for (int i = 0; i < 8; ++i) {
        const double x = i < 4 ? -kX[3 - i] : kX[i - 4], w = i < 4 ? kW[3 - i] : kW[i - 4];
        nodes_.push_back({k, 0, (k + 0.5) * h + 0.5 * h * x, 0.5 * h * w});
        s_.push_back(nodes_.back().s);
      }
  }
  std::sort(s_.begin(), s_.end());
  s_.erase(std::unique(s_.begin(), s_.end()), s_.end());
  auto index_of = [&](double s) {
    return static_cast<int>(std::lower_bound(s_.begin(), s_.end(), s) - s_.begin());
  };
  for (Point& pt : points_) pt.time_index = index_of(pt.s);
  for (Node& n : nodes_) n.time_index = index_of(n.s);
}

std::vector<double> ParametricPathFunctionals::Times(double t0, double tf) const {
  std::vector<double> out;
  for (double s : s_) out.push_back(TimeOf(t0, tf, s));
  return out;
}

Eigen::VectorXd ParametricPathFunctionals::Values(OcpObjective* o, const Eigen::VectorXd& c,
                                                  const dae::Trajectory& states) const {
  const Problem& problem = o->problem();
  AugmentedSystem& aug = o->adjoint_solver().dae().augmented();
  Eigen::VectorXd out = Eigen::VectorXd::Zero(num_points() + num_integrals_);
  for (int i = 0; i < num_points(); ++i) {
    const Point& p = points_[i];
    const double t = TimeOf(problem, p.s);
    Eigen::VectorXd u;
    o->parameterization().Eval(c, t, p.piece, &u, nullptr);
    out[i] = EvaluatePointFunction(problem.path_constraints[p.constraint].g, &aug, t,
                                   states.q.col(p.time_index), states.v.col(p.time_index), u,
                                   nullptr);
  }
  const double horizon = problem.tf - problem.t0;
  for (const Node& n : nodes_) {
    const Eigen::VectorXd q = states.q.col(n.time_index), v = states.v.col(n.time_index);
    Eigen::VectorXd u, lambda;
    o->parameterization().Eval(c, TimeOf(problem, n.s), n.piece, &u, nullptr);
    aug.Solve(q, v, u, &lambda, nullptr);
    for (int j = 0; j < num_integrals_; ++j)
      out[num_points() + j] += n.weight * horizon *
          problem.integral_constraints[j].g(q, v, lambda, u, nullptr, nullptr, nullptr, nullptr);
  }
  return out;
}

bool ParametricPathFunctionals::Gradients(ParametricObjective* objective,
                                          const Eigen::VectorXd& c,
                                          const dae::Trajectory& states,
                                          const std::vector<int>& points,
                                          const std::vector<int>& integrals,
                                          Eigen::MatrixXd* point_rows,
                                          Eigen::MatrixXd* integral_rows,
                                          std::string* error) const {
  try {
    return PointRows(objective, c, states, points, point_rows, error) &&
           IntegralRows(objective, c, states, integrals, integral_rows, error);
  } catch (const std::exception& e) {
    if (error) *error = std::string("path or integral constraint gradient: ") + e.what();
    return false;
  }
}

// A path point's state, control and multipliers on the recording, with its function's
// derivatives there.
struct ParametricPathFunctionals::PointData {
  OcpObjective::PointStart start;
  PointGradient part;  // h_q, h_v, h_u (lambda eliminated)
  Eigen::VectorXd u, lambda, accel, g_lambda;
};

bool ParametricPathFunctionals::PointRows(ParametricObjective* objective,
                                          const Eigen::VectorXd& c,
                                          const dae::Trajectory& states,
                                          const std::vector<int>& points, Eigen::MatrixXd* rows,
                                          std::string* error) const {
  OcpObjective& o = objective->current();
  const Problem& problem = o.problem();
  const ControlParameterization& param = o.parameterization();
  AugmentedSystem& aug = o.adjoint_solver().dae().augmented();
  const dae::ForwardIntegrator& fwd = o.integrator();
  const int nc = static_cast<int>(c.size()), nd = objective->space().size();
  rows->setZero(static_cast<Eigen::Index>(points.size()), nc + nd);
  if (points.empty()) return true;
  std::vector<PointData> data;
  std::vector<OcpObjective::PointStart> starts;
  for (int i : points) {
    const Point& p = points_[i];
    PointData d;
    OcpObjective::PointStart& st = d.start;
    st.segment = p.segment;
    st.t = TimeOf(problem, p.s);
    // A point on a node is the end of its segment exactly (the adjoint starts inside it).
    if (p.segment >= 0 &&
        std::abs(st.t - fwd.segment_end(p.segment)) <= 1e-12 * std::max(1.0, std::abs(st.t)))
      st.t = fwd.segment_end(p.segment);
    st.q = states.q.col(p.time_index);
    st.v = states.v.col(p.time_index);
    param.Eval(c, st.t, p.piece, &d.u, nullptr);
    const PointFunction& g = problem.path_constraints[p.constraint].g;
    EvaluatePointFunction(g, &aug, st.t, st.q, st.v, d.u, &d.part);
    aug.Solve(st.q, st.v, d.u, &d.lambda, &d.accel);
    g(st.t, st.q, st.v, d.lambda, d.u, nullptr, nullptr, &d.g_lambda, nullptr);
    st.h_q = d.part.h_q;
    st.h_v = d.part.h_v;
    starts.push_back(st);
    data.push_back(std::move(d));
  }
  Eigen::MatrixXd control;
  if (!o.PointFunctionalGradients(starts, &control, error)) return false;
  double phi[kMaxActiveBasis];
  for (size_t k = 0; k < points.size(); ++k) {
    const Point& p = points_[points[k]];
    const Eigen::Index row = static_cast<Eigen::Index>(k);
    rows->row(row).head(nc) = control.row(row);
    param.BasisValues(data[k].start.t, p.piece, phi);
    for (int a = 0; a < param.num_active(); ++a)
      for (int in = 0; in < param.nu(); ++in)
        (*rows)(row, param.index(param.first_basis(p.piece) + a, in)) +=
            phi[a] * data[k].part.h_u[in];
    Eigen::VectorXd design;
    if (!PointDesignGradient(objective, p, data[k], o.last_point_adjoints()[k], &design, error))
      return false;
    rows->row(row).tail(nd) = design.transpose();
  }
  return true;
}

// The (tf, p) part of a path point's gradient (the header's formulas).
bool ParametricPathFunctionals::PointDesignGradient(ParametricObjective* objective,
                                                    const Point& p, const PointData& d,
                                                    const AdjointResult& adjoint,
                                                    Eigen::VectorXd* design,
                                                    std::string* error) const {
  const Problem& problem = objective->problem();
  const PathConstraint& pc = problem.path_constraints[p.constraint];
  const OcpObjective::PointStart& st = d.start;
  design->setZero(objective->space().size());
  if (p.segment >= 0 && !objective->DesignGradient(adjoint, 0.0, 0.0, design, error))
    return false;
  int k = 0;
  if (objective->space().free_final_time) {
    if (pc.g_t) (*design)[k] += p.s * pc.g_t(st.t, st.q, st.v, d.lambda, d.u);
    ++k;
  }
  const bool uses_lambda = d.g_lambda.size() && !d.g_lambda.isZero(0.0);
  for (size_t j = 0; j < objective->tangents().size(); ++j, ++k) {
    const ProblemTangent& tangent = objective->tangents()[j];
    if (p.segment < 0) {  // at t0: the consistent initial state's tangent
      Eigen::VectorXd dq, dv;
      if (!objective->InitialStateTangent(static_cast<int>(j), &dq, &dv, error)) return false;
      (*design)[k] += d.part.h_q.dot(dq) + d.part.h_v.dot(dv);
    }
    if (uses_lambda)
      (*design)[k] += d.g_lambda.dot(
          MultiplierTangent(*problem.model, tangent.model, st.q, st.v, d.accel, d.lambda));
    if (!tangent.path_constraints.empty() && tangent.path_constraints[p.constraint].g)
      (*design)[k] += tangent.path_constraints[p.constraint].g(st.t, st.q, st.v, d.lambda, d.u);
  }
  return true;
}

bool ParametricPathFunctionals::IntegralRows(ParametricObjective* objective,
                                             const Eigen::VectorXd& c,
                                             const dae::Trajectory& states,
                                             const std::vector<int>& integrals,
                                             Eigen::MatrixXd* rows, std::string* error) const {
  OcpObjective& o = objective->current();
  const Problem& problem = o.problem();
  const int nc = static_cast<int>(c.size()), nd = objective->space().size();
  rows->setZero(static_cast<Eigen::Index>(integrals.size()), nc + nd);
  if (integrals.empty()) return true;
  std::vector<RunningFunction> functions;
  for (int j : integrals) functions.push_back(problem.integral_constraints[j].g);
  Eigen::MatrixXd control;
  if (!o.IntegralFunctionalGradients(functions, &control, error)) return false;
  const Eigen::VectorXd values = Values(&o, c, states);
  // The explicit parameter parts, integral df/dp dt, by the value's quadrature.
  const int nv = static_cast<int>(objective->tangents().size());
  Eigen::MatrixXd explicit_part = Eigen::MatrixXd::Zero(integrals.size(), nv);
  AugmentedSystem& aug = o.adjoint_solver().dae().augmented();
  const double horizon = problem.tf - problem.t0;
  for (const Node& n : nodes_) {
    const Eigen::VectorXd q = states.q.col(n.time_index), v = states.v.col(n.time_index);
    Eigen::VectorXd u, lambda;
    o.parameterization().Eval(c, TimeOf(problem, n.s), n.piece, &u, nullptr);
    aug.Solve(q, v, u, &lambda, nullptr);
    for (size_t k = 0; k < integrals.size(); ++k)
      for (int j = 0; j < nv; ++j) {
        const ProblemTangent& tangent = objective->tangents()[j];
        if (tangent.integral_constraints.empty() || !tangent.integral_constraints[integrals[k]].g)
          continue;
        explicit_part(k, j) += n.weight * horizon *
            tangent.integral_constraints[integrals[k]].g(TimeOf(problem, n.s), q, v, lambda, u);
      }
  }
  for (size_t k = 0; k < integrals.size(); ++k) {
    const Eigen::Index row = static_cast<Eigen::Index>(k);
    Eigen::VectorXd design;
    if (!objective->DesignGradient(o.last_integral_adjoints()[k], values[num_points() + integrals[k]],
                                   0.0, &design, error))
      return false;
    design.tail(nv) += explicit_part.row(row).transpose();
    rows->row(row).head(nc) = control.row(row);
    rows->row(row).tail(nd) = design.transpose();
  }
  return true;
}

}  // namespace ocp
