#pragma once
// Expressions written as text, such as "x[0] * x[1] + sin(x[2])" or "0.5 * sin(2 * pi * t)",
// compiled once to muparser's bytecode and evaluated in place: a connection's function of its
// pre value, or a node's output of time and input. muparser stays behind this header, so
// programs built against nefsim do not need its headers.
//
// The text is muparser's language with x[i] for the i-th input value, t for time (nodes only),
// pi and e; several comma-separated expressions give several outputs ("x[0] * x[1], x[0]").
// docs/model-files.md lists the functions and operators.

#include <cstddef>
#include <optional>
#include <string>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/node_model.hpp"
#include "nefsim/core/value_function.hpp"

namespace nefsim {

/// An expression that does not compile, or whose x[i] is outside its input: the message and
/// the 0-based offset of the character in the expression's text it concerns, so that a model
/// file's loader can point at that character.
class ExpressionError : public ValidationError {
 public:
  ExpressionError(const std::string& message, std::size_t offset)
      : ValidationError("expression", "expr", message), offset_(offset) {}
  std::size_t offset() const { return offset_; }

 private:
  std::size_t offset_;
};

/// y = the expression of x, with one output per comma-separated part. With `size_in` every
/// x[i] is checked against it now; without, when the builder asks size_out(size_in) (a
/// connection's pre size is the builder's to know). `t` is not defined (a connection's
/// function has no time). The callable owns one compiled parser shared by its copies and
/// serialises calls with a mutex, so two connections built on two threads may evaluate it at
/// once; it does not allocate. Throws ExpressionError.
ValueFunction expression_function(std::string expr, std::optional<std::size_t> size_in = {});

/// A node whose output is the expression of t and, when size_in > 0, x[0 .. size_in-1] (then
/// with direct feedthrough). Each clone compiles its own parser, bound to its own variables.
/// Throws ExpressionError.
NodeModelPtr expression_node(std::string expr, std::size_t size_in);

}  // namespace nefsim
