#include "json_text.hpp"

#include "nefsim/core/format.hpp"

namespace nefsim::detail {
namespace {

using Json = nlohmann::ordered_json;

std::string scalar(const Json& v) {
  if (v.is_number_float()) return format_number(v.get<double>());
  // Strings are escaped by nlohmann; bytes that are not UTF-8 (a path, say) are replaced
  // rather than failing the whole file.
  return v.dump(-1, ' ', false, Json::error_handler_t::replace);
}

void write(const Json& v, std::size_t indent, std::string& out) {
  if (v.is_object()) {
    if (v.empty()) {
      out += "{}";
      return;
    }
    out += '{';
    bool first = true;
    for (const auto& [key, item] : v.items()) {
      out += first ? "\n" : ",\n";
      first = false;
      out.append(indent + 2, ' ');
      out += scalar(Json(key)) + ": ";
      write(item, indent + 2, out);
    }
    out += '\n';
    out.append(indent, ' ');
    out += '}';
  } else if (v.is_array()) {
    out += '[';
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i) out += ", ";
      write(v[i], indent, out);
    }
    out += ']';
  } else {
    out += scalar(v);
  }
}

}  // namespace

std::string json_text(const Json& value) {
  std::string out;
  write(value, 0, out);
  return out;
}

}  // namespace nefsim::detail
