#pragma once
// Structured parameters of node models (plants, controllers): a schema that a model type
// declares, and the typed values read against it. The model-file loader reads any schema
// from YAML with file:line:col errors, so a model type never sees YAML; the values' accessors
// throw ValidationError naming the parameter, which the loader relocates to that field.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Dense>

namespace nefsim {

enum class ParamKind {
  number,   // a finite number
  integer,  // a whole number
  boolean,
  text,     // a string, e.g. the name of another node
  vector,   // a list of numbers (a single number is a list of one)
  weights,  // a number (1x1), a list (its diagonal) or a list of rows: cost matrices Q, R
  matrix,   // a list of rows, or a list of numbers (one row)
  records,  // a list of mappings, each read with `fields`
};

class ParamValues;
using ParamValue = std::variant<double, long long, bool, std::string, Eigen::VectorXd,
                                Eigen::MatrixXd, std::vector<ParamValues>>;

// ParamValues before ParamSpec: a Default holds a ParamValue, a variant whose
// std::vector<ParamValues> clang (with libstdc++) needs complete to tell whether the variant is
// trivially destructible.
struct ParamSpec;
using ParamSchema = std::vector<ParamSpec>;

/// The parameters given for one object. `object` names it in errors ("cart_pendulum");
/// `prefix` is the path of these values inside their parent ("links[1].") for records. Read
/// against a schema (with_schema), an absent parameter reads as its spec's default.
class ParamValues {
 public:
  ParamValues() = default;
  explicit ParamValues(std::string object, std::string prefix = "")
      : object_(std::move(object)), prefix_(std::move(prefix)) {}

  void set(const std::string& name, ParamValue v) { values_[name] = std::move(v); }
  /// Whether the parameter is given (a default does not count).
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  const std::string& object() const { return object_; }
  /// These values with their absent parameters reading as `schema`'s defaults (records' items
  /// as their fields').
  ParamValues with_schema(const ParamSchema& schema) const;

  // The given value, else the schema's default; fails "is required" when there is neither.
  double number(const std::string& name) const;
  long long integer(const std::string& name) const;
  bool boolean(const std::string& name) const;
  const std::string& text(const std::string& name) const;
  Eigen::VectorXd vector(const std::string& name) const;
  /// nullopt when there is neither a value nor a default.
  std::optional<Eigen::VectorXd> optional_vector(const std::string& name) const;
  Eigen::MatrixXd matrix(const std::string& name) const;
  const std::vector<ParamValues>& records(const std::string& name) const;

  /// A positive number (fails with a message naming the parameter otherwise).
  double positive(const std::string& name) const;
  double non_negative(const std::string& name) const;

  /// Throws ValidationError(object, prefix + name, message): for checks made by the model.
  [[noreturn]] void fail(const std::string& name, const std::string& message) const;

 private:
  /// The given value or the default; nullptr when there is neither.
  const ParamValue* find(const std::string& name) const;
  const ParamValue& get(const std::string& name) const;
  std::string object_, prefix_;
  std::map<std::string, ParamValue> values_;
  // Shared, not held: ParamSpec is incomplete here (its default holds a ParamValue), and the
  // records' items of a long list share their fields' schema.
  std::shared_ptr<const ParamSchema> schema_;
};

/// The value an optional parameter reads as when the model file leaves it out.
struct Default {
  ParamValue value;
};
/// An optional parameter without a default value: what leaving it out means ("no limit").
struct WhenAbsent {
  std::string meaning;
};

struct ParamSpec {
  /// Required, or optional with neither a default nor a stated meaning of its absence.
  ParamSpec(std::string name, ParamKind kind, bool required, std::string doc,
            std::vector<ParamSpec> fields = {});
  /// Optional, read as `d.value` when absent; throws nefsim::Error when that value is not of
  /// `kind`.
  ParamSpec(std::string name, ParamKind kind, Default d, std::string doc);
  /// Optional without a default: the model tells absence apart (`ParamValues::has`).
  ParamSpec(std::string name, ParamKind kind, WhenAbsent absent, std::string doc);
  std::string name;
  ParamKind kind = ParamKind::number;
  bool required = false;                    // else optional: absent unless the model file sets it
  std::optional<ParamValue> default_value;  // optional only: what an absent parameter reads as
  std::string absent;                       // optional without a default: what leaving it out means
  std::string doc;                          // one line for docs and error messages
  std::vector<ParamSpec> fields;            // records only
};

}  // namespace nefsim
