#include "build/context.hpp"

#include <cmath>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim::frontend::builder {

Eigen::MatrixXd sample_or_explain(const Distribution& dist, std::size_t n, std::size_t d, Rng& rng,
                                  const std::string& where, const char* attr) {
  try {
    return dist.sample(n, d, rng);
  } catch (const Error& e) {
    throw BuildError(where + attr + ": " + e.what());
  }
}

void require_finite(const Eigen::Ref<const Eigen::MatrixXd>& values, const std::string& what) {
  if (values.allFinite()) return;
  Eigen::Index i = 0;
  while (std::isfinite(values.data()[i])) ++i;
  throw BuildError(what + ": not finite (" + format_number(values.data()[i]) + " at entry " +
                   std::to_string(i) + ")");
}

}  // namespace nefsim::frontend::builder
