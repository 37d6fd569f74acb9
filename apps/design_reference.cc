// dmoc reference on a design file: the same design problem posed on the independent
// minimal-coordinate four-bar of problems/reference/four_bar.h (closed-form loop closure,
// Newton-Euler per link; no code shared with design/) with central-difference gradients and
// solved by IPOPT, a standard NLP method. The reference knows the catalogue's four-bars by the
// file's name (ds-1, ds-5); it takes the file's start, bounds and input grid, and before solving
// checks that the file's functionals at the start design equal the reference's (an override of the
// mechanism's data that the reference does not model is an input error naming the functional).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "apps/design_file.h"
#include "common/input_error.h"
#include "optim/constrained_minimizer.h"
#include "design/design_nlp.h"
#include "problems/reference/four_bar.h"

namespace apps {

namespace {

// The cost followed by the constraints, in the design problem's order; false when the four-bar
// cannot be assembled at some grid point.
using ReferenceValues = std::function<bool(const Eigen::VectorXd& b, Eigen::VectorXd* values)>;

// DS-1 (the base length 10 as in the catalogue): the deviations P.y - b9 and -P.y - b9 at every
// grid point, the travel 4 - (x_P(last) - x_P(first)), the three crank conditions.
ReferenceValues Ds1Values(const design::InputGrid& grid) {
  return [grid](const Eigen::VectorXd& b, Eigen::VectorXd* values) {
    const problems::FourBar m = problems::Ds1FourBar(b);
    const int n = static_cast<int>(grid.alphas.size());
    values->resize(1 + 2 * n + 4);
    (*values)[0] = b[8];
    Eigen::Vector2d first, last;
    for (int j = 0; j < n; ++j) {
      const problems::FourBarState s = SolveFourBar(m, b[3] + b[4] + grid.alphas[j], 1.0, 0.0);
      if (!s.assembled) return false;
      (*values)[1 + j] = s.point.y() - b[8];
      (*values)[1 + n + j] = -s.point.y() - b[8];
      if (j == 0) first = s.point;
      last = s.point;
    }
    (*values)[1 + 2 * n] = 4.0 - (last.x() - first.x());
    (*values)[2 + 2 * n] = b[1] - b[2] + b[0] - 10.0;
    (*values)[3 + 2 * n] = b[2] - b[1] + b[0] - 10.0;
    (*values)[4 + 2 * n] = b[0] + 10.0 - b[1] - b[2];
    return true;
  };
}

// RMS over the grid (its quadrature weights over its range) of |f_o2|, |f_o4|, |f_o2 + f_o4|.
bool Ds5Rms(const Eigen::VectorXd& b, const design::InputGrid& grid, Eigen::Vector3d* rms) {
  const problems::FourBar m = problems::Ds5FourBar(b.head<3>());
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (size_t j = 0; j < grid.alphas.size(); ++j) {
    const problems::FourBarState s =
        SolveFourBar(m, grid.alphas[j], grid.rates.alpha_rate, 0.0);
    if (!s.assembled) return false;
    sum += grid.weights[j] * Eigen::Vector3d(s.f_o2.squaredNorm(), s.f_o4.squaredNorm(),
                                             (s.f_o2 + s.f_o4).squaredNorm());
  }
  *rms = (sum / grid.range()).cwiseSqrt();
  return true;
}

// DS-5: the RMS shaking force; the RMS bearing forces at O2 and O4 at most 1.25 times those of
// the file's reference design.
ReferenceValues Ds5Values(const design::InputGrid& grid, const Eigen::VectorXd& unbalanced) {
  Eigen::Vector3d ref;
  if (!Ds5Rms(unbalanced, grid, &ref)) ref.setConstant(std::nan(""));
  return [grid, ref](const Eigen::VectorXd& b, Eigen::VectorXd* values) {
    Eigen::Vector3d rms;
    if (!Ds5Rms(b, grid, &rms)) return false;
    values->resize(3);
    *values << rms[2], rms[0] - 1.25 * ref[0], rms[1] - 1.25 * ref[1];
    return true;
  };
}

class ReferenceDesignNlp : public optim::ConstrainedProblem {
 public:
  ReferenceDesignNlp(const design::DesignProblem& p, std::vector<optim::ConstraintInfo> info,
                     ReferenceValues values)
      : p_(p), info_(std::move(info)), values_(std::move(values)) {}
  int num_variables() const override { return p_.num_variables(); }
  const std::vector<optim::ConstraintInfo>& constraints() const override { return info_; }
  Eigen::VectorXd start() const override { return p_.start; }
  Eigen::VectorXd lower() const override { return p_.lower; }
  Eigen::VectorXd upper() const override { return p_.upper; }
  std::vector<std::string> variable_names() const override { return p_.variable_names; }
  bool Evaluate(const Eigen::VectorXd& b, double* cost, Eigen::VectorXd* values,
                std::string* why) override {
    ++analyses_;
    Eigen::VectorXd all;
    if (!values_(b, &all)) {
      if (why) *why = "the reference four-bar cannot be assembled";
      return false;
    }
    last_ = b;
    *cost = all[0];
    *values = all.tail(all.size() - 1);
    return true;
  }
  // Central differences, step 1e-6 max(1, |b_k|) scaled by the variable's scale.
  void Gradients(const std::vector<int>& which, Eigen::VectorXd* g, Eigen::MatrixXd* jac) override {
    Eigen::VectorXd v0;
    values_(last_, &v0);
    Eigen::MatrixXd d(v0.size(), last_.size());
    for (int k = 0; k < last_.size(); ++k) {
      const double scale = p_.scale.size() ? p_.scale[k] : 1.0;
      const double h = 1e-6 * std::max(scale, std::abs(last_[k]));
      Eigen::VectorXd bp = last_, bm = last_, vp, vm;
      bp[k] += h;
      bm[k] -= h;
      const bool plus = values_(bp, &vp), minus = values_(bm, &vm);
      if (plus && minus) {
        d.col(k) = (vp - vm) / (2 * h);
      } else {  // next to a toggle: the side that assembles
        d.col(k) = plus ? Eigen::VectorXd((vp - v0) / h) : Eigen::VectorXd((v0 - vm) / h);
      }
    }
    *g = d.row(0).transpose();
    jac->resize(which.size(), last_.size());
    for (size_t i = 0; i < which.size(); ++i) jac->row(i) = d.row(1 + which[i]);
  }
  int analyses() const override { return analyses_; }
  int adjoint_solves() const override { return 0; }

