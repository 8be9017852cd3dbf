#include "node_params.hpp"

#include <cctype>

namespace nefsim::frontend::yaml {
namespace {

ParamValues read_params_at(const Value& v, const std::string& object, const ParamSchema& schema,
                           const std::vector<std::string>& also_allowed, const std::string& prefix);

ParamValue read_param(const Value& v, const std::string& object, const ParamSpec& spec,
                      const std::string& prefix) {
  switch (spec.kind) {
    case ParamKind::number: return read_double(v);
    case ParamKind::integer: return static_cast<long long>(read_int(v));
    case ParamKind::boolean: return read_bool(v);
    case ParamKind::text: return read_string(v);
    case ParamKind::vector:
      if (v.node.IsScalar()) return Eigen::VectorXd(Eigen::VectorXd::Constant(1, read_double(v)));
      return read_vector(v);
    case ParamKind::weights:
      if (v.node.IsScalar())
        return Eigen::MatrixXd(Eigen::MatrixXd::Constant(1, 1, read_double(v)));
      if (is_nested_list(v)) return read_matrix(v);
      return Eigen::MatrixXd(read_vector(v).asDiagonal());
    case ParamKind::matrix:
      if (v.node.IsScalar())
        return Eigen::MatrixXd(Eigen::MatrixXd::Constant(1, 1, read_double(v)));
      if (is_nested_list(v)) return read_matrix(v);
      return Eigen::MatrixXd(read_vector(v).transpose());
    case ParamKind::records: {
      std::vector<ParamValues> items;
      const auto list = read_list(v);
      for (std::size_t i = 0; i < list.size(); ++i)
        items.push_back(read_params_at(list[i], object, spec.fields, {},
                                       prefix + spec.name + "[" + std::to_string(i) + "]."));
      return items;
    }
  }
  v.fail("unreadable parameter");
}

// Records inside records keep their full path ("links[1].") for the factory's messages.
ParamValues read_params_at(const Value& v, const std::string& object, const ParamSchema& schema,
                           const std::vector<std::string>& also_allowed,
                           const std::string& prefix) {
  const Fields f(v);
  std::vector<std::string> allowed = also_allowed;
  for (const ParamSpec& s : schema) allowed.push_back(s.name);
  f.check_known(allowed);
  ParamValues out(object, prefix);
  for (const ParamSpec& s : schema) {
    if (const auto x = f.get(s.name)) out.set(s.name, read_param(*x, object, s, prefix));
    else if (s.required) f.require(s.name);  // fails: "missing required key"
  }
  return out;
}

}  // namespace

ParamValues read_params(const Value& v, const std::string& object, const ParamSchema& schema,
                        const std::vector<std::string>& also_allowed) {
  return read_params_at(v, object, schema, also_allowed, "").with_schema(schema);
}

Value locate(const Value& v, const std::string& path) {
  Value at = v;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '.') {
      ++i;
      continue;
    }
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || !at.node.IsSequence()) return at;
      const std::size_t index = std::stoul(path.substr(i + 1, close - i - 1));
      if (index >= at.node.size()) return at;
      at = at.at(index);
      i = close + 1;
      continue;
    }
    std::size_t end = i;
    while (end < path.size() && path[end] != '.' && path[end] != '[') ++end;
    if (!at.node.IsMap()) return at;
    const auto child = Fields(at).get(path.substr(i, end - i));
    if (!child) return at;
    at = *child;
    i = end;
  }
  return at;
}

}  // namespace nefsim::frontend::yaml
