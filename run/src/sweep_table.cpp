#include "nefsim/run/sweep_table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "json_text.hpp"

namespace nefsim {
namespace {

// A finite number, written as JSON can hold it ("nan" and "inf" are not).
bool is_number(const std::string& s) {
  double v = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(v);
}

// A cell that is_number as a JSON number: whole numbers written as such stay integers.
nlohmann::ordered_json number_value(const std::string& s) {
  long long i = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), i);
  if (ec == std::errc() && ptr == s.data() + s.size()) return i;
  double v = 0;
  std::from_chars(s.data(), s.data() + s.size(), v);
  return v;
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
  // The fields in the order the rows first have them. The table is rewritten as rows finish,
  // so lookups go through maps rather than searches along the columns.
  std::vector<std::string> found;
  std::unordered_set<std::string> seen;
  for (const RowResult& r : results)
    for (const auto& field : r.fields)
      if (r.done && seen.insert(field.first).second) found.push_back(field.first);
  if (spec.columns.empty()) {
    t.columns.insert(t.columns.end(), found.begin(), found.end());
  } else {
    for (const std::string& c : spec.columns) {
      t.columns.push_back(c);
      if (!seen.count(c)) missing.push_back(c);
    }
  }
  std::unordered_map<std::string, std::vector<std::size_t>> columns;  // a column may be asked for twice
  for (std::size_t c = fixed; c < t.columns.size(); ++c) columns[t.columns[c]].push_back(c);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (!results[i].done) continue;  // not run yet: listed once it has finished
    std::vector<std::string> cells;
    if (spec.models.size() > 1) cells.push_back(spec.model_names[rows[i].model]);
    for (const auto& o : rows[i].overrides) cells.push_back(o.value);
    cells.push_back(rows[i].seed ? std::to_string(*rows[i].seed) : results[i].seed);
    cells.push_back(rows[i].backend);
    cells.push_back(results[i].status);
    cells.resize(t.columns.size());
    for (const auto& [key, value] : results[i].fields)
      if (const auto at = columns.find(key); at != columns.end())
        for (const std::size_t c : at->second) cells[c] = value;
    t.rows.push_back(std::move(cells));
  }
  return t;
}

// Appends the cells as one line, each through `cell`, between `open`, `separator` and `close`.
// (Appending piece by piece also keeps GCC 12's false -Wstringop-overflow on string sums away.)
template <class F>
void append_line(std::string& out, const std::vector<std::string>& cells, const char* open, const char* separator,
                 const char* close, F cell) {
  out += open;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (c) out += separator;
    out += cell(cells[c]);
  }
  out += close;
}

std::string table_csv(const SweepTable& t) {
  std::string out;
  append_line(out, t.columns, "", ",", "\n", csv_cell);
  for (const auto& row : t.rows) append_line(out, row, "", ",", "\n", csv_cell);
  return out;
}

std::string table_markdown(const SweepTable& t) {
  std::string out;
  append_line(out, t.columns, "| ", " | ", " |\n|", md_cell);
  for (std::size_t c = 0; c < t.columns.size(); ++c) out += "---|";
  out += "\n";
  for (const auto& row : t.rows) append_line(out, row, "| ", " | ", " |\n", md_cell);
  return out;
}

std::string table_json(const SweepTable& t) {
  using Json = nlohmann::ordered_json;
  Json items = Json::array();
  for (const auto& row : t.rows) {
    Json o = Json::object();
    for (std::size_t c = 0; c < row.size(); ++c) {
      if (row[c].empty())
        o[t.columns[c]] = nullptr;
      else if (is_number(row[c]))
        o[t.columns[c]] = number_value(row[c]);
      else
        o[t.columns[c]] = row[c];
    }
    items.push_back(std::move(o));
  }
  return detail::json_text(items) + "\n";
}

}  // namespace nefsim
