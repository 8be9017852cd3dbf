#include "nefsim/core/parameters.hpp"

#include <cmath>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim {
namespace {

template <class T>
const T& as(const ParamValues& p, const ParamValue& v, const std::string& name, const char* what) {
  if (const T* x = std::get_if<T>(&v)) return *x;
  p.fail(name, std::string("expected ") + what);
}

// Whether v holds what a model file gives for `kind` (what the reader stores for it).
bool of_kind(const ParamValue& v, ParamKind kind) {
  switch (kind) {
    case ParamKind::number: return std::holds_alternative<double>(v);
    case ParamKind::integer: return std::holds_alternative<long long>(v);
    case ParamKind::boolean: return std::holds_alternative<bool>(v);
    case ParamKind::text: return std::holds_alternative<std::string>(v);
    case ParamKind::vector: return std::holds_alternative<Eigen::VectorXd>(v);
    case ParamKind::weights:
    case ParamKind::matrix: return std::holds_alternative<Eigen::MatrixXd>(v);
    case ParamKind::records: return false;  // a list of records has no default
  }
  return false;
}

}  // namespace

ParamSpec::ParamSpec(std::string name_, ParamKind kind_, bool required_, std::string doc_,
                     std::vector<ParamSpec> fields_)
    : name(std::move(name_)),
      kind(kind_),
      required(required_),
      doc(std::move(doc_)),
      fields(std::move(fields_)) {}

ParamSpec::ParamSpec(std::string name_, ParamKind kind_, Default d, std::string doc_)
    : name(std::move(name_)), kind(kind_), default_value(std::move(d.value)), doc(std::move(doc_)) {
  if (!of_kind(*default_value, kind))
    throw Error("parameter '" + name + "': its default is not of its kind");
}

ParamSpec::ParamSpec(std::string name_, ParamKind kind_, WhenAbsent absent_, std::string doc_)
    : name(std::move(name_)),
      kind(kind_),
      absent(std::move(absent_.meaning)),
      doc(std::move(doc_)) {}

ParamValues ParamValues::with_schema(const ParamSchema& schema) const {
  ParamValues out = *this;
  out.schema_ = std::make_shared<const ParamSchema>(schema);
  for (const ParamSpec& s : schema) {
    const auto it = out.values_.find(s.name);
    if (s.kind != ParamKind::records || it == out.values_.end()) continue;
    if (auto* items = std::get_if<std::vector<ParamValues>>(&it->second))
      for (ParamValues& item : *items) item = item.with_schema(s.fields);
  }
  return out;
}

void ParamValues::fail(const std::string& name, const std::string& message) const {
  throw ValidationError(object_, prefix_ + name, message);
}

const ParamValue* ParamValues::find(const std::string& name) const {
  if (const auto it = values_.find(name); it != values_.end()) return &it->second;
  if (schema_)
    for (const ParamSpec& s : *schema_)
      if (s.name == name && s.default_value) return &*s.default_value;
  return nullptr;
}

const ParamValue& ParamValues::get(const std::string& name) const {
  const ParamValue* v = find(name);
  if (!v) fail(name, "is required");
  return *v;
}

double ParamValues::number(const std::string& name) const {
  const ParamValue& v = get(name);
  if (const long long* i = std::get_if<long long>(&v)) return static_cast<double>(*i);
  return as<double>(*this, v, name, "a number");
}
long long ParamValues::integer(const std::string& name) const {
  return as<long long>(*this, get(name), name, "a whole number");
}
bool ParamValues::boolean(const std::string& name) const {
  return as<bool>(*this, get(name), name, "true or false");
}
const std::string& ParamValues::text(const std::string& name) const {
  return as<std::string>(*this, get(name), name, "a name");
}
Eigen::VectorXd ParamValues::vector(const std::string& name) const {
  const ParamValue& v = get(name);
  if (const double* x = std::get_if<double>(&v)) return Eigen::VectorXd::Constant(1, *x);
  return as<Eigen::VectorXd>(*this, v, name, "a list of numbers");
}
std::optional<Eigen::VectorXd> ParamValues::optional_vector(const std::string& name) const {
  if (!find(name)) return std::nullopt;
  return vector(name);
}
Eigen::MatrixXd ParamValues::matrix(const std::string& name) const {
  const ParamValue& v = get(name);
  if (const double* x = std::get_if<double>(&v)) return Eigen::MatrixXd::Constant(1, 1, *x);
  return as<Eigen::MatrixXd>(*this, v, name, "a matrix (a list of rows)");
}
const std::vector<ParamValues>& ParamValues::records(const std::string& name) const {
  return as<std::vector<ParamValues>>(*this, get(name), name, "a list of mappings");
}

double ParamValues::positive(const std::string& name) const {
  const double x = number(name);
  if (!(x > 0)) fail(name, "must be > 0 (got " + format_number(x) + ")");
  return x;
}
double ParamValues::non_negative(const std::string& name) const {
  const double x = number(name);
  if (!(x >= 0)) fail(name, "must be >= 0 (got " + format_number(x) + ")");
  return x;
}

}  // namespace nefsim
