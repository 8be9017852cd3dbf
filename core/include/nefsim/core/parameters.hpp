#pragma once
// Structured parameters of node models (plants, controllers): a schema that a model type
// declares, and the typed values read against it. The model-file loader reads any schema
// from YAML with file:line:col errors, so a model type never sees YAML; the values' accessors
// throw ValidationError naming the parameter, which the loader relocates to that field.

#include <map>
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

struct ParamSpec {
  ParamSpec(std::string name_, ParamKind kind_, bool required_, std::string doc_, std::vector<ParamSpec> fields_ = {})
      : name(std::move(name_)), kind(kind_), required(required_), doc(std::move(doc_)), fields(std::move(fields_)) {}
  std::string name;
  ParamKind kind = ParamKind::number;
  bool required = false;     // else optional: absent unless the model file sets it
  std::string doc;           // one line for docs and error messages
  std::vector<ParamSpec> fields;  // records only
};
using ParamSchema = std::vector<ParamSpec>;

class ParamValues;
using ParamValue = std::variant<double, long long, bool, std::string, Eigen::VectorXd, Eigen::MatrixXd,
                                std::vector<ParamValues>>;

/// The parameters given for one object. `object` names it in errors ("cart_pendulum");
/// `prefix` is the path of these values inside their parent ("links[1].") for records.
class ParamValues {
 public:
  ParamValues() = default;
  ParamValues(std::string object, std::string prefix = "") : object_(std::move(object)), prefix_(std::move(prefix)) {}

  void set(const std::string& name, ParamValue v) { values_[name] = std::move(v); }
  bool has(const std::string& name) const { return values_.count(name) != 0; }
  const std::string& object() const { return object_; }

  double number(const std::string& name) const;
  double number(const std::string& name, double fallback) const;
  long long integer(const std::string& name) const;
  long long integer(const std::string& name, long long fallback) const;
  bool boolean(const std::string& name, bool fallback) const;
  const std::string& text(const std::string& name) const;
  Eigen::VectorXd vector(const std::string& name) const;
  std::optional<Eigen::VectorXd> optional_vector(const std::string& name) const;
  Eigen::MatrixXd matrix(const std::string& name) const;
  const std::vector<ParamValues>& records(const std::string& name) const;

  /// A positive number (fails with a message naming the parameter otherwise).
  double positive(const std::string& name) const;
  double positive(const std::string& name, double fallback) const;
  double non_negative(const std::string& name, double fallback) const;

  /// Throws ValidationError(object, prefix + name, message): for checks made by the model.
  [[noreturn]] void fail(const std::string& name, const std::string& message) const;

 private:
  const ParamValue& get(const std::string& name) const;
  std::string object_, prefix_;
  std::map<std::string, ParamValue> values_;
};

}  // namespace nefsim
