#pragma once
// Number and list formatting for messages, descriptions and output files.

#include <string>
#include <vector>

namespace nefsim {

/// The shortest text that reads back as the same double: "0.1", "1e-05", "inf", "nan".
std::string format_number(double v);

/// "a, b, c".
std::string join(const std::vector<std::string>& items);

}  // namespace nefsim
