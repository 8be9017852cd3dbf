// A sweep's tables as rows finish: each finished row appended to results.csv, results.md and
// results.json in place (the files valid tables after every row), a row that brings a new
// column rewriting them, and the rewrite at the end putting the rows in row order; the texts
// checked against tables written out by hand.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nefsim/run/sweep_spec.hpp"
#include "sweep_tables.hpp"

namespace nefsim::test {
namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct SweepTablesTest : ::testing::Test {
  fs::path dir = fs::temp_directory_path() / ("nefsim-sweep-tables-" + std::to_string(::getpid()));
  SweepSpec spec;
  std::vector<SweepRow> rows;
  std::vector<RowResult> results;
  std::map<std::size_t, RowResult> finished;  // what the state log would hold

  void SetUp() override {
    fs::create_directories(dir);
    std::ofstream(dir / "model.yaml") << "ensembles:\n  - {name: a, n_neurons: 2, dimensions: 1}\n";
    std::ofstream(dir / "spec.yaml") << "model: model.yaml\nseeds: [10, 11, 12, 13]\n"
                                     << extra_spec();
    spec = load_sweep_spec((dir / "spec.yaml").string());
    rows = expand_rows(spec);
    results.resize(rows.size());
  }
  void TearDown() override { fs::remove_all(dir); }
  virtual std::string extra_spec() const { return ""; }

  detail::SweepTables tables() {
    return detail::SweepTables(spec, rows, dir.string(),
                               [this](std::size_t i) { return finished.at(i); });
  }
  // Row i finishes with `status` and `fields`, and is appended.
  void finish(detail::SweepTables& t, std::size_t i, const std::string& status,
              std::vector<std::pair<std::string, std::string>> fields) {
    RowResult r;
    r.done = true;
    r.status = status;
    r.fields = std::move(fields);
    finished[i] = r;
    results[i] = r;
    t.append(i, r, results);
  }
  std::string csv() const { return read_text(dir / "results.csv"); }
  std::string md() const { return read_text(dir / "results.md"); }
  std::string json() const { return read_text(dir / "results.json"); }
};

TEST_F(SweepTablesTest, RowsAreAppendedAsTheyFinishAndPutInRowOrderAtTheEnd) {
  detail::SweepTables t = tables();
  t.rewrite(results);
  EXPECT_EQ(csv(), "seed,backend,status\n");
  EXPECT_EQ(json(), "[]\n");

  finish(t, 1, "ok", {{"m.x", "1.5"}});  // a new column: rewritten
  finish(t, 3, "boom", {});              // appended
  EXPECT_EQ(csv(), "seed,backend,status,m.x\n11,reference,ok,1.5\n13,reference,boom,\n");
  EXPECT_EQ(md(),
            "| seed | backend | status | m.x |\n|---|---|---|---|\n| 11 | reference | ok | 1.5 |\n"
            "| 13 | reference | boom |  |\n");
  EXPECT_EQ(json(),
            "[{\n  \"seed\": 11,\n  \"backend\": \"reference\",\n  \"status\": \"ok\",\n  \"m.x\": "
            "1.5\n}, "
            "{\n  \"seed\": 13,\n  \"backend\": \"reference\",\n  \"status\": \"boom\",\n  "
            "\"m.x\": null\n}]\n");

  finish(t, 0, "ok", {{"m.x", "2"}, {"m.y", "a,b"}});  // a new column: rewritten in row order
  finish(t, 2, "ok", {{"m.x", "-1"}});                 // appended after row 3
  EXPECT_EQ(csv(),
            "seed,backend,status,m.x,m.y\n10,reference,ok,2,\"a,b\"\n11,reference,ok,1.5,\n"
            "13,reference,boom,,\n12,reference,ok,-1,\n");

  t.rewrite(results);
  EXPECT_EQ(csv(),
            "seed,backend,status,m.x,m.y\n10,reference,ok,2,\"a,b\"\n11,reference,ok,1.5,\n"
            "12,reference,ok,-1,\n13,reference,boom,,\n");
  EXPECT_EQ(md(),
            "| seed | backend | status | m.x | m.y |\n|---|---|---|---|---|\n| 10 | reference | ok "
            "| 2 | a,b |\n"
            "| 11 | reference | ok | 1.5 |  |\n| 12 | reference | ok | -1 |  |\n| 13 | reference | "
            "boom |  |  |\n");
  EXPECT_EQ(
      json(),
      "[{\n  \"seed\": 10,\n  \"backend\": \"reference\",\n  \"status\": \"ok\",\n  \"m.x\": 2,\n"
      "  \"m.y\": \"a,b\"\n}, {\n  \"seed\": 11,\n  \"backend\": \"reference\",\n  \"status\": "
      "\"ok\",\n"
      "  \"m.x\": 1.5,\n  \"m.y\": null\n}, {\n  \"seed\": 12,\n  \"backend\": \"reference\",\n"
      "  \"status\": \"ok\",\n  \"m.x\": -1,\n  \"m.y\": null\n}, {\n  \"seed\": 13,\n"
      "  \"backend\": \"reference\",\n  \"status\": \"boom\",\n  \"m.x\": null,\n  \"m.y\": "
      "null\n}]\n");
  EXPECT_TRUE(t.missing_columns().empty());
  // Nothing but the tables is left in the folder: the temporary files were renamed.
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(dir))
    files += e.path().filename().string().rfind("results.", 0) == 0;
  EXPECT_EQ(files, 3u);
}

struct SweepTablesWithColumnsTest : SweepTablesTest {
  std::string extra_spec() const override { return "columns: [m.y, m.x, m.z]\n"; }
};

TEST_F(SweepTablesWithColumnsTest, TheSpecsColumnsAreKeptAndThoseNoRowHasNamed) {
  detail::SweepTables t = tables();
  t.rewrite(results);
  finish(t, 2, "ok", {{"m.x", "1"}, {"m.w", "9"}});  // m.w is not asked for: no column, no rewrite
  finish(t, 0, "ok", {{"m.y", "2"}});
  EXPECT_EQ(csv(), "seed,backend,status,m.y,m.x,m.z\n12,reference,ok,,1,\n10,reference,ok,2,,\n");
  EXPECT_EQ(t.missing_columns(), std::vector<std::string>{"m.z"});
}

}  // namespace
}  // namespace nefsim::test
