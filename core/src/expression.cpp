#include "nefsim/core/expression.hpp"

#include <muParser.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <memory>
#include <mutex>
#include <numbers>
#include <set>
#include <span>
#include <string_view>
#include <vector>

#include "nefsim/core/format.hpp"

namespace nefsim {
namespace {

// muparser's names are letters, digits and '_'; '$' is added for the names that x[i] becomes,
// which no user name can collide with because translate() refuses a '$' in the text.
constexpr const char* kNameChars =
    "0123456789_abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ$";

bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }
bool is_digit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
bool name_start(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0 || c == '_'; }
bool name_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_'; }

std::size_t skip_spaces(const std::string& s, std::size_t i) {
  while (i < s.size() && is_space(s[i])) ++i;
  return i;
}

// One x[i] of the text.
struct InputRef {
  std::string name;    // muparser's variable, "x$i$"
  std::size_t index;   // i
  std::size_t offset;  // of the x in the text
};

// muparser's text for an expression, which has no indexing: each x[i] becomes the name "x$i$",
// padded with spaces to the length of what it replaces. Every character keeps its offset, so
// the map from muparser's error positions back to the text is the identity.
struct Translation {
  std::string text;
  std::vector<InputRef> inputs;  // in text order
};

Translation translate(const std::string& expr) {
  Translation out{expr, {}};
  std::size_t i = 0;
  while (i < expr.size()) {
    const char c = expr[i];
    if (c == '$') throw ExpressionError("unexpected character '$'", i);
    if (c == '=') {
      // ==, <=, >= and != compare; muparser's =, += and the like would assign to a variable.
      if (i + 1 < expr.size() && expr[i + 1] == '=') {
        i += 2;
        continue;
      }
      if (i == 0 || std::string_view("<>!").find(expr[i - 1]) == std::string_view::npos)
        throw ExpressionError("'=' would assign, which an expression cannot (compare with ==)", i);
      ++i;
      continue;
    }
    if (!name_start(c)) {
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < expr.size() && name_char(expr[end])) ++end;
    if (end - i != 1 || c != 'x') {
      i = end;
      continue;
    }
    const std::size_t open = skip_spaces(expr, end);
    if (open == expr.size() || expr[open] != '[')
      throw ExpressionError("x is the input vector; write its values as x[0], x[1], ...", i);
    const std::size_t first = skip_spaces(expr, open + 1);
    std::size_t last = first;
    while (last < expr.size() && is_digit(expr[last])) ++last;
    const std::size_t close = skip_spaces(expr, last);
    if (last == first || close == expr.size() || expr[close] != ']')
      throw ExpressionError("expected x[i] with a whole number i >= 0", open);
    std::size_t index = 0;
    const auto [ptr, error] = std::from_chars(expr.data() + first, expr.data() + last, index);
    if (error != std::errc() || ptr != expr.data() + last)
      throw ExpressionError("index " + expr.substr(first, last - first) + " is too large", first);
    InputRef ref{"x$" + std::to_string(index) + "$", index, i};
    const std::size_t length = close + 1 - i;
    out.text.replace(i, length, ref.name + std::string(length - ref.name.size(), ' '));
    out.inputs.push_back(std::move(ref));
    i = close + 1;
  }
  return out;
}

// Fails at the first x[i] outside an input of size_in values.
void check_inputs(const std::vector<InputRef>& inputs, std::size_t size_in) {
  for (const InputRef& ref : inputs) {
    if (ref.index < size_in) continue;
    const std::string x = "x[" + std::to_string(ref.index) + "]";
    if (size_in == 0)
      throw ExpressionError(x + " is used, but there is no input (size_in 0)", ref.offset);
    throw ExpressionError(
        x + " is out of range: the input has " + std::to_string(size_in) +
            (size_in == 1 ? " value (x[0])"
                          : " values (x[0] to x[" + std::to_string(size_in - 1) + "])"),
        ref.offset);
  }
}

// muparser's message without its " at position N" (the caller places the error itself).
std::string without_position(std::string message) {
  for (const char* clause : {" found at position", " at expression position", " at position"})
    if (const auto at = message.find(clause); at != std::string::npos) message.erase(at);
  while (!message.empty() && (message.back() == '.' || is_space(message.back())))
    message.pop_back();
  return message;
}

// The last '(' that no ')' closes.
std::size_t unclosed_parenthesis(const std::string& expr) {
  std::vector<std::size_t> open;
  for (std::size_t i = 0; i < expr.size(); ++i) {
    if (expr[i] == '(') open.push_back(i);
    if (expr[i] == ')' && !open.empty()) open.pop_back();
  }
  return open.empty() ? expr.size() : open.back();
}

// A muparser token as the text has it: "x$0$" is x[0].
std::string untranslated(std::string token) {
  bool open = true;
  for (char& c : token)
    if (c == '$') {
      c = open ? '[' : ']';
      open = !open;
    }
  return token;
}

// A muparser error as an ExpressionError at the character of the text it concerns, in words
// that name the unknown name, the function or the unbalanced parenthesis.
ExpressionError compile_error(const mu::Parser::exception_type& e, const std::string& expr,
                              const mu::Parser& parser, const std::string& variables) {
  const std::size_t last = expr.empty() ? 0 : expr.size() - 1;
  std::size_t pos = std::min(static_cast<std::size_t>(std::max(e.GetPos(), 0)), last);
  const std::string& token = e.GetToken();
  const std::string shown = untranslated(token);
  switch (e.GetCode()) {
    case mu::ecEMPTY_EXPRESSION: return {"the expression is empty", 0};
    case mu::ecUNASSIGNABLE_TOKEN: {
      if (shown != token) return {"unexpected '" + shown + "' (an operator missing?)", pos};
      if (!name_start(expr[pos]))
        return {"unexpected character '" + expr.substr(pos, 1) + "'", pos};
      std::size_t end = pos;
      while (end < expr.size() && name_char(expr[end])) ++end;
      const std::string name = expr.substr(pos, end - pos);
      const std::size_t next = skip_spaces(expr, end);
      if (parser.GetFunDef().count(name))
        return {"'" + name + "' is a function: write " + name + "(...)", pos};
      if (next < expr.size() && expr[next] == '(') {
        std::vector<std::string> functions;
        for (const auto& entry : parser.GetFunDef()) functions.push_back(entry.first);
        return {"unknown function '" + name + "'; known: " + join(functions), pos};
      }
      return {"unknown variable '" + name + "'; known: " + variables, pos};
    }
    case mu::ecMISSING_PARENS:
      return {"unbalanced parentheses: this '(' is never closed", unclosed_parenthesis(expr)};
    case mu::ecUNEXPECTED_PARENS:
      return {"unbalanced parentheses: unexpected '" + expr.substr(pos, 1) + "'", pos};
    case mu::ecTOO_MANY_PARAMS:
    case mu::ecTOO_FEW_PARAMS: {
      // muparser reports the closing parenthesis; the function's name is the clearer place.
      if (const auto at = expr.rfind(token, pos); at != std::string::npos) pos = at;
      return {std::string(e.GetCode() == mu::ecTOO_MANY_PARAMS ? "too many" : "too few") +
                  " arguments for '" + token + "'",
              pos};
    }
    case mu::ecUNEXPECTED_EOF: return {"unexpected end of the expression", last};
    default: {
      std::string message = without_position(e.GetMsg());
      if (const auto at = message.find(token); !token.empty() && at != std::string::npos)
        message.replace(at, token.size(), shown);
      return {message, pos};
    }
  }
}

// One muparser parser bound to its own variables. muparser keeps their addresses, so a Compiled
// never moves or copies: a copy of a model compiles its own.
class Compiled {
 public:
  // With a time variable t (nodes) or without (functions of x); the inputs are checked
  // against size_in when it is given.
  Compiled(const std::string& expr, bool with_time, std::optional<std::size_t> size_in) {
    Translation tr = translate(expr);
    if (size_in) check_inputs(tr.inputs, *size_in);
    std::size_t size = 0;
    for (const InputRef& ref : tr.inputs) size = std::max(size, ref.index + 1);
    x_.assign(size, 0.0);
    inputs_ = std::move(tr.inputs);
    const bool any_input = !size_in || *size_in > 0;
    std::string variables = with_time ? "t, " : "";
    if (any_input) variables += "x[i], ";
    variables += "pi, e";
    try {
      parser_.DefineNameChars(kNameChars);
      parser_.DefineConst("pi", std::numbers::pi);
      parser_.DefineConst("e", std::numbers::e);
      if (with_time) parser_.DefineVar("t", &t_);
      std::set<std::string> defined;
      for (const InputRef& ref : inputs_)
        if (defined.insert(ref.name).second) parser_.DefineVar(ref.name, &x_[ref.index]);
      parser_.SetExpr(tr.text);
      // The first evaluation compiles the bytecode (and allocates); later ones do not. The
      // number of results is the number of comma-separated expressions.
      int n = 0;
      parser_.Eval(n);
      size_out_ = static_cast<std::size_t>(n);
    } catch (const mu::Parser::exception_type& e) {
      throw compile_error(e, expr, parser_, variables);
    }
  }
  Compiled(const Compiled&) = delete;
  Compiled& operator=(const Compiled&) = delete;
  Compiled(Compiled&&) = delete;
  Compiled& operator=(Compiled&&) = delete;
  ~Compiled() = default;

