#include "apps/repeat_expansion.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <regex>
#include <utility>

#include "apps/expression.h"
#include "apps/overrides.h"
#include "apps/spec_node.h"
#include "common/input_error.h"

namespace apps {
namespace {

std::string Trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

std::string JoinPath(const std::string& a, const std::string& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  return a + "." + b;
}

struct Binding {
  std::string name;
  long value;
};

// One `for NAME in FIRST..LAST` clause, bounds as written.
struct Clause {
  std::string name, first, last;
};

// `ITEM for i in A..B [for j in C..D ...]`, or `for i in A..B` (empty item).
struct RepeatHeader {
  std::string item;
  std::vector<Clause> clauses;
};

// True when `text` is a repeat header (it starts with "for " or contains " for "); then
// *header holds it, or *error says why it is malformed.
bool ParseRepeatHeader(const std::string& text, RepeatHeader* header, std::string* error) {
  static const std::regex kFor("\\s+for\\s+");
  static const std::regex kClause("^([A-Za-z_][A-Za-z0-9_]*)\\s+in\\s+(.+?)\\s*\\.\\.\\s*(.+?)$");
  const std::string t = Trim(text);
  std::smatch m;
  std::string clauses;
  if (t.rfind("for ", 0) == 0) {
    clauses = " " + t;
  } else if (std::regex_search(t, m, kFor)) {
    header->item = Trim(m.prefix().str());
    clauses = " " + t.substr(m.position(0));
  } else {
    return false;
  }
  error->clear();
  // Split " for a in x..y for b in ..." into its clauses.
  std::sregex_token_iterator it(clauses.begin(), clauses.end(), kFor, -1), end;
  for (++it; it != end; ++it) {
    const std::string c = Trim(*it);
    std::smatch cm;
    if (!std::regex_match(c, cm, kClause)) {
      *error = "'for " + c + "' is not a repeat clause: expected 'for NAME in FIRST..LAST'";
      return true;
    }
    header->clauses.push_back({cm[1].str(), Trim(cm[2].str()), Trim(cm[3].str())});
  }
  if (header->clauses.empty()) *error = "expected 'TEMPLATE for NAME in FIRST..LAST'";
  return true;
}

// The file's parameters, evaluated lazily for ranges and substitutions only (the section reader
// reports everything else about them).
class ParameterValues {
 public:
  ParameterValues(const YAML::Node& root, const std::string& file) : file_(file) {
    const YAML::Node p = root.IsMap() ? root["parameters"] : YAML::Node();
    if (p && p.IsMap()) {
      for (auto it = p.begin(); it != p.end(); ++it) {
        if (it->first.IsScalar()) raw_.emplace_back(it->first.Scalar(), it->second);
      }
    }
    scope_.resolve = [this](const std::string& name, double* value) {
      return Resolve(name, value);
    };
    scope_.names = [this] { return Names(); };
  }
  bool Has(const std::string& name) const {
    for (const auto& entry : raw_) {
      if (entry.first == name) return true;
    }
    return false;
  }
  bool Resolve(const std::string& name, double* value) {
    if (Has(name)) used_.insert(name);
    const auto done = values_.find(name);
    if (done != values_.end()) return *value = done->second, true;
    for (const auto& [key, node] : raw_) {
      if (key != name) continue;
      const std::string where = file_ + ": parameters." + key;
      if (!node.IsScalar()) throw common::InputError(where, "expected a number or an expression");
      for (const std::string& open : open_) {
        if (open == name) throw common::InputError(where, "circular definition");
      }
      open_.push_back(name);
      try {
        *value = EvaluateExpression(node.Scalar(), scope_);
      } catch (const ExpressionError& e) {
        throw common::InputError(where, e.what());
      }
      open_.pop_back();
      values_[name] = *value;
      return true;
    }
    return false;
  }
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const auto& entry : raw_) names.push_back(entry.first);
    return names;
  }
  // The parameters a range or substitution needed (directly or through another parameter).
  const std::set<std::string>& used() const { return used_; }

 private:
  std::string file_;
  std::set<std::string> used_;
  std::vector<std::pair<std::string, YAML::Node>> raw_;
  std::map<std::string, double> values_;
  std::vector<std::string> open_;
  ExpressionScope scope_;
};

// Where the expansion is: the expanded path, and the written one (see RepeatExpansion::Origin).
struct Context {
  std::vector<Binding> bindings;
  std::string expanded, head, bindings_text, tail;

