#pragma once
// Readers of the model file's expressions, {expr: "x[0] * x[1]"} (nefsim/core/expression.hpp),
// which place an expression's error at its character in the file. Private to the frontend.

#include <optional>
#include <string>

#include "nefsim/core/node_model.hpp"
#include "nefsim/core/value_function.hpp"
#include "yaml_values.hpp"

namespace nefsim::frontend::yaml {

/// The text of the model file being loaded, while a scope is alive. A quoted, folded or block
/// scalar's characters are not at its mark plus their offset in its value; with the text they
/// are found in it.
class SourceText {
 public:
  SourceText(const std::string& text, const std::string& file);
  ~SourceText();
  SourceText(const SourceText&) = delete;
  SourceText& operator=(const SourceText&) = delete;
  /// The mark of the character at `offset` in the value of the scalar v.
  static YAML::Mark mark_of(const Value& v, std::size_t offset);

 private:
  const std::string& text_;
  const std::string& file_;
  const SourceText* previous_;
};

/// Whether v is a mapping with an `expr` key, the expression forms below.
bool is_expression(const Value& v);
/// {expr: "x[0] * x[1], x[0]", size_out: 2}: a connection's function of its (sliced) pre value;
/// size_out, if given, must be the number of comma-separated expressions.
ValueFunction read_expression_function(const Value& v);
/// {expr: "0.5 * sin(2 * pi * t) + x[0]", size_in: 1, size_out: 1}: a node's output of time
/// and, given a size_in (in the mapping or the node's own `node_size_in`; both must agree), of
/// its input.
NodeModelPtr read_expression_node(const Value& v, const std::optional<Value>& node_size_in);

}  // namespace nefsim::frontend::yaml
