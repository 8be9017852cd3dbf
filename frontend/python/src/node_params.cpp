#include "node_params.hpp"

#include <pybind11/numpy.h>

#include "nefsim/core/errors.hpp"

namespace nefsim::python {
namespace {

ParamValues read_at(const py::dict& kwargs, const std::string& object, const ParamSchema& schema,
                    const std::string& prefix);

// A list of rows (2-D), as YAML's nested lists.
bool is_nested(py::handle v) {
  return py::module_::import("numpy").attr("ndim")(v).cast<int>() == 2;
}

ParamValue read_param(py::handle v, const std::string& object, const ParamSpec& spec,
                      const std::string& prefix) {
  const std::string name = prefix + spec.name;
  const auto fail = [&](const std::string& expected) {
    throw ValidationError(object, name,
                          "expected " + expected + ", got " + std::string(py::str(py::repr(v))));
  };
  switch (spec.kind) {
    case ParamKind::number:
      if (!is_number(v)) fail("a number");
      return v.cast<double>();
    case ParamKind::integer: {
      if (!is_number(v)) fail("a whole number");
      const double x = v.cast<double>();
      if (x != static_cast<double>(static_cast<long long>(x))) fail("a whole number");
      return static_cast<long long>(x);
    }
    case ParamKind::boolean:
      if (!py::isinstance<py::bool_>(v)) fail("True or False");
      return v.cast<bool>();
    case ParamKind::text:
      if (!py::isinstance<py::str>(v)) fail("a string");
      return v.cast<std::string>();
    case ParamKind::vector: return to_vector(v, object, name);
    case ParamKind::weights:
      if (is_number(v)) return Eigen::MatrixXd(Eigen::MatrixXd::Constant(1, 1, v.cast<double>()));
      if (is_nested(v)) return to_matrix(v, object, name);
      return Eigen::MatrixXd(to_vector(v, object, name).asDiagonal());
    case ParamKind::matrix: return to_matrix(v, object, name);
    case ParamKind::records: {
      if (!py::isinstance<py::sequence>(v) || py::isinstance<py::str>(v)) fail("a list of dicts");
      std::vector<ParamValues> items;
      const auto list = v.cast<py::sequence>();
      for (std::size_t i = 0; i < list.size(); ++i) {
        const py::object item = list[i];
        if (!py::isinstance<py::dict>(item))
          throw ValidationError(object, name + "[" + std::to_string(i) + "]", "expected a dict");
        items.push_back(read_at(item.cast<py::dict>(), object, spec.fields,
                                name + "[" + std::to_string(i) + "]."));
      }
      return items;
    }
  }
  fail("a value");
  return {};
}

ParamValues read_at(const py::dict& kwargs, const std::string& object, const ParamSchema& schema,
                    const std::string& prefix) {
  ParamValues out(object, prefix);
  for (const auto& [key, value] : kwargs) {
    const std::string name = py::str(key);
    const auto spec = std::find_if(schema.begin(), schema.end(),
                                   [&](const ParamSpec& s) { return s.name == name; });
    if (spec == schema.end()) {
      std::string known;
      for (const ParamSpec& s : schema) known += (known.empty() ? "" : ", ") + s.name;
      throw ValidationError(object, prefix + name, "unknown parameter (known: " + known + ")");
    }
    out.set(name, read_param(value, object, *spec, prefix));
  }
  for (const ParamSpec& s : schema)
    if (s.required && !out.has(s.name))
      throw ValidationError(object, prefix + s.name, "is required (" + s.doc + ")");
  return out;
}

}  // namespace

ParamValues read_params(const py::dict& kwargs, const std::string& object,
                        const ParamSchema& schema) {
  return read_at(kwargs, object, schema, "").with_schema(schema);
}

}  // namespace nefsim::python