  Context Child(const std::string& written_key, const std::string& expanded_key) const {
    Context c = *this;
    c.expanded = JoinPath(expanded, expanded_key);
    if (bindings.empty()) {
      c.head = JoinPath(head, written_key);
    } else {
      c.tail = JoinPath(tail, written_key);
    }
    return c;
  }
  // The entry generated from template `written_key` for `bound` (its expanded path is set by
  // the caller, who knows the generated key).
  Context Instance(const std::string& written_key, const std::vector<Binding>& bound) const {
    Context c = *this;
    c.head = JoinPath(JoinPath(head, tail), written_key);
    c.tail.clear();
    for (const Binding& b : bound) {
      c.bindings.push_back(b);
      c.bindings_text +=
          (c.bindings_text.empty() ? "" : ", ") + b.name + " = " + std::to_string(b.value);
    }
    return c;
  }
  std::string Written() const {
    if (bindings_text.empty()) return head;
    return head + " (" + bindings_text + ")" + (tail.empty() ? "" : ": " + tail);
  }
};

class Expander {
 public:
  Expander(const YAML::Node& root, const std::string& file,
           std::vector<RepeatExpansion::Origin>* origins)
      : file_(file), parameters_(root, file), origins_(origins) {}

  YAML::Node Expand(const YAML::Node& node, const Context& ctx) {
    if (ctx.expanded != ctx.head || !ctx.bindings.empty()) {
      origins_->push_back({ctx.expanded, ctx.head, ctx.bindings_text, ctx.tail});
    }
    if (node.IsMap()) return ExpandMap(node, ctx);
    if (node.IsSequence()) return ExpandSequence(node, ctx);
    if (node.IsScalar()) {
      YAML::Node out(Substitute(node.Scalar(), ctx));
      out.SetTag(node.Tag());
      return out;
    }
    return YAML::Clone(node);
  }
  const std::set<std::string>& used_parameters() const { return parameters_.used(); }

 private:
  [[noreturn]] void Fail(const Context& ctx, const std::string& what) const {
    const std::string written = ctx.Written();
    throw common::InputError(written.empty() ? file_ : file_ + ": " + written, what);
  }

  // Resolves the innermost index first, then the parameters.
  ExpressionScope Scope(const Context& ctx) {
    ExpressionScope scope;
    scope.resolve = [this, &ctx](const std::string& name, double* value) {
      for (auto b = ctx.bindings.rbegin(); b != ctx.bindings.rend(); ++b) {
        if (b->name == name) return *value = static_cast<double>(b->value), true;
      }
      return parameters_.Resolve(name, value);
    };
    scope.names = [this, &ctx] {
      std::vector<std::string> names = parameters_.Names();
      for (const Binding& b : ctx.bindings) names.push_back(b.name);
      return names;
    };
    return scope;
  }

  // The integer value of `text`; `label` names it in messages ("'$(2*i)'", "the last index 'N'").
  long Integer(const std::string& text, const Context& ctx, const std::string& label) {
    double v = 0;
    try {
      v = EvaluateExpression(text, Scope(ctx));
    } catch (const ExpressionError& e) {
      Fail(ctx, label + ": " + e.what());
    }
    if (!(std::fabs(v) < 1e15) || v != std::round(v)) {
      Fail(ctx, label + " must be an integer, got " + FormatNumber(v));
    }
    return static_cast<long>(v);
  }

  // Replaces $name, $(expr) and ${expr} by the integer value; $$ is a literal $.
  std::string Substitute(const std::string& text, const Context& ctx) {
    if (text.find('$') == std::string::npos) return text;
    std::string out;
    for (size_t k = 0; k < text.size(); ++k) {
      if (text[k] != '$') {
        out += text[k];
        continue;
      }
      const char next = k + 1 < text.size() ? text[k + 1] : '\0';
      if (next == '$') {
        out += '$';
        ++k;
      } else if (next == '(' || next == '{') {
        const char close = next == '(' ? ')' : '}';
        size_t depth = 0, e = k + 1;
        for (; e < text.size(); ++e) {
          if (text[e] == next) ++depth;
          if (text[e] == close && --depth == 0) break;
        }
        if (e >= text.size())
          Fail(ctx, "'" + text + "': no '" + close + "' closes the '$" + next + "'");
        out += std::to_string(
            Integer(text.substr(k + 2, e - k - 2), ctx, "'" + text.substr(k, e - k + 1) + "'"));
        k = e;
      } else if (std::isalpha(static_cast<unsigned char>(next)) || next == '_') {
        size_t e = k + 1;
        while (e < text.size() &&
               (std::isalnum(static_cast<unsigned char>(text[e])) || text[e] == '_'))
          ++e;
        out += std::to_string(
            Integer(text.substr(k + 1, e - k - 1), ctx, "'" + text.substr(k, e - k) + "'"));
        k = e - 1;
      } else {
        Fail(ctx,
             "'" + text + "': '$' must be followed by a name, '(' or '{' ('$$' for a literal $)");
      }
    }
    return out;
  }

