#include "models_command.hpp"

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

void rows(std::string& out, const ParamSchema& schema, const std::string& prefix) {
  for (const ParamSpec& p : schema) {
    out += "| `" + prefix + p.name + "` | " + kind_name(p.kind) + " | " + (p.required ? "required" : "optional") + " | " +
           cell(p.doc) + " |\n";
    rows(out, p.fields, prefix + p.name + "[i].");
  }
}

}  // namespace

std::string node_model_types_markdown() {
  std::string out;
  for (const auto& t : models::shipped_node_models().node_models()) {
    out += "### `" + t.name + "`\n\n" + t.doc + ".\n\n| parameter | type | | meaning |\n|---|---|---|---|\n";
    rows(out, t.schema, "");
    out += "\n";
  }
  return out;
}

}  // namespace nefsim::cli
