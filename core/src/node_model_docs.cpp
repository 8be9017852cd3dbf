#include "nefsim/core/node_model_docs.hpp"

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim {
namespace {

const char* kind_name(ParamKind k) {
  switch (k) {
    case ParamKind::number: return "number";
    case ParamKind::integer: return "integer";
    case ParamKind::boolean: return "boolean";
    case ParamKind::text: return "node name";
    case ParamKind::vector: return "list of numbers";
    case ParamKind::weights: return "number, list (diagonal) or matrix";
    case ParamKind::matrix: return "matrix (list of rows)";
    case ParamKind::records: return "list of mappings";
  }
  return "?";
}

// "[a, b, c]", appended piece by piece: GCC 12 warns falsely (-Wstringop-overflow) on
// "[" + join(...) + "]".
std::string bracketed(const std::vector<std::string>& items) {
  std::string out = "[";
  out += join(items);
  out += ']';
  return out;
}

std::string numbers(const Eigen::MatrixXd& m, Eigen::Index row) {
  std::vector<std::string> items;
  for (Eigen::Index j = 0; j < m.cols(); ++j) items.push_back(format_number(m(row, j)));
  return bracketed(items);
}

// A '|' inside a Markdown table cell ends the cell unless escaped.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

// A value as a model file would write it: 0.01, [1, 2, 3], [[1, 0], [0, 1]], true.
std::string format_param_value(const ParamValue& v) {
  if (const double* x = std::get_if<double>(&v)) return format_number(*x);
  if (const long long* i = std::get_if<long long>(&v)) return std::to_string(*i);
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const std::string* s = std::get_if<std::string>(&v)) return *s;
  // A single number stands for a list of one, or a 1 x 1 matrix, as the model-file reader takes it.
  if (const Eigen::VectorXd* x = std::get_if<Eigen::VectorXd>(&v))
    return x->size() == 1 ? format_number((*x)[0]) : numbers(x->transpose(), 0);
  if (const Eigen::MatrixXd* m = std::get_if<Eigen::MatrixXd>(&v)) {
    if (m->size() == 1) return format_number((*m)(0, 0));
    std::vector<std::string> lines;
    for (Eigen::Index i = 0; i < m->rows(); ++i) lines.push_back(numbers(*m, i));
    return bracketed(lines);
  }
  return "(a list of mappings)";
}

std::string default_cell(const ParamSpec& p) {
  if (p.required) return "required";
  if (p.default_value) {
    std::string code = "`";  // appended piece by piece, as in bracketed()
    code += format_param_value(*p.default_value);
    code += '`';
    return code;
  }
  if (!p.absent.empty()) return "none: " + p.absent;
  return "optional";
}

void rows(std::string& out, const ParamSchema& schema, const std::string& prefix) {
  for (const ParamSpec& p : schema) {
    // Appended piece by piece, as in bracketed().
    for (const std::string& piece :
         {std::string("| `"), prefix, p.name, std::string("` | "), std::string(kind_name(p.kind)),
          std::string(" | "), cell(default_cell(p)), std::string(" | "), cell(p.doc),
          std::string(" |\n")})
      out += piece;
    rows(out, p.fields, prefix + p.name + "[i].");
  }
}

}  // namespace

std::string param_table_markdown(const ParamSchema& schema) {
  std::string out = "| parameter | type | default | meaning |\n|---|---|---|---|\n";
  rows(out, schema, "");
  return out;
}

std::string node_model_markdown(const NodeModelType& type) {
  return "### `" + type.name + "`\n\n" + type.doc + ".\n\n" + param_table_markdown(type.schema) +
         "\n";
}

std::string node_models_markdown(const NodeModelRegistry& registry) {
  std::string out;
  for (const NodeModelType& t : registry.node_models()) out += node_model_markdown(t);
  return out;
}

std::string with_node_models_markdown(const std::string& doc, const std::string& doc_name,
                                      const NodeModelRegistry& registry) {
  const std::string begin_line = std::string(kNodeModelsBegin) + "\n";
  const std::size_t begin = doc.find(begin_line);
  const std::size_t end = begin == std::string::npos ? begin : doc.find(kNodeModelsEnd, begin);
  if (end == std::string::npos)
    throw Error(doc_name + ": no block between a line '" + std::string(kNodeModelsBegin) +
                "' and '" + std::string(kNodeModelsEnd) + "' to write the node models into");
  return doc.substr(0, begin + begin_line.size()) + node_models_markdown(registry) +
         doc.substr(end);
}

}  // namespace nefsim
