#include "dae/derivative_checker.h"

#include <cmath>
#include <cstdio>
#include <functional>

namespace dae {

namespace {

using Function = std::function<Eigen::VectorXd(const Eigen::VectorXd&)>;

// Numerical Jacobian of f at x (Richardson-extrapolated central differences).
Eigen::MatrixXd NumericalJacobian(const Function& f, const Eigen::VectorXd& x, double step) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd jac(f0.size(), x.size());
  Eigen::VectorXd xp = x;
  for (int j = 0; j < x.size(); ++j) {
    const double h = step * std::max(1.0, std::abs(x[j]));
    auto central = [&](double hh) {
      xp[j] = x[j] + hh;
      const Eigen::VectorXd fp = f(xp);
      xp[j] = x[j] - hh;
      const Eigen::VectorXd fm = f(xp);
      xp[j] = x[j];
      return Eigen::VectorXd((fp - fm) / (2.0 * hh));
    };
    jac.col(j) = (4.0 * central(0.5 * h) - central(h)) / 3.0;
  }
  return jac;
}

std::string Name(const std::vector<std::string>& names, int i, const char* prefix) {
  if (i >= 0 && i < static_cast<int>(names.size())) return names[i];
  return std::string(prefix) + std::to_string(i);
}

class Collector {
 public:
  explicit Collector(const DerivativeCheckOptions& options) : options_(options) {}

  void Compare(const std::string& block, const Eigen::MatrixXd& analytic,
               const Eigen::MatrixXd& numeric, const std::vector<std::string>& row_names,
               const std::vector<std::string>& col_names) {
    BlockCheck b;
    b.block = block;
    for (int c = 0; c < analytic.cols(); ++c) {
      for (int r = 0; r < analytic.rows(); ++r) {
        const double a = analytic(r, c), n = numeric(r, c);
        double e = std::abs(a - n) / std::max({options_.floor, std::abs(a), std::abs(n)});
        if (!std::isfinite(a) || !std::isfinite(n)) e = INFINITY;
        if (b.row < 0 || e > b.max_error) {
          b.max_error = e;
          b.row = r;
          b.col = c;
          b.analytic = a;
          b.numeric = n;
        }
      }
    }
    if (b.row >= 0) {
      b.row_name = Name(row_names, b.row, "row ");
      b.col_name = Name(col_names, b.col, "col ");
    }
    result_.max_error = std::max(result_.max_error, b.max_error);
    result_.blocks.push_back(b);
  }

  DerivativeCheckResult Finish() {
    std::string log;
    char line[512];
    std::snprintf(line, sizeof line, "%-22s %10s  %-34s %16s %16s\n", "block", "max error",
                  "worst entry (row, col)", "analytic", "numeric");
    log += line;
    for (const BlockCheck& b : result_.blocks) {
      if (b.row < 0) {
        std::snprintf(line, sizeof line, "%-22s %10s  (empty)\n", b.block.c_str(), "-");
      } else {
        const std::string entry = "(" + b.row_name + ", " + b.col_name + ")";
        std::snprintf(line, sizeof line, "%-22s %10.3e  %-34s %16.9e %16.9e\n", b.block.c_str(),
                      b.max_error, entry.c_str(), b.analytic, b.numeric);
      }
      log += line;
    }
    const BlockCheck* w = result_.worst();
    std::snprintf(line, sizeof line, "max error %.3e%s%s\n", result_.max_error, w ? " in " : "",
                  w ? w->block.c_str() : "");
    log += line;
    result_.log = log;
    return result_;
  }

 private:
  DerivativeCheckOptions options_;
  DerivativeCheckResult result_;
};

std::vector<std::string> LocalNames(int n) {
  static const char* kCoordinate[3] = {"x", "y", "theta"};
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i)
    names.push_back("body" + std::to_string(i / 3) + "." + kCoordinate[i % 3]);
  return names;
}

}  // namespace

const BlockCheck* DerivativeCheckResult::worst() const {
  const BlockCheck* w = nullptr;
  for (const BlockCheck& b : blocks) {
    if (!w || b.max_error > w->max_error) w = &b;
  }
  return w;
}

