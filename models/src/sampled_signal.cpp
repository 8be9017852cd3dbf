#include "nefsim/models/sampled_signal.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim::models {
namespace {

class SampledSignal final : public NodeModel {
 public:
  SampledSignal(Eigen::MatrixXd values, double dt) : values_(std::move(values)), dt_(dt) {}
  std::size_t size_in() const override { return 0; }
  std::size_t size_out() const override { return static_cast<std::size_t>(values_.cols()); }
  bool direct_feedthrough() const override { return false; }
  bool stateful() const override { return false; }
  void output(double t, std::span<const double>, std::span<double> out) override {
    // The nearest sample (t is a whole number of steps, up to rounding), counted from dt.
    const auto rows = static_cast<long long>(values_.rows());
    long long k = std::llround(t / dt_) - 1;
    k %= rows;
    if (k < 0) k += rows;
    for (Eigen::Index j = 0; j < values_.cols(); ++j)
      out[static_cast<std::size_t>(j)] = values_(static_cast<Eigen::Index>(k), j);
  }
  std::unique_ptr<NodeModel> clone() const override {
    return std::make_unique<SampledSignal>(*this);
  }
  std::string describe() const override {
    return "sampled_signal(samples=" + std::to_string(values_.rows()) +
           ", size=" + std::to_string(values_.cols()) + ", dt=" + format_number(dt_) + ")";
  }

 private:
  Eigen::MatrixXd values_;  // samples x size
  double dt_;
};

// `fail(field, message)` throws, naming the object as its caller knows it.
void check(const Eigen::MatrixXd& values, double dt,
           const std::function<void(const std::string&, const std::string&)>& fail) {
  if (!(std::isfinite(dt) && dt > 0))
    fail("dt", "must be finite and > 0 (got " + format_number(dt) + ")");
  if (values.size() == 0) fail("values", "must hold at least one sample");
  for (Eigen::Index i = 0; i < values.rows(); ++i)
    for (Eigen::Index j = 0; j < values.cols(); ++j)
      if (!std::isfinite(values(i, j)))
        fail("values", "sample " + std::to_string(i) + ", value " + std::to_string(j) +
                           ": must be finite (got " + format_number(values(i, j)) + ")");
}

NodeModelPtr make_sampled_signal(const ParamValues& p, const NodeResolver&) {
  Eigen::MatrixXd values = p.matrix("values");
  const double dt = p.number("dt");
  check(values, dt,
        [&](const std::string& field, const std::string& what) { p.fail(field, what); });
  return std::make_shared<SampledSignal>(std::move(values), dt);
}

}  // namespace

NodeModelPtr sampled_signal_node(Eigen::MatrixXd values, double dt) {
  check(values, dt, [](const std::string& field, const std::string& what) {
    throw ValidationError("sampled_signal", field, what);
  });
  return std::make_shared<SampledSignal>(std::move(values), dt);
}

NodeModelType sampled_signal_node_type() {
  using K = ParamKind;
  return node_model_type(
      "sampled_signal",
      "replays `values`, a row per sample: row k at t = (k + 1) dt, repeating after the last",
      {{"values", K::matrix, true, "the samples, a row each"},
       {"dt", K::number, true, "time between samples, s"}},
      &make_sampled_signal);
}

}  // namespace nefsim::models
