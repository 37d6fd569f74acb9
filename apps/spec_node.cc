#include "apps/spec_node.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <fmt/format.h>

#include "apps/suggest.h"
#include "common/input_error.h"

namespace apps {

std::string FormatNumber(double value) {
  return std::isnan(value) ? "nan" : fmt::format("{}", value);
}

SpecNode::SpecNode(YAML::Node node, std::string file, std::string path,
                   const ExpressionScope* scope)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)), scope_(scope) {}

std::string SpecNode::where() const { return path_.empty() ? file_ : file_ + ": " + path_; }

void SpecNode::Fail(const std::string& what) const { throw common::InputError(where(), what); }

std::string SpecNode::Describe() const {
  if (!node_.IsDefined() || node_.IsNull()) return "nothing";
  if (node_.IsMap()) return "a map";
  if (node_.IsSequence()) return "a list";
  return "'" + node_.Scalar() + "'";
}

SpecNode SpecNode::Child(YAML::Node node, const std::string& key) const {
  return SpecNode(std::move(node), file_, path_.empty() ? key : path_ + "." + key, scope_);
}

void SpecNode::ExpectMap(const std::vector<std::string>& allowed) const {
  for (const auto& [key, value] : Entries()) {
    bool known = false;
    for (const std::string& a : allowed) known = known || a == key;
    if (!known) {
      value.Fail("unknown key" + DidYouMean(key, allowed) + "; allowed here: " +
                 QuotedList(allowed));
    }
  }
}

std::vector<std::pair<std::string, SpecNode>> SpecNode::Entries() const {
  if (!node_.IsMap()) Fail("expected a map (key: value), got " + Describe());
  std::vector<std::pair<std::string, SpecNode>> out;
  std::set<std::string> seen;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (!it->first.IsScalar()) Fail("map keys must be names");
    const std::string key = it->first.Scalar();
    if (!seen.insert(key).second) Child(it->second, key).Fail("duplicate key");
    out.emplace_back(key, Child(it->second, key));
  }
  return out;
}

bool SpecNode::Has(const std::string& key) const {
  if (!node_.IsMap()) return false;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) return true;
  }
  return false;
}

SpecNode SpecNode::Get(const std::string& key) const {
  if (!node_.IsMap()) Fail("expected a map (key: value), got " + Describe());
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) return Child(it->second, key);
  }
  Fail("missing field '" + key + "'");
}

std::vector<SpecNode> SpecNode::Items() const {
  if (!node_.IsSequence()) Fail("expected a list, got " + Describe());
  std::vector<SpecNode> out;
  for (size_t i = 0; i < node_.size(); ++i) out.push_back(Child(node_[i], std::to_string(i)));
  return out;
}

std::string SpecNode::String() const {
  if (!node_.IsScalar() || node_.Scalar().empty()) Fail("expected a name, got " + Describe());
  return node_.Scalar();
}

namespace {
// " (from 'm*l^2')" when the value came from an expression.
std::string Origin(const YAML::Node& node, double value) {
  const std::string text = node.Scalar();
  return text == FormatNumber(value) ? "" : " (from '" + text + "')";
}
}  // namespace

namespace {
// The expression as quoted in a message: whole when short, else the 60 characters around the
// 1-based position (a message stays one readable line).
std::string QuotedExcerpt(const std::string& text, size_t position) {
  constexpr size_t kWhole = 80, kBefore = 30, kLength = 60;
  if (text.size() <= kWhole) return "'" + text + "'";
  const size_t begin = position > kBefore ? std::min(position - kBefore, text.size() - kLength) : 0;
  return "'" + std::string(begin > 0 ? "..." : "") + text.substr(begin, kLength) +
         (begin + kLength < text.size() ? "..." : "") + "' (" + std::to_string(text.size()) +
         " characters)";
}
}  // namespace

double SpecNode::NumberIn(const ExpressionScope& scope) const {
  if (!node_.IsScalar() || node_.Scalar().empty()) Fail("expected a number, got " + Describe());
  const std::string text = node_.Scalar();
  double value = 0.0;
  try {
    value = EvaluateExpression(text, scope);
  } catch (const ExpressionError& e) {
    Fail("in " + QuotedExcerpt(text, e.position()) + " at position " +
         std::to_string(e.position()) + ": " + e.what());
  }
  return value;
}

