#include "sweep_outputs.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "outputs.hpp"

namespace nefsim::cli {
namespace {

// A finite number, written as JSON can hold it ("nan" and "inf" are not).
bool is_number(const std::string& s) {
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(v);
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string md_cell(const std::string& s) {
  std::string out;
  for (const char c : s) out += c == '|' ? std::string("\\|") : c == '\n' ? std::string(" ") : std::string(1, c);
  return out;
}

}  // namespace

SweepTable make_table(const SweepSpec& spec, const std::vector<SweepRow>& rows, const std::vector<RowResult>& results,
                      std::vector<std::string>& missing) {
  SweepTable t;
  t.columns = axis_columns(spec);
  const std::size_t fixed = t.columns.size() + 3;
  t.columns.insert(t.columns.end(), {"seed", "backend", "status"});
  std::vector<std::string> found;
  for (const RowResult& r : results)
    for (const auto& [key, value] : r.fields)
      if (std::find(found.begin(), found.end(), key) == found.end()) found.push_back(key);
  if (spec.columns.empty()) {
    t.columns.insert(t.columns.end(), found.begin(), found.end());
  } else {
    for (const std::string& c : spec.columns) {
      t.columns.push_back(c);
      if (std::find(found.begin(), found.end(), c) == found.end()) missing.push_back(c);
    }
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    std::vector<std::string> cells;
    if (spec.models.size() > 1) cells.push_back(spec.model_names[rows[i].model]);
    for (const auto& o : rows[i].overrides) cells.push_back(o.value);
    cells.push_back(rows[i].seed ? std::to_string(*rows[i].seed) : results[i].seed);
    cells.push_back(rows[i].backend);
    cells.push_back(results[i].status);
    for (std::size_t c = fixed; c < t.columns.size(); ++c) {
      std::string v;
      for (const auto& [key, value] : results[i].fields)
        if (key == t.columns[c]) v = value;
      cells.push_back(v);
    }
    t.rows.push_back(std::move(cells));
  }
  return t;
}

std::string table_csv(const SweepTable& t) {
  std::string out;
  for (std::size_t c = 0; c < t.columns.size(); ++c) out += (c ? "," : "") + csv_cell(t.columns[c]);
  out += "\n";
  for (const auto& row : t.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) out += (c ? "," : "") + csv_cell(row[c]);
    out += "\n";
  }
  return out;
}

std::string table_markdown(const SweepTable& t) {
  std::string out = "|";
  for (const auto& c : t.columns) out += " " + md_cell(c) + " |";
  out += "\n|";
  for (std::size_t c = 0; c < t.columns.size(); ++c) out += "---|";
  out += "\n";
  for (const auto& row : t.rows) {
    out += "|";
    for (const auto& cell : row) out += " " + md_cell(cell) + " |";
    out += "\n";
  }
  return out;
}

std::string table_json(const SweepTable& t) {
  std::vector<std::string> items;
  for (const auto& row : t.rows) {
    JsonObject o;
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (row[c].empty())
        o.add_raw(t.columns[c], "null");
      else if (is_number(row[c]))
        o.add_raw(t.columns[c], row[c]);
      else
        o.add(t.columns[c], row[c]);
    }
    items.push_back(o.str());
  }
  return json_array(items) + "\n";
}

}  // namespace nefsim::cli
