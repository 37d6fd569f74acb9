#include "apps/expression.h"

#include <cctype>
#include <cmath>
#include <cstdlib>

#include "apps/suggest.h"
#include "design/dual.h"

namespace apps {
namespace {

const std::vector<std::string> kFunctions = {"sqrt", "sin",  "cos", "tan",
                                             "exp",  "log", "abs", "atan2"};

bool IsNameStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool IsNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// T: double, or design::Dual for exact derivatives (design files). Scope: ExpressionScope or
// DualExpressionScope.
template <class T, class Scope>
class Parser {
 public:
  Parser(const std::string& text, const Scope& scope) : s_(text), scope_(scope) {}

  T Parse() {
    SkipSpace();
    if (AtEnd()) Fail(pos_, "empty expression");
    const T value = Expr();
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

  T Expr() {
    T value = Term();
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
  T Term() {
    T value = Unary();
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
  T Unary() {
    if (Accept('-')) return -Unary();
    if (Accept('+')) return Unary();
    return Power();
  }
  T Power() {
    const T base = Primary();
    using std::pow;
    if (Accept('^')) return pow(base, Unary());
    return base;
  }
  T Primary() {
    SkipSpace();
    if (AtEnd()) Fail(pos_, "expression ends too early");
    const char c = s_[pos_];
    if (c == '(') {
      ++pos_;
      const T value = Expr();
      Expect(')');
      return value;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return Number();
    if (IsNameStart(c)) return NameOrCall();
    Fail(pos_, std::string("unexpected '") + c + "'");
  }
  T Number() {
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
    return T(value);
  }
  T NameOrCall() {
    const size_t start = pos_;
    // Dotted names ("P.y") when the scope allows them: a '.' followed by a name character.
    while (!AtEnd() && (IsNameChar(s_[pos_]) ||
                        (DottedNames() && s_[pos_] == '.' && pos_ + 1 < s_.size() &&
                         IsNameStart(s_[pos_ + 1]))))
      ++pos_;
    const std::string name = s_.substr(start, pos_ - start);
    SkipSpace();
    if (!AtEnd() && s_[pos_] == '(') {
      ++pos_;
      std::vector<T> args{Expr()};
      while (Accept(',')) args.push_back(Expr());
      Expect(')');
      return Call(name, args, start);
    }
    if (name == "pi") return T(M_PI);
    T value = T(0.0);
    if (scope_.resolve && scope_.resolve(name, &value)) return value;
    for (const std::string& f : kFunctions) {
      if (f == name) Fail(start, "function '" + name + "' needs arguments in parentheses");
    }
    std::vector<std::string> known = scope_.names ? scope_.names() : std::vector<std::string>{};
    known.push_back("pi");
    Fail(start, "unknown name '" + name + "'" + DidYouMean(name, known));
  }
  T Call(const std::string& name, const std::vector<T>& a, size_t at) const {
    using std::atan2;
    using std::cos;
    using std::exp;
    using std::log;
    using std::sin;
    using std::sqrt;
    using std::tan;
    const size_t want = name == "atan2" ? 2 : 1;
    bool known = false;
    for (const std::string& f : kFunctions) known = known || f == name;
    if (!known) Fail(at, "unknown function '" + name + "'" + DidYouMean(name, kFunctions));
    if (a.size() != want) {
      Fail(at, "function '" + name + "' takes " + std::to_string(want) + " argument" +
                   (want == 1 ? "" : "s") + ", got " + std::to_string(a.size()));
    }
    if (name == "sqrt") return sqrt(a[0]);
    if (name == "sin") return sin(a[0]);
    if (name == "cos") return cos(a[0]);
    if (name == "tan") return tan(a[0]);
    if (name == "exp") return exp(a[0]);
    if (name == "log") return log(a[0]);
    if (name == "abs") return Abs(a[0]);
    return atan2(a[0], a[1]);
  }

  static double Abs(double x) { return std::fabs(x); }
  static design::Dual Abs(const design::Dual& x) { return design::abs(x); }
  bool DottedNames() const { return scope_.dotted_names; }

  const std::string& s_;
  const Scope& scope_;
  size_t pos_ = 0;
};

}  // namespace

double EvaluateExpression(const std::string& text, const ExpressionScope& scope) {
  return Parser<double, ExpressionScope>(text, scope).Parse();
}

design::Dual EvaluateExpression(const std::string& text, const DualExpressionScope& scope) {
  return Parser<design::Dual, DualExpressionScope>(text, scope).Parse();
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
