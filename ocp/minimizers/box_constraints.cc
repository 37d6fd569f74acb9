#include "ocp/minimizers/box_constraints.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "common/input_error.h"

namespace ocp {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Epsilon-active tolerance as a fraction of the bound range (or of max(1, |bound|)).
constexpr double kActiveFraction = 1e-3;
}  // namespace

BoxConstraints::BoxConstraints(Eigen::VectorXd lower, Eigen::VectorXd upper)
    : lower_(std::move(lower)), upper_(std::move(upper)) {
  if (lower_.size() != upper_.size())
    throw common::InputError("bounds", "lower_bounds() has " + std::to_string(lower_.size()) +
                                        " entries, upper_bounds() " +
                                        std::to_string(upper_.size()));
  for (int i = 0; i < lower_.size(); ++i) {
    if (std::isnan(lower_[i]) || std::isnan(upper_[i]) || lower_[i] > upper_[i])
      throw common::InputError("bounds", "coefficient " + std::to_string(i) + ": lower " +
                                          std::to_string(lower_[i]) + " > upper " +
                                          std::to_string(upper_[i]) + " (or NaN)");
    if (std::isfinite(lower_[i]) || std::isfinite(upper_[i])) bounded_ = true;
  }
}

Eigen::VectorXd BoxConstraints::Project(const Eigen::VectorXd& c) const {
  if (!bounded_) return c;
  return c.cwiseMax(lower_).cwiseMin(upper_);
}

double BoxConstraints::MaxFeasibleStep(const Eigen::VectorXd& c, const Eigen::VectorXd& d) const {
  double t = kInf;
  if (!bounded_) return t;
  for (int i = 0; i < c.size(); ++i) {
    if (d[i] < 0.0 && std::isfinite(lower_[i]))
      t = std::min(t, std::max(0.0, (lower_[i] - c[i]) / d[i]));
    else if (d[i] > 0.0 && std::isfinite(upper_[i]))
      t = std::min(t, std::max(0.0, (upper_[i] - c[i]) / d[i]));
  }
  return t;
}

Eigen::VectorXd BoxConstraints::FreeMask(const Eigen::VectorXd& c, const Eigen::VectorXd& g) const {
  Eigen::VectorXd mask = Eigen::VectorXd::Ones(c.size());
  if (!bounded_) return mask;
  for (int i = 0; i < c.size(); ++i) {
    if ((c[i] <= lower_[i] && g[i] > 0.0) || (c[i] >= upper_[i] && g[i] < 0.0)) mask[i] = 0.0;
  }
  return mask;
}

Eigen::VectorXd BoxConstraints::EpsilonFreeMask(const Eigen::VectorXd& c, const Eigen::VectorXd& g,
                                                const Eigen::VectorXd& metric_gradient) const {
  Eigen::VectorXd mask = Eigen::VectorXd::Ones(c.size());
  if (!bounded_) return mask;
  for (int i = 0; i < c.size(); ++i) {
    const double l = lower_[i], u = upper_[i];
    const double scale = (std::isfinite(l) && std::isfinite(u))
                             ? u - l
                             : std::max(1.0, std::isfinite(l) ? std::abs(l) : std::abs(u));
    const double trial = std::min(u, std::max(l, c[i] - metric_gradient[i]));
    const double epsilon = std::min(kActiveFraction * scale, std::abs(c[i] - trial));
    if ((c[i] <= l + epsilon && g[i] > 0.0) || (c[i] >= u - epsilon && g[i] < 0.0)) mask[i] = 0.0;
  }
  return mask;
}

void BoxConstraints::CompleteDirection(const Eigen::VectorXd& c, const Eigen::VectorXd& g,
                                       const Eigen::VectorXd& free_mask, Eigen::VectorXd* d) const {
  if (!bounded_) return;
  for (int i = 0; i < c.size(); ++i) {
    if (free_mask[i] == 0.0) {
      // Epsilon-active: g pushes toward the near bound; go there at t = 1.
      (*d)[i] = (g[i] > 0.0 ? lower_[i] : upper_[i]) - c[i];
    } else if (((*d)[i] < 0.0 && c[i] <= lower_[i]) || ((*d)[i] > 0.0 && c[i] >= upper_[i])) {
      (*d)[i] = 0.0;
    }
  }
}

}  // namespace ocp
