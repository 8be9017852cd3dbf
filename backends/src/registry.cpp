// The list of backends: adding one is one line here (an explicit list rather than static
// self-registration, which a static library can silently drop).

#include <memory>

#include "loihi/loihi_backend.hpp"
#include "nefsim/backends/backend.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "reference/reference_simulator.hpp"

namespace nefsim {
namespace {

const std::vector<std::unique_ptr<Backend>>& registry() {
  static const std::vector<std::unique_ptr<Backend>> backends = [] {
    std::vector<std::unique_ptr<Backend>> b;
    b.push_back(std::make_unique<reference::ReferenceBackend>());
    b.push_back(std::make_unique<loihi::LoihiBackend>());
    b.push_back(std::make_unique<loihi::LoihiBackend>(/*float_model=*/true));
    return b;
  }();
  return backends;
}

}  // namespace

const Backend& backend(const std::string& name) {
  for (const auto& b : registry())
    if (b->name() == name) return *b;
  throw Error("unknown backend '" + name + "' (known: " + join(backend_names()) + ")");
}

std::vector<std::string> backend_names() {
  std::vector<std::string> names;
  for (const auto& b : registry()) names.push_back(b->name());
  return names;
}

}  // namespace nefsim
