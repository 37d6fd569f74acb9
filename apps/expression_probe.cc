#include "apps/expression_probe.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "apps/expression.h"

namespace apps {
namespace {

constexpr int kSamples = 8;
constexpr double kFitTolerance = 1e-9;

}  // namespace

std::vector<std::string> MultiplierNames(const ProblemSpec& s) {
  std::vector<std::string> out;
  for (const JointSpec& j : s.joints) {
    const std::vector<const char*> suffixes =
        j.type == JointType::kRevolute        ? std::vector<const char*>{"fx", "fy"}
        : j.type == JointType::kTranslational ? std::vector<const char*>{"fn", "m"}
                                              : std::vector<const char*>{"f"};
    for (const char* x : suffixes) out.push_back(j.name + "." + x);
  }
  return out;
}

ExpressionProbe::ExpressionProbe(const ProblemSpec& s, bool vary_parameters) {
  std::vector<double> scale;  // half-width of each sampled name's interval
  auto add = [&](const std::vector<std::string>& names, double half_width) {
    for (const std::string& n : names) {
      names_.push_back(n);
      scale.push_back(half_width);
    }
  };
  add(s.CoordinateNames(), 2.0);
  add(s.VelocityNames(), 2.0);
  add(MultiplierNames(s), 40.0);
  add(s.InputNames(), 5.0);
  add({"t"}, 2.0);
  for (const VariableSpec& v : s.variables) add({v.name}, 2.0);
  sampled_ = static_cast<int>(names_.size());
  std::vector<double> constants;
  for (const auto& [name, value] : s.parameters) {
    names_.push_back(name);
    constants.push_back(value);
  }
  std::mt19937 rng(20261220);
  for (int k = 0; k < kSamples; ++k) {
    std::vector<double> x(names_.size());
    for (int i = 0; i < sampled_; ++i)
      x[i] = std::uniform_real_distribution<double>(-scale[i], scale[i])(rng);
    for (size_t i = 0; i < constants.size(); ++i) {
      const double c = constants[i];
      x[sampled_ + i] = vary_parameters ? c + std::uniform_real_distribution<double>(-1.0, 1.0)(rng) *
                                                  std::max(1.0, std::fabs(c))
                                        : c;
    }
    samples_.push_back(std::move(x));
  }
}

std::vector<double> ExpressionProbe::Values(const std::string& text) const {
  const auto slot = [&](const std::string& name) {
    const auto it = std::find(names_.begin(), names_.end(), name);
    return it == names_.end() ? -1 : static_cast<int>(it - names_.begin());
  };
  const auto names = [&] { return names_; };
  const CompiledExpression code(text, slot, names, true);
  std::vector<double> g;
  for (const std::vector<double>& x : samples_) g.push_back(code.Evaluate(x.data()));
  return g;
}

std::vector<double> ExpressionProbe::Column(const std::string& name) const {
  const auto it = std::find(names_.begin(), names_.begin() + sampled_, name);
  std::vector<double> out;
  if (it == names_.begin() + sampled_) return out;
  const size_t k = static_cast<size_t>(it - names_.begin());
  for (const std::vector<double>& x : samples_) out.push_back(x[k]);
  return out;
}

std::vector<double> ExpressionProbe::ForceNorm(const std::string& joint) const {
  const std::vector<double> fx = Column(joint + ".fx"), fy = Column(joint + ".fy");
  std::vector<double> out;
  for (size_t k = 0; k < fx.size() && k < fy.size(); ++k) out.push_back(std::hypot(fx[k], fy[k]));
  return out;
}

std::optional<AffineFit> ExpressionProbe::Fit(const std::vector<double>& g,
                                              const std::vector<double>& c) {
  if (g.size() != c.size() || g.size() < 2) return std::nullopt;
  if (!(std::isfinite(g[0]) && std::isfinite(g[1])) || c[0] == c[1]) return std::nullopt;
  const double a = (g[1] - g[0]) / (c[1] - c[0]), b = g[0] - a * c[0];
  if (!(std::fabs(a) > 1e-12)) return std::nullopt;
  for (size_t k = 0; k < g.size(); ++k)
    if (!(std::fabs(g[k] - (a * c[k] + b)) <= kFitTolerance * std::max(1.0, std::fabs(g[k]))))
      return std::nullopt;
  return AffineFit{a, b};
}

}  // namespace apps
