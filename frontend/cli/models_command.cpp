#include "models_command.hpp"

#include "nefsim/core/format.hpp"

#include "nefsim/models/node_model_types.hpp"

namespace nefsim::cli {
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

// A '|' inside a Markdown table cell ends the cell unless escaped.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string numbers(const Eigen::MatrixXd& m, Eigen::Index row) {
  std::vector<std::string> items;
  for (Eigen::Index j = 0; j < m.cols(); ++j) items.push_back(format_number(m(row, j)));
  return "[" + join(items) + "]";
}

// A value as a model file would write it; a single number stands for a list of one or a 1 x 1
// matrix, as the model-file reader takes it.
std::string value_text(const ParamValue& v) {
  if (const double* x = std::get_if<double>(&v)) return format_number(*x);
  if (const long long* i = std::get_if<long long>(&v)) return std::to_string(*i);
  if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (const std::string* s = std::get_if<std::string>(&v)) return *s;
  if (const Eigen::VectorXd* x = std::get_if<Eigen::VectorXd>(&v))
    return x->size() == 1 ? format_number((*x)[0]) : numbers(x->transpose(), 0);
  if (const Eigen::MatrixXd* m = std::get_if<Eigen::MatrixXd>(&v)) {
    if (m->size() == 1) return format_number((*m)(0, 0));
    std::vector<std::string> rows;
    for (Eigen::Index i = 0; i < m->rows(); ++i) rows.push_back(numbers(*m, i));
    return "[" + join(rows) + "]";
  }
  return "(a list of mappings)";
}

std::string default_cell(const ParamSpec& p) {
  if (p.required) return "required";
  if (p.default_value) return "`" + value_text(*p.default_value) + "`";
  if (!p.absent.empty()) return "none: " + p.absent;
  return "optional";
}

void rows(std::string& out, const ParamSchema& schema, const std::string& prefix) {
  for (const ParamSpec& p : schema) {
    out += "| `" + prefix + p.name + "` | " + kind_name(p.kind) + " | " + cell(default_cell(p)) + " | " + cell(p.doc) +
           " |\n";
    rows(out, p.fields, prefix + p.name + "[i].");
  }
}

}  // namespace

std::string node_model_types_markdown() {
  std::string out;
  for (const auto& t : models::shipped_node_models().node_models()) {
    out += "### `" + t.name + "`\n\n" + t.doc + ".\n\n| parameter | type | default | meaning |\n|---|---|---|---|\n";
    rows(out, t.schema, "");
    out += "\n";
  }
  return out;
}

}  // namespace nefsim::cli