  // Calls `emit(instance context)` once per combination of the header's clauses, outer first.
  void ForEachInstance(const RepeatHeader& h, size_t clause, const Context& at,
                       const std::string& written_key, const std::vector<Binding>& bound,
                       const std::function<void(const Context&)>& emit) {
    if (clause == h.clauses.size()) {
      emit(at.Instance(written_key, bound));
      return;
    }
    const Clause& cl = h.clauses[clause];
    // The template's path for messages, the indices bound so far for the bounds' expressions.
    Context scope_ctx = at.Child(written_key, written_key);
    for (const Binding& b : bound) scope_ctx.bindings.push_back(b);
    for (const Binding& b : scope_ctx.bindings) {
      if (b.name == cl.name) {
        Fail(scope_ctx, "index '" + cl.name + "' is already in use by an outer repeat");
      }
    }
    if (parameters_.Has(cl.name))
      Fail(scope_ctx, "index '" + cl.name + "' is also a parameter name");
    if (!IsValidParameterName(cl.name))
      Fail(scope_ctx, "'" + cl.name + "' cannot be an index name");
    const long first = Integer(cl.first, scope_ctx, "the first index '" + cl.first + "'");
    const long last = Integer(cl.last, scope_ctx, "the last index '" + cl.last + "'");
    if (last >= first && last - first + 1 > RepeatExpansion::kMaxInstances - instances_) {
      Fail(scope_ctx, "more than " + std::to_string(RepeatExpansion::kMaxInstances) +
                          " repeated entries in the file");
    }
    for (long v = first; v <= last; ++v) {
      std::vector<Binding> next = bound;
      next.push_back({cl.name, v});
      ++instances_;
      ForEachInstance(h, clause + 1, at, written_key, next, emit);
    }
  }

  // Context `c` (at the template) moved to the generated entry stored at `expanded_key`.
  static Context AtEntry(Context c, const std::string& parent_expanded,
                         const std::string& expanded_key) {
    c.expanded = JoinPath(parent_expanded, expanded_key);
    return c;
  }

  YAML::Node ExpandMap(const YAML::Node& node, const Context& ctx) {
    struct Entry {
      std::string key;
      YAML::Node key_node, value;
      bool generated;
      Context at;
    };
    std::vector<Entry> entries;
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) {
        entries.push_back({"", YAML::Clone(it->first), YAML::Clone(it->second), false, ctx});
        continue;
      }
      const std::string key = it->first.Scalar();
      RepeatHeader h;
      std::string error;
      if (!ParseRepeatHeader(key, &h, &error)) {
        const std::string k = Substitute(key, ctx);
        const Context child = ctx.Child(key, k);
        entries.push_back({k, YAML::Node(k), Expand(it->second, child), false, child});
        continue;
      }
      if (!error.empty()) Fail(ctx.Child(key, key), error);
      if (h.item.empty())
        Fail(ctx.Child(key, key), "a repeated map entry needs a key before 'for'");
      ForEachInstance(h, 0, ctx, h.item, {}, [&](const Context& instance) {
        const std::string k = Substitute(h.item, instance);
        const Context at = AtEntry(instance, ctx.expanded, k);
        entries.push_back({k, YAML::Node(k), Expand(it->second, at), true, at});
      });
    }
    std::map<std::string, int> count;
    for (const Entry& e : entries) ++count[e.key];
    YAML::Node out(YAML::NodeType::Map);
    for (const Entry& e : entries) {
      if (e.generated && count[e.key] > 1) {
        Fail(e.at, "generates the key '" + e.key + "', which this map has more than once");
      }
      out.force_insert(e.key_node, e.value);
    }
    return out;
  }

  YAML::Node ExpandSequence(const YAML::Node& node, const Context& ctx) {
    YAML::Node out(YAML::NodeType::Sequence);
    for (size_t k = 0; k < node.size(); ++k) {
      const YAML::Node item = node[k];
      const std::string written = std::to_string(k);
      RepeatHeader h;
      std::string error;
      const bool scalar_repeat = item.IsScalar() && ParseRepeatHeader(item.Scalar(), &h, &error);
      const bool item_repeat = !scalar_repeat && item.IsMap() && item.size() == 1 &&
                               item.begin()->first.IsScalar() &&
                               item.begin()->first.Scalar().rfind("for ", 0) == 0 &&
                               ParseRepeatHeader(item.begin()->first.Scalar(), &h, &error);
      if (!scalar_repeat && !item_repeat) {
        out.push_back(Expand(item, ctx.Child(written, std::to_string(out.size()))));
        continue;
      }
      if (!error.empty()) Fail(ctx.Child(written, written), error);
      if (scalar_repeat && h.item.empty()) {
        Fail(ctx.Child(written, written), "a repeated list item needs a template before 'for'");
      }
      ForEachInstance(h, 0, ctx, written, {}, [&](const Context& instance) {
        const Context at = AtEntry(instance, ctx.expanded, std::to_string(out.size()));
        if (scalar_repeat) {
          origins_->push_back({at.expanded, at.head, at.bindings_text, at.tail});
          YAML::Node s(Substitute(h.item, at));
          s.SetTag(item.Tag());
          out.push_back(s);
        } else {
          out.push_back(Expand(item.begin()->second, at));
        }
      });
    }
    return out;
  }

  std::string file_;
  ParameterValues parameters_;
  std::vector<RepeatExpansion::Origin>* origins_;
  long instances_ = 0;
};

