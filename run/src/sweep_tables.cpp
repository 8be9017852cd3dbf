#include "sweep_tables.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

#include "json_text.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/run/run_folder.hpp"

namespace nefsim::detail {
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
  for (const char c : s)
    out += c == '|' ? std::string("\\|") : c == '\n' ? std::string(" ") : std::string(1, c);
  return out;
}

// The cells as one line, each through `cell`, between `open`, `separator` and `close`.
// (Appending piece by piece also keeps GCC 12's false -Wstringop-overflow on string sums away.)
template <class F>
std::string line(const std::vector<std::string>& cells, const char* open, const char* separator,
                 const char* close, F cell) {
  std::string out = open;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (c) out += separator;
    out += cell(cells[c]);
  }
  return out += close;
}

std::string csv_line(const std::vector<std::string>& cells) {
  return line(cells, "", ",", "\n", csv_cell);
}
std::string md_line(const std::vector<std::string>& cells) {
  return line(cells, "| ", " | ", " |\n", md_cell);
}

std::string md_header(const std::vector<std::string>& columns) {
  std::string out = line(columns, "| ", " | ", " |\n|", md_cell);
  for (std::size_t c = 0; c < columns.size(); ++c) out += "---|";
  return out += "\n";
}

// A row of results.json: an object of the columns, numbers as numbers, empty cells as null.
std::string json_item(const std::vector<std::string>& columns,
                      const std::vector<std::string>& cells) {
  nlohmann::ordered_json o = nlohmann::ordered_json::object();
  for (std::size_t c = 0; c < cells.size(); ++c) {
    if (cells[c].empty()) o[columns[c]] = nullptr;
    else if (is_number(cells[c])) o[columns[c]] = number_value(cells[c]);
    else o[columns[c]] = cells[c];
  }
  return json_text(o);
}

// Writes all of `text` at `offset` (-1: at the end, the file being opened to append).
void write_all(int fd, const std::string& text, off_t offset, const std::string& path) {
  const ssize_t n = offset < 0 ? write(fd, text.data(), text.size())
                               : pwrite(fd, text.data(), text.size(), offset);
  if (n != static_cast<ssize_t>(text.size()))
    throw Error("sweep: cannot write '" + path +
                "': " + (n < 0 ? std::strerror(errno) : "the disk is full") +
                "; make room, then run the same command again to resume");
}

}  // namespace

SweepTables::SweepTables(const SweepSpec& spec, const std::vector<SweepRow>& rows,
                         std::string out_dir, ResultOf result_of)
    : spec_(spec), rows_(rows), out_(std::move(out_dir)), result_of_(std::move(result_of)) {}

SweepTables::~SweepTables() { close_files(); }

std::vector<std::string> SweepTables::cells(std::size_t i, const RowResult& r) const {
  std::vector<std::string> cells;
  cells.reserve(columns_.size());
  if (spec_.models.size() > 1) cells.push_back(spec_.model_names[rows_[i].model]);
  for (const auto& o : rows_[i].overrides) cells.push_back(o.value);
  cells.push_back(rows_[i].seed ? std::to_string(*rows_[i].seed) : r.seed);
  cells.push_back(rows_[i].backend);
  cells.push_back(r.status);
  cells.resize(columns_.size());
  for (const auto& [key, value] : r.fields)
    if (const auto at = field_columns_.find(key); at != field_columns_.end())
      for (const std::size_t c : at->second) cells[c] = value;
  return cells;
}

void SweepTables::index_columns() {
  field_columns_.clear();
  for (std::size_t c = fixed_; c < columns_.size(); ++c) field_columns_[columns_[c]].push_back(c);
}

void SweepTables::rewrite(const std::vector<RowResult>& results) {
  close_files();
  columns_ = axis_columns(spec_);
  columns_.insert(columns_.end(), {"seed", "backend", "status"});
  fixed_ = columns_.size();
  seen_.clear();
  if (spec_.columns.empty()) {
    // A first pass for the columns: every field, in the order the rows first have them.
    for (std::size_t i = 0; i < results.size(); ++i)
      if (results[i].done)
        for (const auto& field : result_of_(i).fields)
          if (seen_.insert(field.first).second) columns_.push_back(field.first);
  } else {
    columns_.insert(columns_.end(), spec_.columns.begin(), spec_.columns.end());
  }
  index_columns();
  AtomicFile csv(out_ + "/results.csv"), md(out_ + "/results.md"), json(out_ + "/results.json");
  csv.out() << csv_line(columns_);
  md.out() << md_header(columns_);
  json.out() << '[';
  json_empty_ = true;
  json_size_ = 1;
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (!results[i].done) continue;  // not run yet: listed once it has finished
    const RowResult r = result_of_(i);
    for (const auto& field : r.fields) seen_.insert(field.first);
    const std::vector<std::string> c = cells(i, r);
    csv.out() << csv_line(c);
    md.out() << md_line(c);
    const std::string item = (json_empty_ ? "" : ", ") + json_item(columns_, c);
    json.out() << item;
    json_size_ += static_cast<long long>(item.size());
    json_empty_ = false;
  }
  json.out() << "]\n";
  json_size_ += 2;
  csv.commit();
  md.commit();
  json.commit();
  open_for_append();
}

void SweepTables::append(std::size_t i, const RowResult& r, const std::vector<RowResult>& results) {
  bool new_column = false;
  for (const auto& field : r.fields)
    new_column |= seen_.insert(field.first).second && spec_.columns.empty();
  if (new_column) {
    rewrite(results);
    return;
  }
  const std::vector<std::string> c = cells(i, r);
  write_all(csv_, csv_line(c), -1, out_ + "/results.csv");
  write_all(md_, md_line(c), -1, out_ + "/results.md");
  // In place of the closing "]\n": the item, then the bracket again, in one write.
  const std::string item = (json_empty_ ? "" : ", ") + json_item(columns_, c) + "]\n";
  write_all(json_, item, static_cast<off_t>(json_size_ - 2), out_ + "/results.json");
  json_size_ += static_cast<long long>(item.size()) - 2;
  json_empty_ = false;
}

std::vector<std::string> SweepTables::missing_columns() const {
  std::vector<std::string> missing;
  for (const std::string& c : spec_.columns)
    if (!seen_.count(c)) missing.push_back(c);
  return missing;
}

void SweepTables::open_for_append() {
  const auto open_file = [&](const char* name, int flags) {
    const std::string path = out_ + "/" + name;
    const int fd = open(path.c_str(), flags | O_CLOEXEC);
    if (fd < 0) throw Error("sweep: cannot write '" + path + "': " + std::strerror(errno));
    return fd;
  };
  csv_ = open_file("results.csv", O_WRONLY | O_APPEND);
  md_ = open_file("results.md", O_WRONLY | O_APPEND);
  json_ = open_file("results.json", O_WRONLY);
}

void SweepTables::close_files() {
  for (int* fd : {&csv_, &md_, &json_})
    if (*fd >= 0) {
      close(*fd);
      *fd = -1;
    }
}

}  // namespace nefsim::detail