double SpecNode::Number(bool allow_infinite) const {
  if (!node_.IsScalar() || node_.Scalar().empty()) Fail("expected a number, got " + Describe());
  const std::string text = node_.Scalar();
  // YAML's spellings of the special values, so that they get a clear message.
  static const std::set<std::string> kInf = {".inf", ".Inf", ".INF", "+.inf", "inf", "Inf"};
  static const std::set<std::string> kMinusInf = {"-.inf", "-.Inf", "-.INF", "-inf", "-Inf"};
  static const std::set<std::string> kNan = {".nan", ".NaN", ".NAN", "nan", "NaN"};
  double value = 0.0;
  if (kInf.count(text)) {
    value = std::numeric_limits<double>::infinity();
  } else if (kMinusInf.count(text)) {
    value = -std::numeric_limits<double>::infinity();
  } else if (kNan.count(text)) {
    value = std::numeric_limits<double>::quiet_NaN();
  } else {
    value = NumberIn(scope_ ? *scope_ : ExpressionScope{});
    if (scope_ && scope_->dual && scope_->tangents) {
      try {
        (*scope_->tangents)[path_] = EvaluateExpression(text, *scope_->dual).d;
      } catch (const ExpressionError& e) {
        Fail(std::string("in its derivative: ") + e.what());
      }
    }
  }
  if (std::isnan(value) || (std::isinf(value) && !allow_infinite)) {
    Fail("must be finite, got " + FormatNumber(value) + Origin(node_, value));
  }
  return value;
}


double SpecNode::Positive() const {
  const double value = Number();
  if (value <= 0.0) Fail("must be positive, got " + FormatNumber(value) + Origin(node_, value));
  return value;
}

double SpecNode::NonNegative() const {
  const double value = Number();
  if (value < 0.0) {
    Fail("must not be negative, got " + FormatNumber(value) + Origin(node_, value));
  }
  return value;
}

int SpecNode::Integer(int min_value) const {
  const double value = Number();
  if (value != std::floor(value)) Fail("must be an integer, got " + FormatNumber(value));
  if (std::fabs(value) > 1e9) Fail("must be at most 1e9 in magnitude, got " + FormatNumber(value));
  if (value < min_value) {
    Fail("must be at least " + std::to_string(min_value) + ", got " + FormatNumber(value));
  }
  return static_cast<int>(value);
}

bool SpecNode::Bool() const {
  bool value = false;
  if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, value)) {
    Fail("expected true or false, got " + Describe());
  }
  return value;
}

Eigen::Vector2d SpecNode::Vector2() const {
  if (!node_.IsSequence() || node_.size() != 2) {
    Fail("expected a list of two numbers [x, y], got " +
         (node_.IsSequence() ? "a list of " + std::to_string(node_.size()) : Describe()));
  }
  const std::vector<SpecNode> items = Items();
  return Eigen::Vector2d(items[0].Number(), items[1].Number());
}

std::vector<std::string> SpecNode::Names(const std::vector<std::string>* all) const {
  if (node_.IsScalar()) {
    const std::string name = String();
    if (all && name == "all") return *all;
    return {name};
  }
  if (!node_.IsSequence()) {
    Fail("expected a name or a list of names" + std::string(all ? " (or 'all')" : "") +
         ", got " + Describe());
  }
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (const SpecNode& item : Items()) {
    const std::string name = item.String();
    if (!seen.insert(name).second) item.Fail("'" + name + "' is listed twice");
    out.push_back(name);
  }
  if (out.empty()) Fail("the list is empty");
  return out;
}

double SpecNode::Number(const std::string& key, double fallback) const {
  return Has(key) ? Get(key).Number() : fallback;
}

std::string SpecNode::String(const std::string& key, const std::string& fallback) const {
  return Has(key) ? Get(key).String() : fallback;
}

}  // namespace apps
