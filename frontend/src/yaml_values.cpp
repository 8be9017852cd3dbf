#include "yaml_values.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

namespace nefsim::frontend::yaml {
namespace {

std::string child_path(const std::string& parent, std::string_view key) {
  return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

// A quoted scalar ("5") is a string in YAML even when it looks like a number; yaml-cpp
// marks it with the non-specific tag "!", plain scalars with "?".
bool is_plain_scalar(const YAML::Node& node) { return node.IsScalar() && node.Tag() != "!"; }

/// Edits (insertions, deletions, substitutions and swaps of neighbours) from a to b: the
/// optimal string alignment distance, so that "lfi" is one edit from "lif".
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min(
          {d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

/// The closest candidate by edit distance, when it is close enough to be a likely typo.
std::optional<std::string> closest(std::string_view word,
                                   const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  // One edit for short words, else two or a third of the word: typos, not unrelated names.
  const std::size_t limit = word.size() <= 3 ? 1 : std::max<std::size_t>(2, word.size() / 3);
  if (best_distance > limit) return std::nullopt;
  return best;
}

template <class T>
std::optional<T> parse_number(const std::string& text, std::errc* error = nullptr) {
  T out{};
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out);
  if (error) *error = ec;
  if (ec != std::errc() || ptr != end) return std::nullopt;
  return out;
}

long long read_integer(const Value& v) {
  if (is_plain_scalar(v.node)) {
    std::errc error{};
    if (const auto n = parse_number<long long>(v.node.Scalar(), &error)) return *n;
    if (error == std::errc::result_out_of_range) v.fail("integer out of range: " + v.node.Scalar());
  }
  v.fail("expected an integer, got " + describe(v.node));
}

thread_local const OverrideOrigins* active_origins = nullptr;

}  // namespace

OverrideOrigins::OverrideOrigins(std::vector<std::pair<YAML::Node, std::string>> origins)
    : origins_(std::move(origins)), previous_(active_origins) {
  active_origins = this;
}

OverrideOrigins::~OverrideOrigins() { active_origins = previous_; }

const std::string* OverrideOrigins::file_of(const YAML::Node& node, const std::string* fallback) {
  for (const OverrideOrigins* o = active_origins; o; o = o->previous_)
    for (const auto& [set, origin] : o->origins_)
      if (set.is(node)) return &origin;
  return fallback;
}

void Value::fail(const std::string& message) const {
  // Marks are 0-based; editors and compilers count lines and columns from 1.
  throw ModelFileError(*file, mark.line + 1, mark.column + 1, path,
                       owner.empty() ? message : owner + ": " + message);
}

Value Value::at(std::size_t i) const {
  const YAML::Node child = node[i];
  return {child, OverrideOrigins::file_of(child, file), child.IsNull() ? mark : child.Mark(),
          path + "[" + std::to_string(i) + "]", owner};
}

SourceLocation Value::location() const { return {*file, mark.line + 1, mark.column + 1, path}; }

Fields::Fields(const Value& value) : self_(value) {
  if (!value.node.IsMap()) value.fail("expected a mapping, got " + describe(value.node));
  for (auto it = value.node.begin(); it != value.node.end(); ++it) {
    // A key an override added has no mark of its own; it belongs to the override.
    const std::string* file = OverrideOrigins::file_of(it->second, value.file);
    Value key{it->first, file, it->first.Mark().is_null() ? it->second.Mark() : it->first.Mark(),
              value.path, value.owner};
    if (!it->first.IsScalar()) key.fail("expected a key, got " + describe(it->first));
    const std::string name = it->first.Scalar();
    key.path = child_path(value.path, name);
    // yaml-cpp keeps both entries of a repeated key and lookups see only the first, so a
    // repetition would silently drop the second value.
    for (const auto& [seen, unused] : entries_)
      if (seen.node.Scalar() == name)
        key.fail("duplicate key '" + name + "' (first at line " +
                 std::to_string(seen.mark.line + 1) + ")");
    // An empty value ("synapse:") has the mark of whatever follows it; point at its key.
    const YAML::Mark mark = it->second.IsNull() ? key.mark : it->second.Mark();
    entries_.emplace_back(key, Value{it->second, file, mark, key.path, value.owner});
  }
}

void Fields::check_known(const std::vector<std::string>& allowed) const {
  for (const auto& [key, unused] : entries_) {
    const std::string& name = key.node.Scalar();
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
      key.fail("unknown key " + with_suggestion(name, allowed) +
               "; allowed keys: " + join(allowed));
  }
}

void Fields::set_owner(const std::string& owner) {
  self_.owner = owner;
  for (auto& [key, value] : entries_) key.owner = value.owner = owner;
}

std::optional<Value> Fields::get(std::string_view key) const {
  for (const auto& [k, value] : entries_)
    if (k.node.Scalar() == key) return value;
  return std::nullopt;
}

Value Fields::require(std::string_view key) const {
  if (auto v = get(key)) return *v;
  Value missing = self_;
  missing.path = child_path(self_.path, key);
  missing.fail("missing required key '" + std::string(key) + "'");
}

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: return "a mapping";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Scalar:
      return node.Tag() == "!" ? "the string '" + node.Scalar() + "'" : "'" + node.Scalar() + "'";
    default: return "nothing (null)";
  }
}

std::string with_suggestion(std::string_view word, const std::vector<std::string>& candidates) {
  std::string out = std::string("'").append(word) + "'";
  if (auto c = closest(word, candidates)) out += " (did you mean '" + *c + "'?)";
  return out;
}

void check_choice(const Value& v, const std::string& word, const std::vector<std::string>& known,
                  const std::string& what) {
  if (std::find(known.begin(), known.end(), word) == known.end())
    v.fail("unknown " + what + " " + with_suggestion(word, known) + "; known: " + join(known));
}

std::pair<std::string, Value> single_entry(const Value& v, const std::vector<std::string>& kinds,
                                           const std::string& what) {
  const Fields f(v);
  if (f.size() != 1)
    v.fail("expected a mapping with one key (" + join(kinds) + "), got " +
           std::to_string(f.size()) + " keys");
  const auto& [key, argument] = f.entries().front();
  check_choice(key, key.node.Scalar(), kinds, what);
  return {key.node.Scalar(), argument};
}

bool is_null(const Value& v) { return v.node.IsNull(); }

int read_int(const Value& v) {
  const long long n = read_integer(v);
  if (n < std::numeric_limits<int>::min() || n > std::numeric_limits<int>::max())
    v.fail("integer out of range: " + v.node.Scalar());
  return static_cast<int>(n);
}

std::uint64_t read_uint64(const Value& v) {
  // Seeds use the full unsigned range, which long long does not cover.
  if (is_plain_scalar(v.node))
    if (const auto n = parse_number<std::uint64_t>(v.node.Scalar())) return *n;
  read_integer(v);  // fails for anything but an integer, so this one is negative
  v.fail("must be >= 0 (got " + v.node.Scalar() + ")");
}

double read_double(const Value& v) {
  if (!is_plain_scalar(v.node)) v.fail("expected a number, got " + describe(v.node));
  // One message for text, YAML's .inf and .nan, and the inf and nan that from_chars reads.
  const auto d = parse_number<double>(v.node.Scalar());
  if (!d || !std::isfinite(*d)) v.fail("expected a finite number, got " + describe(v.node));
  return *d;
}

double read_positive(const Value& v) {
  const double d = read_double(v);
  if (d <= 0) v.fail("must be > 0 (got " + v.node.Scalar() + ")");
  return d;
}

bool read_bool(const Value& v) {
  static const std::vector<std::string> yes{"true", "True", "TRUE"}, no{"false", "False", "FALSE"};
  if (is_plain_scalar(v.node)) {
    const std::string& s = v.node.Scalar();
    if (std::find(yes.begin(), yes.end(), s) != yes.end()) return true;
    if (std::find(no.begin(), no.end(), s) != no.end()) return false;
  }
  v.fail("expected true or false, got " + describe(v.node));
}

std::string read_string(const Value& v) {
  if (!v.node.IsScalar()) v.fail("expected a string, got " + describe(v.node));
  return v.node.Scalar();
}

std::vector<Value> read_list(const Value& v) {
  if (!v.node.IsSequence()) v.fail("expected a list, got " + describe(v.node));
  std::vector<Value> out;
  for (std::size_t i = 0; i < v.node.size(); ++i) out.push_back(v.at(i));
  return out;
}

Eigen::VectorXd read_vector(const Value& v) {
  const auto items = read_list(v);
  if (items.empty()) v.fail("expected a non-empty list of numbers, got an empty list");
  Eigen::VectorXd out(static_cast<Eigen::Index>(items.size()));
  for (std::size_t i = 0; i < items.size(); ++i)
    out(static_cast<Eigen::Index>(i)) = read_double(items[i]);
  return out;
}

Eigen::MatrixXd read_matrix(const Value& v) {
  const auto rows = read_list(v);
  if (rows.empty()) v.fail("expected a non-empty list of rows, got an empty list");
  Eigen::MatrixXd out;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Eigen::VectorXd row = read_vector(rows[i]);
    if (i == 0) out.resize(static_cast<Eigen::Index>(rows.size()), row.size());
    if (row.size() != out.cols())
      rows[i].fail("row " + std::to_string(i) + " has " + std::to_string(row.size()) +
                   " entries, but row 0 has " + std::to_string(out.cols()));
    out.row(static_cast<Eigen::Index>(i)) = row.transpose();
  }
  return out;
}

bool is_nested_list(const Value& v) {
  return v.node.IsSequence() && v.node.size() > 0 && v.node[0].IsSequence();
}

}  // namespace nefsim::frontend::yaml