bool IsParameterOverride(const std::string& assignment) {
  const std::string path = assignment.substr(0, assignment.find('='));
  return path == "parameters" || path.rfind("parameters.", 0) == 0;
}

}  // namespace

RepeatExpansion::RepeatExpansion(const YAML::Node& root, const std::string& file) : file_(file) {
  if (!root.IsMap()) {
    tree_ = root;
    return;
  }
  Expander expander(root, file, &origins_);
  tree_ = YAML::Node(YAML::NodeType::Map);
  for (auto it = root.begin(); it != root.end(); ++it) {
    const bool parameters = it->first.IsScalar() && it->first.Scalar() == "parameters";
    const std::string key = it->first.IsScalar() ? it->first.Scalar() : "";
    tree_.force_insert(it->first, parameters
                                      ? YAML::Clone(it->second)
                                      : expander.Expand(it->second, Context{{}, key, key, "", ""}));
  }
  used_parameters_ = expander.used_parameters();
}

std::string RepeatExpansion::WrittenWhere(const std::string& where) const {
  const std::string prefix = file_ + ": ";
  if (where.compare(0, prefix.size(), prefix) != 0) return where;
  const std::string path = where.substr(prefix.size());
  const Origin* best = nullptr;
  for (const Origin& o : origins_) {
    const bool under =
        path == o.expanded || (path.compare(0, o.expanded.size(), o.expanded) == 0 &&
                               path.size() > o.expanded.size() && path[o.expanded.size()] == '.');
    if (under && (!best || o.expanded.size() > best->expanded.size())) best = &o;
  }
  if (!best) return where;
  const std::string rest = path.substr(best->expanded.size());  // "" or ".more"
  if (best->bindings.empty()) return prefix + best->head + rest;
  const std::string tail = JoinPath(best->tail, rest.empty() ? "" : rest.substr(1));
  return prefix + best->head + " (" + best->bindings + ")" + (tail.empty() ? "" : ": " + tail);
}

ResolvedProblemTree ResolveProblemTree(YAML::Node root, const std::string& file,
                                       const std::vector<std::string>& overrides) {
  std::vector<std::string> later;
  for (const std::string& o : overrides) {
    if (IsParameterOverride(o)) {
      ApplyOverride(root, o, file);
    } else {
      later.push_back(o);
    }
  }
  ResolvedProblemTree resolved{RepeatExpansion(root, file), YAML::Node()};
  resolved.tree = resolved.expansion.tree();
  for (const std::string& o : later) ApplyOverride(resolved.tree, o, file);
  return resolved;
}

ProblemSpec ExpandAndParse(
    YAML::Node root, const std::string& file, const std::vector<std::string>& overrides,
    const std::function<ProblemSpec(const YAML::Node&, const std::string&)>& parse) {
  const ResolvedProblemTree resolved = ResolveProblemTree(std::move(root), file, overrides);
  try {
    ProblemSpec spec = parse(resolved.tree, file);
    // A parameter that only a range or a substitution uses is used too.
    std::vector<std::string>& unused = spec.unused_parameters;
    unused.erase(std::remove_if(unused.begin(), unused.end(),
                                [&](const std::string& name) {
                                  return resolved.expansion.used_parameters().count(name) > 0;
                                }),
                 unused.end());
    return spec;
  } catch (const common::InputError& e) {
    const std::string where = resolved.expansion.WrittenWhere(e.where());
    if (where == e.where()) throw;
    throw common::InputError(where, e.problem());
  }
}

}  // namespace apps
