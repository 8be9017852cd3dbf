#pragma once
// Run outputs: probe CSVs and summary.json. Each file is written to a temporary name in the
// same folder and renamed into place, so a failed or interrupted run never leaves a
// half-written file where a good one was.

#include <cstdint>
#include <string>
#include <vector>

#include "nefsim/backends/backend.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim::cli {

/// A minimal JSON object builder: keys in insertion order, values already encoded.
class JsonObject {
 public:
  JsonObject& add(const std::string& key, double v);
  JsonObject& add(const std::string& key, std::uint64_t v);
  JsonObject& add(const std::string& key, const std::string& v);
  JsonObject& add(const std::string& key, const char* v) { return add(key, std::string(v)); }
  JsonObject& add_raw(const std::string& key, const std::string& json);
  std::string str(int indent = 0) const;

 private:
  std::vector<std::pair<std::string, std::string>> fields_;
};
std::string json_string(const std::string& s);
/// "[a, b, ...]" from items that are already JSON.
std::string json_array(const std::vector<std::string>& items);

/// Writes `text` to `path` through a temporary file and a rename; throws nefsim::Error.
void write_file_atomically(const std::string& path, const std::string& text);

/// DIR/probes/<name>.csv with header "t,<name>[0],..." and one row per sample.
void write_probe_csv(const std::string& dir, const ProbeData& probe);

}  // namespace nefsim::cli
