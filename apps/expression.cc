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

using Code = CompiledExpression::Code;
using Op = CompiledExpression::Op;

// The value type that records: every operation appends an Op to the tape being compiled (one
// compilation at a time per thread) and stands for its result.
thread_local std::vector<Op>* recording = nullptr;

struct Recorded {
  int index = -1;
  Recorded() : Recorded(0.0) {}
  Recorded(double constant) : index(Push({Code::kConstant, -1, -1, constant})) {}  // NOLINT
  Recorded(int at, bool) : index(at) {}
  static Recorded Of(const Op& op) { return Recorded(Push(op), true); }
  static int Push(const Op& op) {
    recording->push_back(op);
    return static_cast<int>(recording->size()) - 1;
  }
  Recorded& operator+=(const Recorded& o) { return *this = Of({Code::kAdd, index, o.index}); }
  Recorded& operator-=(const Recorded& o) { return *this = Of({Code::kSub, index, o.index}); }
  Recorded& operator*=(const Recorded& o) { return *this = Of({Code::kMul, index, o.index}); }
  Recorded& operator/=(const Recorded& o) { return *this = Of({Code::kDiv, index, o.index}); }
};
Recorded operator-(const Recorded& a) { return Recorded::Of({Code::kNeg, a.index}); }
Recorded pow(const Recorded& a, const Recorded& b) { return Recorded::Of({Code::kPow, a.index, b.index}); }
Recorded atan2(const Recorded& a, const Recorded& b) {
  return Recorded::Of({Code::kAtan2, a.index, b.index});
}
Recorded sqrt(const Recorded& a) { return Recorded::Of({Code::kSqrt, a.index}); }
Recorded sin(const Recorded& a) { return Recorded::Of({Code::kSin, a.index}); }
Recorded cos(const Recorded& a) { return Recorded::Of({Code::kCos, a.index}); }
Recorded tan(const Recorded& a) { return Recorded::Of({Code::kTan, a.index}); }
Recorded exp(const Recorded& a) { return Recorded::Of({Code::kExp, a.index}); }
Recorded log(const Recorded& a) { return Recorded::Of({Code::kLog, a.index}); }

struct RecordingScope {
  std::function<bool(const std::string& name, Recorded* value)> resolve;
  std::function<std::vector<std::string>()> names;
  bool dotted_names = false;
};

// Far beyond any formula a person writes, far within the stack (a level is a few frames).
constexpr int kMaxNesting = 200;

// T: double, or design::Dual for exact derivatives (design files), or Recorded (compiling).
// Scope: ExpressionScope, DualExpressionScope or RecordingScope.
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
  // Every recursion of the grammar passes through Unary (a parenthesis, a function argument,
  // a sign, an exponent), so the depth counted here bounds the parser's stack.
  T Unary() {
    if (++depth_ > kMaxNesting) {
      Fail(pos_, "nested too deeply (more than " + std::to_string(kMaxNesting) +
                     " levels of parentheses, signs or exponents)");
    }
    const T value = SignedOperand();
    --depth_;
    return value;
  }
  T SignedOperand() {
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
  static Recorded Abs(const Recorded& x) { return Recorded::Of({Code::kAbs, x.index}); }
  bool DottedNames() const { return scope_.dotted_names; }

  const std::string& s_;
  const Scope& scope_;
  size_t pos_ = 0;
  int depth_ = 0;
};

}  // namespace

double EvaluateExpression(const std::string& text, const ExpressionScope& scope) {
  return Parser<double, ExpressionScope>(text, scope).Parse();
}

design::Dual EvaluateExpression(const std::string& text, const DualExpressionScope& scope) {
  return Parser<design::Dual, DualExpressionScope>(text, scope).Parse();
}

CompiledExpression::CompiledExpression(const std::string& text,
                                       const std::function<int(const std::string&)>& slot,
                                       const std::function<std::vector<std::string>()>& names,
                                       bool dotted_names) {
  RecordingScope scope;
  scope.resolve = [&slot](const std::string& name, Recorded* value) {
    const int k = slot(name);
    if (k < 0) return false;
    *value = Recorded::Of({Code::kSlot, k});
    return true;
  };
  scope.names = names;
  scope.dotted_names = dotted_names;
  std::vector<Op>* outer = recording;
  recording = &ops_;
  try {
    result_ = Parser<Recorded, RecordingScope>(text, scope).Parse().index;
  } catch (...) {
    recording = outer;
    throw;
  }
  recording = outer;
}

namespace {

double AbsOf(double x) { return std::fabs(x); }
design::Dual AbsOf(const design::Dual& x) { return design::abs(x); }

}  // namespace

template <class T>
T CompiledExpression::Run(const T* slots) const {
  using std::atan2;
  using std::cos;
  using std::exp;
  using std::log;
  using std::pow;
  using std::sin;
  using std::sqrt;
  using std::tan;
  std::vector<T> v(ops_.size());
  for (size_t i = 0; i < ops_.size(); ++i) {
    const Op& op = ops_[i];
    switch (op.code) {
      case Code::kConstant: v[i] = T(op.constant); break;
      case Code::kSlot: v[i] = slots[op.a]; break;
      case Code::kAdd: v[i] = v[op.a]; v[i] += v[op.b]; break;
      case Code::kSub: v[i] = v[op.a]; v[i] -= v[op.b]; break;
      case Code::kMul: v[i] = v[op.a]; v[i] *= v[op.b]; break;
      case Code::kDiv: v[i] = v[op.a]; v[i] /= v[op.b]; break;
      case Code::kNeg: v[i] = -v[op.a]; break;
      case Code::kPow: v[i] = pow(v[op.a], v[op.b]); break;
      case Code::kSqrt: v[i] = sqrt(v[op.a]); break;
      case Code::kSin: v[i] = sin(v[op.a]); break;
      case Code::kCos: v[i] = cos(v[op.a]); break;
      case Code::kTan: v[i] = tan(v[op.a]); break;
      case Code::kExp: v[i] = exp(v[op.a]); break;
      case Code::kLog: v[i] = log(v[op.a]); break;
      case Code::kAbs: v[i] = AbsOf(v[op.a]); break;
      case Code::kAtan2: v[i] = atan2(v[op.a], v[op.b]); break;
    }
  }
  return v[result_];
}

double CompiledExpression::Evaluate(const double* slots) const { return Run(slots); }
design::Dual CompiledExpression::Evaluate(const design::Dual* slots) const { return Run(slots); }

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