DerivativeCheckResult CheckModelDerivatives(const DescriptorModel& model, const Eigen::VectorXd& q,
                                            const Eigen::VectorXd& v, const Eigen::VectorXd& lambda,
                                            const Eigen::VectorXd& u,
                                            const DerivativeCheckOptions& options) {
  ModelData data = model.CreateData();
  model.CalcDerivatives(q, v, lambda, u, &data);
  const Eigen::MatrixXd phi_q = data.phi_q, phiT_lambda_q = data.phiT_lambda_q,
                        phi_q_v_q = data.phi_q_v_q, f_q = data.f_q, f_v = data.f_v,
                        b = model.input_matrix();

  ModelData work = model.CreateData();
  auto phi = [&](const Eigen::VectorXd& x) {
    model.Calc(x, v, u, &work);
    return work.phi;
  };
  auto phiT_lambda = [&](const Eigen::VectorXd& x) {
    model.CalcDerivatives(x, v, lambda, u, &work);
    return Eigen::VectorXd(work.phi_q.transpose() * lambda);
  };
  auto phi_q_v = [&](const Eigen::VectorXd& x) {
    model.CalcDerivatives(x, v, lambda, u, &work);
    return Eigen::VectorXd(work.phi_q * v);
  };
  auto f_of_q = [&](const Eigen::VectorXd& x) {
    model.Calc(x, v, u, &work);
    return work.f;
  };
  auto f_of_v = [&](const Eigen::VectorXd& x) {
    model.Calc(q, x, u, &work);
    return work.f;
  };
  auto f_of_u = [&](const Eigen::VectorXd& x) {
    model.Calc(q, v, x, &work);
    return work.f;
  };

  const auto qn = model.coordinate_names(), vn = model.velocity_names(),
             ln = model.multiplier_names(), un = model.input_names();
  // Rows of f are generalized forces on the coordinates: name them by coordinate.
  Collector c(options);
  c.Compare("phi_q", phi_q, NumericalJacobian(phi, q, options.step), ln, qn);
  c.Compare("phiT_lambda_q", phiT_lambda_q, NumericalJacobian(phiT_lambda, q, options.step), qn,
            qn);
  c.Compare("phi_q_v_q", phi_q_v_q, NumericalJacobian(phi_q_v, q, options.step), ln, qn);
  c.Compare("f_q", f_q, NumericalJacobian(f_of_q, q, options.step), qn, qn);
  c.Compare("f_v", f_v, NumericalJacobian(f_of_v, v, options.step), qn, vn);
  c.Compare("B", b, NumericalJacobian(f_of_u, u, options.step), qn, un);
  return c.Finish();
}

DerivativeCheckResult CheckConstraintDerivatives(const Constraint& constraint,
                                                 const Eigen::VectorXd& ql,
                                                 const DerivativeCheckOptions& options) {
  ConstraintData data;
  constraint.Calc(ql, &data);
  const int m = constraint.size(), n = static_cast<int>(ql.size());
  const auto cols = LocalNames(n);
  std::vector<std::string> rows;
  for (const auto& s : constraint.multiplier_suffixes())
    rows.push_back(constraint.name() + "." + s);

  ConstraintData work;
  Collector c(options);
  c.Compare("jac", data.jac,
            NumericalJacobian(
                [&](const Eigen::VectorXd& x) {
                  constraint.Calc(x, &work);
                  return work.phi;
                },
                ql, options.step),
            rows, cols);
  for (int i = 0; i < m; ++i) {
    const std::string block = "hess[" + std::to_string(i) + "]";
    const Eigen::MatrixXd numeric = NumericalJacobian(
        [&](const Eigen::VectorXd& x) {
          constraint.Calc(x, &work);
          return Eigen::VectorXd(work.jac.row(i).transpose());
        },
        ql, options.step);
    c.Compare(block, data.hess[i], numeric, cols, cols);
    c.Compare(block + " symmetry", data.hess[i], data.hess[i].transpose(), cols, cols);
  }
  return c.Finish();
}

DerivativeCheckResult CheckForceDerivatives(const ForceElement& force, const Eigen::VectorXd& ql,
                                            const Eigen::VectorXd& vl,
                                            const DerivativeCheckOptions& options) {
  ForceData data;
  force.Calc(ql, vl, &data);
  const int n = static_cast<int>(ql.size());
  const auto names = LocalNames(n);
  ForceData work;
  Collector c(options);
  c.Compare("d_dq", data.d_dq,
            NumericalJacobian(
                [&](const Eigen::VectorXd& x) {
                  force.Calc(x, vl, &work);
                  return work.force;
                },
                ql, options.step),
            names, names);
  c.Compare("d_dv", data.d_dv,
            NumericalJacobian(
                [&](const Eigen::VectorXd& x) {
                  force.Calc(ql, x, &work);
                  return work.force;
                },
                vl, options.step),
            names, names);
  force.Calc(ql, Eigen::VectorXd::Zero(n), &work);
  const Eigen::MatrixXd grad = NumericalJacobian(
      [&](const Eigen::VectorXd& x) {
        return Eigen::VectorXd::Constant(1, force.PotentialEnergy(x));
      },
      ql, options.step);
  c.Compare("-dV/dq at v = 0", Eigen::MatrixXd(work.force), Eigen::MatrixXd(-grad.transpose()),
            names, {"force"});
  return c.Finish();
}

}  // namespace dae