 private:
  const design::DesignProblem& p_;
  std::vector<optim::ConstraintInfo> info_;
  ReferenceValues values_;
  Eigen::VectorXd last_;
  int analyses_ = 0;
};

// The reference's values at the start design against the file's: the largest difference
// relative to max(1, |value|) must stay below 1e-8.
void CheckSameProblem(const std::string& file, ReferenceDesignNlp* reference,
                      design::MechanismDesignNlp* nlp) {
  double cost_r = 0, cost_f = 0;
  Eigen::VectorXd values_r, values_f;
  std::string why;
  if (!reference->Evaluate(reference->start(), &cost_r, &values_r, &why))
    throw common::InputError(file + ": design", "the reference at the start design: " + why);
  nlp->Evaluate(nlp->start(), &cost_f, &values_f, &why);
  auto check = [&](const std::string& name, double r, double f) {
    if (std::abs(r - f) > 1e-8 * std::max(1.0, std::abs(f)))
      throw common::InputError(file + ": design",
                               fmt::format("{} is {:.10g} in the file but {:.10g} on the reference "
                                           "four-bar: the reference does not model this file",
                                           name, f, r));
  };
  check("the cost", cost_r, cost_f);
  for (int i = 0; i < values_f.size(); ++i)
    check(nlp->constraints()[i].name, values_r[i], values_f[i]);
}

}  // namespace

int RunDesignReference(const RunOptions& options) {
  DesignFileExtras extras;
  const design::DesignProblem p = ReadDesignFile(options.file, options.overrides, &extras);
  if (!optim::HaveIpopt())
    throw common::InputError(options.file, "the design reference needs IPOPT (not built in)");
  design::MechanismDesignNlp nlp(p);
  ReferenceValues values;
  if (p.id == "ds-1" && p.num_variables() == 9 && !p.grid.periodic) {
    values = Ds1Values(p.grid);
  } else if (p.id == "ds-5" && p.num_variables() == 3 && extras.reference_design.size() == 3) {
    values = Ds5Values(p.grid, extras.reference_design);
  } else {
    throw common::InputError(options.file + ": design.name",
                             "no independent reference for design '" + p.id +
                                 "' (known: ds-1 with 9 variables, ds-5 with 3 and a "
                                 "reference_design)");
  }
  ReferenceDesignNlp reference(p, nlp.constraints(), values);
  CheckSameProblem(options.file, &reference, &nlp);
  optim::MinimizerOptions o;
  o.method = optim::MinimizerMethod::kIpopt;
  const optim::MinimizerSummary s = optim::Minimize(&reference, o);
  const std::string dir = options.out.empty() ? "out/" + p.id + "-reference" : options.out;
  std::filesystem::create_directories(dir);
  nlohmann::json j{{"problem", p.id}, {"file", options.file},
                   {"method", "reference four-bar, central differences, " + s.method},
                   {"converged", s.converged}, {"stop_reason", s.stop_reason},
                   {"cost", s.cost}, {"iterations", s.iterations}, {"analyses", s.analyses},
                   {"max_violation", s.max_violation}, {"wall_seconds", s.wall_seconds}};
  for (int k = 0; k < s.b.size(); ++k) j["design"][p.variable_names[k]] = s.b[k];
  std::ofstream(dir + "/summary.json") << j.dump(2) << "\n";
  if (!options.quiet) {
    fmt::print("{} on the reference four-bar: {} after {} iterations, {} analyses, {:.2f} s\n",
               p.id, s.stop_reason, s.iterations, s.analyses, s.wall_seconds);
    fmt::print("  {} = {:.10g}, max constraint violation {:.2g}\n", p.cost.name(), s.cost,
               s.max_violation);
    std::string b;
    for (int k = 0; k < s.b.size(); ++k) b += fmt::format(" {}={:.8g}", p.variable_names[k], s.b[k]);
    fmt::print("  design:{}\n  wrote {}/summary.json\n", b, dir);
  }
  if (!s.converged) {
    fmt::print(stderr, "error: {}: the reference NLP did not converge ({})\n", options.file,
               s.stop_reason);
    return kExitNumericalFailure;
  }
  return kExitOk;
}

}  // namespace apps
