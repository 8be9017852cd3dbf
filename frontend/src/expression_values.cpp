#include "expression_values.hpp"

#include <limits>

#include "nefsim/core/expression.hpp"

namespace nefsim::frontend::yaml {
namespace {

thread_local const SourceText* active_source = nullptr;

// Moves one character on in the text, keeping the mark's line and column.
void advance(const std::string& text, YAML::Mark& m) {
  if (text[static_cast<std::size_t>(m.pos)] == '\n') {
    ++m.line;
    m.column = 0;
  } else {
    ++m.column;
  }
  ++m.pos;
}

// A size of at least 1.
std::size_t read_size(const Value& v) {
  const int n = read_int(v);
  if (n < 1) v.fail("must be >= 1 (got " + std::to_string(n) + ")");
  return static_cast<std::size_t>(n);
}

// Runs f, turning an ExpressionError into a ModelFileError at its character of the `expr`
// string; other errors land on the string.
template <class F>
auto at_expression(const Value& expr, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const ExpressionError& e) {
    Value at = expr;
    at.mark = SourceText::mark_of(expr, e.offset());
    at.fail(e.message());
  } catch (const ModelFileError&) {
    throw;
  } catch (const Error& e) {
    expr.fail(e.what());
  }
}

// The `size_out` of an expression mapping, if given, against what the expression gives.
void check_size_out(const Fields& f, std::size_t size_out) {
  const auto v = f.get("size_out");
  if (!v) return;
  const std::size_t n = read_size(*v);
  if (n != size_out)
    v->fail("is " + std::to_string(n) + ", but the expression gives " + std::to_string(size_out) +
            (size_out == 1 ? " value" : " values (one per comma-separated part)"));
}

}  // namespace

SourceText::SourceText(const std::string& text, const std::string& file)
    : text_(text), file_(file), previous_(active_source) {
  active_source = this;
}

SourceText::~SourceText() { active_source = previous_; }

YAML::Mark SourceText::mark_of(const Value& v, std::size_t offset) {
  const std::string value = v.node.Scalar();
  const SourceText* source = active_source;
  YAML::Mark m = v.mark;
  if (!source || !v.file || *v.file != source->file_ || m.pos < 0 ||
      static_cast<std::size_t>(m.pos) >= source->text_.size()) {
    // A value set from outside the file (--set) has only its mark: past the opening quote of a
    // quoted scalar, the offset counts on one line.
    m.column += static_cast<int>(offset) + (v.node.Tag() == "!" ? 1 : 0);
    return m;
  }
  // The value's characters in order, each the next equal one in the text: what lies between
  // them is quoting, escapes, a block scalar's indicator, line breaks and indentation, and a
  // line break folded into a space stands for that space.
  const std::string& text = source->text_;
  for (std::size_t i = 0; i <= offset && i < value.size(); ++i) {
    while (static_cast<std::size_t>(m.pos) < text.size()) {
      const char c = text[static_cast<std::size_t>(m.pos)];
      if (c == value[i] || (value[i] == ' ' && c == '\n')) break;
      advance(text, m);
    }
    if (static_cast<std::size_t>(m.pos) >= text.size()) return v.mark;  // an escape: unplaced
    if (i < offset) advance(text, m);
  }
  return m;
}

bool is_expression(const Value& v) { return v.node.IsMap() && Fields(v).get("expr"); }

ValueFunction read_expression_function(const Value& v) {
  const Fields f(v);
  f.check_known({"expr", "size_out"});
  const Value expr = f.require("expr");
  const std::string text = read_string(expr);
  ValueFunction fn = at_expression(expr, [&] { return expression_function(text); });
  // The size out does not depend on the size in; the x[i] are checked when that is known.
  check_size_out(f, fn.size_out(std::numeric_limits<std::size_t>::max()));
  return fn;
}

NodeModelPtr read_expression_node(const Value& v, const std::optional<Value>& node_size_in) {
  const Fields f(v);
  f.check_known({"expr", "size_in", "size_out"});
  const Value expr = f.require("expr");
  const std::string text = read_string(expr);
  std::optional<std::size_t> size_in;
  if (node_size_in) size_in = read_size(*node_size_in);
  if (const auto inner = f.get("size_in")) {
    const std::size_t n = read_size(*inner);
    if (size_in && n != *size_in)
      inner->fail("is " + std::to_string(n) + ", but the node's size_in is " +
                  std::to_string(*size_in));
    size_in = n;
  }
  NodeModelPtr model =
      at_expression(expr, [&] { return expression_node(text, size_in.value_or(0)); });
  check_size_out(f, model->size_out());
  return model;
}

}  // namespace nefsim::frontend::yaml
