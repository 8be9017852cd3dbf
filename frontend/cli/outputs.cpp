#include "outputs.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "nefsim/core/errors.hpp"

namespace nefsim::cli {

std::string json_array(const std::vector<std::string>& items) {
  std::string s = "[";
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i];
  return s + "]";
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

JsonObject& JsonObject::add(const std::string& key, double v) {
  // JSON has no NaN or infinity; null says "no value" without breaking parsers.
  return add_raw(key, std::isfinite(v) ? format_number(v) : "null");
}

JsonObject& JsonObject::add(const std::string& key, std::uint64_t v) {
  return add_raw(key, std::to_string(v));
}

JsonObject& JsonObject::add(const std::string& key, const std::string& v) {
  return add_raw(key, json_string(v));
}

JsonObject& JsonObject::add_raw(const std::string& key, const std::string& json) {
  fields_.emplace_back(key, json);
  return *this;
}

std::string JsonObject::str(int indent) const {
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  std::string out = "{";
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    out += (i ? ",\n" : "\n") + pad + json_string(fields_[i].first) + ": ";
    // Nested objects are re-indented so the whole document reads as one tree.
    std::string value = fields_[i].second;
    for (std::size_t p = 0; (p = value.find('\n', p)) != std::string::npos; p += 1 + pad.size())
      value.insert(p + 1, pad);
    out += value;
  }
  return out + (fields_.empty() ? "}" : "\n" + std::string(static_cast<std::size_t>(indent), ' ') + "}");
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw Error("cannot write '" + tmp + "': " + std::strerror(errno));
    f << text;
    f.flush();
    if (!f) throw Error("cannot write '" + tmp + "': " + std::strerror(errno));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error("cannot move '" + tmp + "' to '" + path + "': " + ec.message());
}

void write_probe_csv(const std::string& dir, const ProbeData& probe) {
  std::string text = "t";
  for (std::size_t i = 0; i < probe.size; ++i) text += "," + probe.name + "[" + std::to_string(i) + "]";
  text += "\n";
  text.reserve(text.size() + probe.samples() * (probe.size * 2 + 8));
  char buf[32];
  std::vector<double> row(probe.size);
  for (std::size_t s = 0; s < probe.samples(); ++s) {
    probe.row(s, row.data());
    // Sample times are k * dt; 12 significant digits drop the rounding noise of that product
    // ("0.009", not "0.009000000000000001") and still resolve a million steps of any dt.
    text.append(buf, std::to_chars(buf, buf + sizeof buf, probe.t[s], std::chars_format::general, 12).ptr);
    for (std::size_t i = 0; i < probe.size; ++i) {
      text += ',';
      text.append(buf, std::to_chars(buf, buf + sizeof buf, row[i]).ptr);
    }
    text += '\n';
  }
  write_file_atomically(dir + "/" + probe.name + ".csv", text);
}

}  // namespace nefsim::cli
