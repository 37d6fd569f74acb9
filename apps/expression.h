// Scalar expressions in problem files: numbers or formulas over named parameters,
//
//   expr    := term (('+' | '-') term)*
//   term    := unary (('*' | '/') unary)*
//   unary   := ('-' | '+') unary | power
//   power   := primary ('^' unary)?            (right-associative: 2^3^2 = 2^9, -2^2 = -4)
//   primary := number | name | name '(' expr (',' expr)* ')' | '(' expr ')'
//
// Functions: sqrt sin cos tan exp log abs atan2(y, x); the constant pi. Every other name is
// looked up in the caller's scope (the file's `parameters:`, or t in a time-dependent guess).
// A recursive-descent parser that evaluates while it parses: expressions are short and are
// evaluated once per file (or once per grid node).
#pragma once

#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "design/dual.h"

namespace apps {

// A syntax or evaluation error at a 1-based character position of the expression text.
class ExpressionError : public std::runtime_error {
 public:
  ExpressionError(size_t position, const std::string& message)
      : std::runtime_error(message), position_(position) {}
  size_t position() const { return position_; }

 private:
  size_t position_;
};

// How names are resolved: Resolve returns false for an unknown name; Names lists the known
// ones for the "did you mean" hint.
struct DualExpressionScope;
struct ExpressionScope {
  std::function<bool(const std::string& name, double* value)> resolve;
  std::function<std::vector<std::string>()> names;
  bool dotted_names = false;  // "P.y" is one name (design files' state quantities)
  // Parameter sensitivities (docs/free-time-and-codesign.md §2): when both are set, every number
  // a SpecNode reads in this scope is also evaluated over `dual` and its derivative recorded in
  // *tangents under the node's dotted path.
  const DualExpressionScope* dual = nullptr;
  std::map<std::string, double>* tangents = nullptr;
};

// The same over dual numbers: names resolve to values with derivatives (design files
// differentiate the mechanism data and functionals with respect to the design this way).
struct DualExpressionScope {
  std::function<bool(const std::string& name, design::Dual* value)> resolve;
  std::function<std::vector<std::string>()> names;
  bool dotted_names = false;
};

// Evaluates `text`. Throws ExpressionError on a syntax error, an unknown name or function, a
// wrong number of function arguments, nesting deeper than 200 levels (parentheses, signs,
// exponents: the parser is recursive and its stack is bounded). The result may be non-finite (log(-1), 1/0): callers
// decide whether that is allowed.
double EvaluateExpression(const std::string& text, const ExpressionScope& scope);
design::Dual EvaluateExpression(const std::string& text, const DualExpressionScope& scope);

// An expression parsed once into a sequence of operations over numbered slots, then evaluated on
// doubles or dual numbers with exactly the arithmetic of EvaluateExpression (the same operations
// in the same order), without parsing or looking names up again (design files evaluate their
// expressions at every grid point and in every seeded direction).
class CompiledExpression {
 public:
  // slot(name): the slot of a known name, or -1; names: the known ones for the "did you mean"
  // hint. Throws ExpressionError as EvaluateExpression does for the same text and names.
  CompiledExpression(const std::string& text, const std::function<int(const std::string&)>& slot,
                     const std::function<std::vector<std::string>()>& names, bool dotted_names);
  // slots[k]: the value of the name of slot k.
  double Evaluate(const double* slots) const;
  design::Dual Evaluate(const design::Dual* slots) const;

  enum class Code { kConstant, kSlot, kAdd, kSub, kMul, kDiv, kNeg, kPow, kSqrt, kSin, kCos,
                    kTan, kExp, kLog, kAbs, kAtan2 };
  struct Op {
    Code code;
    int a = -1, b = -1;     // operands (earlier ops), or the slot for kSlot
    double constant = 0.0;  // kConstant
  };

 private:
  template <class T>
  T Run(const T* slots) const;
  std::vector<Op> ops_;
  int result_ = -1;
};

// True when `text` is an identifier usable as a parameter name ([A-Za-z_][A-Za-z0-9_]*) and not
// a function name or pi.
bool IsValidParameterName(const std::string& text);

}  // namespace apps