  std::size_t size_out() const { return size_out_; }
  const std::vector<InputRef>& inputs() const { return inputs_; }

  // out = the expression at t and in (in may be longer than the x[i] the text uses).
  void eval(double t, std::span<const double> in, std::span<double> out) {
    t_ = t;
    std::copy_n(in.begin(), std::min(in.size(), x_.size()), x_.begin());
    int n = 0;
    const double* results = parser_.Eval(n);
    std::copy_n(results, static_cast<std::size_t>(n), out.begin());
  }

 private:
  mu::Parser parser_;
  std::vector<double> x_;
  double t_ = 0.0;
  std::vector<InputRef> inputs_;
  std::size_t size_out_ = 0;
};

// A function's compiled parser and the lock its copies share.
struct SharedCompiled {
  explicit SharedCompiled(const std::string& expr, std::optional<std::size_t> size_in)
      : compiled(expr, false, size_in) {}
  std::mutex mutex;
  Compiled compiled;
};

class ExpressionNode final : public NodeModel {
 public:
  ExpressionNode(std::string expr, std::size_t size_in)
      : expr_(std::move(expr)),
        size_in_(size_in),
        compiled_(std::make_unique<Compiled>(expr_, true, size_in)) {}
  std::size_t size_in() const override { return size_in_; }
  std::size_t size_out() const override { return compiled_->size_out(); }
  bool direct_feedthrough() const override { return size_in_ > 0; }
  void output(double t, std::span<const double> in, std::span<double> out) override {
    compiled_->eval(t, in, out);
  }
  bool stateful() const override { return false; }
  std::unique_ptr<NodeModel> clone() const override {
    return std::make_unique<ExpressionNode>(expr_, size_in_);
  }
  std::string describe() const override { return "expr(" + expr_ + ")"; }

 private:
  std::string expr_;
  std::size_t size_in_;
  std::unique_ptr<Compiled> compiled_;
};

}  // namespace

ValueFunction expression_function(std::string expr, std::optional<std::size_t> size_in) {
  auto shared = std::make_shared<SharedCompiled>(expr, size_in);
  ValueFunction vf;
  vf.fn = [shared](std::span<const double> x, std::span<double> y) {
    const std::lock_guard<std::mutex> lock(shared->mutex);
    shared->compiled.eval(0.0, x, y);
  };
  vf.size_out = [shared](std::size_t n) {
    check_inputs(shared->compiled.inputs(), n);
    return shared->compiled.size_out();
  };
  vf.name = std::move(expr);
  return vf;
}

NodeModelPtr expression_node(std::string expr, std::size_t size_in) {
  return std::make_shared<ExpressionNode>(std::move(expr), size_in);
}

}  // namespace nefsim
