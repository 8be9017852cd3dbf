#pragma once
// Typed reads of YAML values for the model-file loader. Every value carries where it came
// from (file, yaml-cpp mark, path such as "ensembles[0].n_neurons") and the object it
// belongs to ("ensemble 'a'"), so that any failure becomes one ModelFileError pointing at
// the offending node. Private to the frontend.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/frontend/network.hpp"

namespace nefsim::frontend::yaml {

/// Values set from outside the file (`--set`, a sweep's axes) name their own origin in
/// errors instead of the file: while a scope is alive, a value whose node is one of these
/// reports "<origin>:line:col", counted in its own text, and so do its children.
class OverrideOrigins {
 public:
  explicit OverrideOrigins(std::vector<std::pair<YAML::Node, std::string>> origins);
  ~OverrideOrigins();
  OverrideOrigins(const OverrideOrigins&) = delete;
  OverrideOrigins& operator=(const OverrideOrigins&) = delete;
  /// The origin of `node` if it was set from outside, else `fallback` (its parent's file).
  static const std::string* file_of(const YAML::Node& node, const std::string* fallback);

 private:
  std::vector<std::pair<YAML::Node, std::string>> origins_;
  const OverrideOrigins* previous_;
};

/// A YAML::Node whose assignment rebinds the handle. yaml-cpp's Node::operator= makes the node it
/// points to refer to the other, so the document itself changes: the error locator's walk
/// (at = child) rewrote the model it walked.
class NodeHandle : public YAML::Node {
 public:
  NodeHandle() = default;
  // Implicit, as the YAML::Node it stands for.
  NodeHandle(const YAML::Node& n) : YAML::Node(n) {}  // NOLINT(google-explicit-constructor)
  NodeHandle(const NodeHandle&) = default;
  NodeHandle& operator=(const NodeHandle& other) {
    if (this != &other) reset(other);
    return *this;
  }
  NodeHandle& operator=(const YAML::Node& other) {
    reset(other);
    return *this;
  }
  ~NodeHandle() = default;
};

/// A YAML node and its position in the model file.
// Its implicit move assignment copies the NodeHandle, which throws only yaml-cpp's InvalidNode
// for a node looked up and not found; no such node is assigned, and nothing needs the move to
// be noexcept (a vector of Values copies them when it grows, a handle and a few strings).
struct Value {  // NOLINT(bugprone-exception-escape)
  NodeHandle node;
  const std::string* file = nullptr;
  YAML::Mark mark;
  std::string path;   // "ensembles[0].n_neurons"
  std::string owner;  // "ensemble 'a'", prefixed to messages; empty at the top level

  [[noreturn]] void fail(const std::string& message) const;
  /// The i-th element of a sequence.
  Value at(std::size_t i) const;
  SourceLocation location() const;

  /// Runs f and turns a nefsim::Error thrown by a core constructor (a ValidationError such
  /// as "synapse.tau: must be > 0") into a ModelFileError at this value. ModelFileErrors
  /// pass through, so an inner, more precise location wins.
  template <class F>
  auto guard(F&& f) const -> decltype(f()) {
    try {
      return f();
    } catch (const ModelFileError&) {
      throw;
    } catch (const Error& e) {
      fail(e.what());
    }
  }
};

/// The keys of a mapping, checked against the keys a schema allows.
class Fields {
 public:
  /// Fails unless `value` is a mapping without duplicate keys.
  explicit Fields(const Value& value);
  /// Fails at the first key not in `allowed`, suggesting the closest allowed one.
  void check_known(const std::vector<std::string>& allowed) const;
  void set_owner(const std::string& owner);

  std::optional<Value> get(std::string_view key) const;
  /// Fails at the mapping when the key is missing.
  Value require(std::string_view key) const;
  const Value& self() const { return self_; }
  std::size_t size() const { return entries_.size(); }
  /// The keys and values in file order.
  const std::vector<std::pair<Value, Value>>& entries() const { return entries_; }

  /// Like Value::guard, but a ValidationError lands on the field named by its attribute
  /// (frontend setters and neuron parameters name their YAML key), or on the mapping when
  /// there is no such field.
  template <class F>
  auto guard(F&& f) const -> decltype(f()) {
    try {
      return f();
    } catch (const ModelFileError&) {
      throw;
    } catch (const ValidationError& e) {
      if (const auto field = get(e.attr())) field->fail(e.message());
      self_.fail(e.what());
    } catch (const Error& e) {
      self_.fail(e.what());
    }
  }

 private:
  Value self_;
  std::vector<std::pair<Value, Value>> entries_;  // key, value
};

/// "a mapping", "a list", "nothing (null)" or the scalar in quotes, for "expected X, got Y".
std::string describe(const YAML::Node& node);
/// "'x' (did you mean 'y'?)" or "'x'", for messages about unknown names.
std::string with_suggestion(std::string_view word, const std::vector<std::string>& candidates);

/// Fails unless `word` is one of `known` ("unknown <what> 'x' (did you mean 'y'?); known: ...").
void check_choice(const Value& v, const std::string& word, const std::vector<std::string>& known,
                  const std::string& what);
/// The only entry of a one-key mapping such as {uniform: [-1, 1]}: its key, which must be one
/// of `kinds`, and its value.
std::pair<std::string, Value> single_entry(const Value& v, const std::vector<std::string>& kinds,
                                           const std::string& what);

bool is_null(const Value& v);
int read_int(const Value& v);
std::uint64_t read_uint64(const Value& v);  // rejects negative values
double read_double(const Value& v);         // finite
double read_positive(const Value& v);       // finite and > 0
bool read_bool(const Value& v);
std::string read_string(const Value& v);
/// The elements of a sequence (fails on anything else).
std::vector<Value> read_list(const Value& v);
/// A list of numbers.
Eigen::VectorXd read_vector(const Value& v);
/// A list of equally long lists of numbers, as rows.
Eigen::MatrixXd read_matrix(const Value& v);
/// True when v is a sequence whose first element is a sequence (a matrix, not a vector).
bool is_nested_list(const Value& v);

}  // namespace nefsim::frontend::yaml
