#pragma once
// The text of the library's JSON files: objects one key a line, indented by two; arrays on
// one line; numbers in their shortest exact form ("0.1", "10", "1e-05", as format_number
// writes them everywhere else). nlohmann-json builds, escapes and parses the values; this
// keeps the layout summary.json has always had, so readers and diffs of old and new files
// see the same text.

#include <string>

#include <nlohmann/json.hpp>

namespace nefsim::detail {

std::string json_text(const nlohmann::ordered_json& value);

}  // namespace nefsim::detail
