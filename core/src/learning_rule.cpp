#include "nefsim/core/learning_rule.hpp"

#include <cmath>
#include <utility>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/core/overloaded.hpp"

namespace nefsim {
namespace {

void require_rate(const std::string& rule, const std::string& attr, double value) {
  if (!std::isfinite(value) || value < 0)
    throw ValidationError(rule, attr,
                          "must be >= 0 and finite (got " + format_number(value) + ")" +
                              (attr == "learning_rate" ? "; 0 turns learning off" : ""));
}

}  // namespace

Pes Pes::make(double learning_rate, Synapse pre_synapse) {
  require_rate("pes", "learning_rate", learning_rate);
  return {learning_rate, std::move(pre_synapse)};
}

std::string Pes::describe() const {
  return "pes(learning_rate=" + format_number(learning_rate) +
         ", pre_synapse=" + pre_synapse.describe() + ")";
}

Bcm Bcm::make(double learning_rate, Synapse pre_synapse, std::optional<Synapse> post_synapse,
              Synapse theta_synapse) {
  require_rate("bcm", "learning_rate", learning_rate);
  Synapse post = post_synapse ? std::move(*post_synapse) : pre_synapse;
  return {learning_rate, std::move(pre_synapse), std::move(post), std::move(theta_synapse)};
}

std::string Bcm::describe() const {
  return "bcm(learning_rate=" + format_number(learning_rate) +
         ", pre_synapse=" + pre_synapse.describe() + ", post_synapse=" + post_synapse.describe() +
         ", theta_synapse=" + theta_synapse.describe() + ")";
}

Oja Oja::make(double learning_rate, Synapse pre_synapse, std::optional<Synapse> post_synapse,
              double beta) {
  require_rate("oja", "learning_rate", learning_rate);
  require_rate("oja", "beta", beta);
  Synapse post = post_synapse ? std::move(*post_synapse) : pre_synapse;
  return {learning_rate, beta, std::move(pre_synapse), std::move(post)};
}

std::string Oja::describe() const {
  return "oja(learning_rate=" + format_number(learning_rate) + ", beta=" + format_number(beta) +
         ", pre_synapse=" + pre_synapse.describe() + ", post_synapse=" + post_synapse.describe() +
         ")";
}

Voja Voja::make(double learning_rate, Synapse post_synapse) {
  require_rate("voja", "learning_rate", learning_rate);
  return {learning_rate, std::move(post_synapse)};
}

std::string Voja::describe() const {
  return "voja(learning_rate=" + format_number(learning_rate) +
         ", post_synapse=" + post_synapse.describe() + ")";
}

std::string describe(const LearningRule& rule) {
  return std::visit([](const auto& r) { return r.describe(); }, rule);
}

std::string rule_name(const LearningRule& rule) {
  return std::visit(Overloaded{[](const Pes&) { return std::string("PES"); },
                               [](const Bcm&) { return std::string("BCM"); },
                               [](const Oja&) { return std::string("Oja"); },
                               [](const Voja&) { return std::string("Voja"); }},
                    rule);
}

}  // namespace nefsim
