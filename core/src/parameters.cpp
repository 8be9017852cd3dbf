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

}  // namespace

void ParamValues::fail(const std::string& name, const std::string& message) const {
  throw ValidationError(object_, prefix_ + name, message);
}

const ParamValue& ParamValues::get(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) fail(name, "is required");
  return it->second;
}

double ParamValues::number(const std::string& name) const {
  const ParamValue& v = get(name);
  if (const long long* i = std::get_if<long long>(&v)) return static_cast<double>(*i);
  return as<double>(*this, v, name, "a number");
}
double ParamValues::number(const std::string& name, double fallback) const {
  return has(name) ? number(name) : fallback;
}
long long ParamValues::integer(const std::string& name) const {
  return as<long long>(*this, get(name), name, "a whole number");
}
long long ParamValues::integer(const std::string& name, long long fallback) const {
  return has(name) ? integer(name) : fallback;
}
bool ParamValues::boolean(const std::string& name, bool fallback) const {
  return has(name) ? as<bool>(*this, get(name), name, "true or false") : fallback;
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
  if (!has(name)) return std::nullopt;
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
double ParamValues::positive(const std::string& name, double fallback) const {
  return has(name) ? positive(name) : fallback;
}
double ParamValues::non_negative(const std::string& name, double fallback) const {
  const double x = number(name, fallback);
  if (!(x >= 0)) fail(name, "must be >= 0 (got " + format_number(x) + ")");
  return x;
}

}  // namespace nefsim
