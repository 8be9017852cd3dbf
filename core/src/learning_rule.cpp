#include "nefsim/core/learning_rule.hpp"

#include <cmath>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim {

Pes Pes::make(double learning_rate, Synapse pre_synapse) {
  if (!std::isfinite(learning_rate) || learning_rate < 0)
    throw ValidationError(
        "pes", "learning_rate",
        "must be >= 0 and finite (got " + format_number(learning_rate) + "); 0 turns learning off");
  return {learning_rate, pre_synapse};
}

std::string Pes::describe() const {
  return "pes(learning_rate=" + format_number(learning_rate) +
         ", pre_synapse=" + pre_synapse.describe() + ")";
}

}  // namespace nefsim
