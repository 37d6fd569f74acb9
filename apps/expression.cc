#include "apps/expression.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "apps/suggest.h"

namespace apps {
namespace {

const std::vector<std::string> kFunctions = {"sqrt", "sin",  "cos", "tan",
                                             "exp",  "log", "abs", "atan2"};

bool IsNameStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool IsNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

class Parser {
 public:
  Parser(const std::string& text, const ExpressionScope& scope) : s_(text), scope_(scope) {}

  double Parse() {
    SkipSpace();
    if (AtEnd()) Fail(pos_, "empty expression");
    const double value = Expr();
    SkipSpace();
    if (!AtEnd()) Fail(pos_, std::string("unexpected '") + s_[pos_] + "'");
    return value;
  }

 private:
  [[noreturn]] void Fail(size_t at, const std::string& message) const {
    throw ExpressionError(at + 1, message);
  }
  bool AtEnd() const { return pos_ >= s_.size(); }
  void SkipSpace() {
    while (!AtEnd() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }
  bool Accept(char c) {
    SkipSpace();
    if (!AtEnd() && s_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  void Expect(char c) {
    if (!Accept(c)) {
      Fail(pos_, AtEnd() ? std::string("expected '") + c + "' at the end"
                         : std::string("expected '") + c + "', found '" + s_[pos_] + "'");
    }
  }

  double Expr() {
    double value = Term();
    for (;;) {
      if (Accept('+')) {
        value += Term();
      } else if (Accept('-')) {
        value -= Term();
      } else {
        return value;
      }
    }
  }
  double Term() {
    double value = Unary();
    for (;;) {
      if (Accept('*')) {
        value *= Unary();
      } else if (Accept('/')) {
        value /= Unary();
      } else {
        return value;
      }
    }
  }
  double Unary() {
    if (Accept('-')) return -Unary();
    if (Accept('+')) return Unary();
    return Power();
  }
  double Power() {
    const double base = Primary();
    if (Accept('^')) return std::pow(base, Unary());
    return base;
  }
  double Primary() {
    SkipSpace();
    if (AtEnd()) Fail(pos_, "expression ends too early");
    const char c = s_[pos_];
    if (c == '(') {
      ++pos_;
      const double value = Expr();
      Expect(')');
      return value;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return Number();
    if (IsNameStart(c)) return NameOrCall();
    Fail(pos_, std::string("unexpected '") + c + "'");
  }
  double Number() {
    const size_t start = pos_;
    while (!AtEnd() && (std::isdigit(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '.')) {
      ++pos_;
    }
    if (!AtEnd() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      size_t p = pos_ + 1;
      if (p < s_.size() && (s_[p] == '+' || s_[p] == '-')) ++p;
      if (p < s_.size() && std::isdigit(static_cast<unsigned char>(s_[p]))) {
        pos_ = p;
        while (!AtEnd() && std::isdigit(static_cast<unsigned char>(s_[pos_]))) ++pos_;
      }
    }
    const std::string piece = s_.substr(start, pos_ - start);
    char* end = nullptr;
    const double value = std::strtod(piece.c_str(), &end);
    if (end != piece.c_str() + piece.size() || piece == ".") {
      Fail(start, "malformed number '" + piece + "'");
    }
    if (!AtEnd() && IsNameStart(s_[pos_])) {
      Fail(pos_, "missing operator between '" + piece + "' and '" + s_[pos_] + "'");
    }
    return value;
  }
  double NameOrCall() {
    const size_t start = pos_;
    while (!AtEnd() && IsNameChar(s_[pos_])) ++pos_;
    const std::string name = s_.substr(start, pos_ - start);
    SkipSpace();
    if (!AtEnd() && s_[pos_] == '(') {
      ++pos_;
      std::vector<double> args{Expr()};
      while (Accept(',')) args.push_back(Expr());
      Expect(')');
      return Call(name, args, start);
    }
    if (name == "pi") return M_PI;
    double value = 0.0;
    if (scope_.resolve && scope_.resolve(name, &value)) return value;
    for (const std::string& f : kFunctions) {
      if (f == name) Fail(start, "function '" + name + "' needs arguments in parentheses");
    }
    std::vector<std::string> known = scope_.names ? scope_.names() : std::vector<std::string>{};
    known.push_back("pi");
    Fail(start, "unknown name '" + name + "'" + DidYouMean(name, known));
  }
  double Call(const std::string& name, const std::vector<double>& a, size_t at) const {
    const size_t want = name == "atan2" ? 2 : 1;
    bool known = false;
    for (const std::string& f : kFunctions) known = known || f == name;
    if (!known) Fail(at, "unknown function '" + name + "'" + DidYouMean(name, kFunctions));
    if (a.size() != want) {
      Fail(at, "function '" + name + "' takes " + std::to_string(want) + " argument" +
                   (want == 1 ? "" : "s") + ", got " + std::to_string(a.size()));
    }
    if (name == "sqrt") return std::sqrt(a[0]);
    if (name == "sin") return std::sin(a[0]);
    if (name == "cos") return std::cos(a[0]);
    if (name == "tan") return std::tan(a[0]);
    if (name == "exp") return std::exp(a[0]);
    if (name == "log") return std::log(a[0]);
    if (name == "abs") return std::fabs(a[0]);
    return std::atan2(a[0], a[1]);
  }

  const std::string& s_;
  const ExpressionScope& scope_;
  size_t pos_ = 0;
};

}  // namespace

double EvaluateExpression(const std::string& text, const ExpressionScope& scope) {
  return Parser(text, scope).Parse();
}

bool IsValidParameterName(const std::string& text) {
  if (text.empty() || !IsNameStart(text[0])) return false;
  for (char c : text) {
    if (!IsNameChar(c)) return false;
  }
  if (text == "pi") return false;
  for (const std::string& f : kFunctions) {
    if (f == text) return false;
  }
  return true;
}

}  // namespace apps
