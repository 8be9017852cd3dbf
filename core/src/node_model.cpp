#include "nefsim/core/node_model.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim {
namespace {

void require_finite(const char* object, const char* attr, double x) {
  if (!std::isfinite(x))
    throw ValidationError(object, attr, "must be finite (got " + format_number(x) + ")");
}

void require_size(const char* object, const char* attr, std::size_t n) {
  if (n == 0) throw ValidationError(object, attr, "must be at least 1 (got 0)");
}

// The models here keep no state, so a copy is a fresh instance.
template <class Derived>
class Stateless : public NodeModel {
 public:
  std::unique_ptr<NodeModel> clone() const override {
    return std::make_unique<Derived>(static_cast<const Derived&>(*this));
  }
  bool stateful() const final { return false; }
};

class ConstantNode final : public Stateless<ConstantNode> {
 public:
  explicit ConstantNode(Eigen::VectorXd value) : value_(std::move(value)) {}
  std::size_t size_in() const override { return 0; }
  std::size_t size_out() const override { return static_cast<std::size_t>(value_.size()); }
  bool direct_feedthrough() const override { return false; }
  void output(double, std::span<const double>, std::span<double> out) override {
    std::copy(value_.data(), value_.data() + value_.size(), out.begin());
  }
  std::string describe() const override {
    std::string s = "constant([";
    for (Eigen::Index i = 0; i < value_.size(); ++i)
      s += (i ? ", " : "") + format_number(value_[i]);
    return s + "])";
  }

 private:
  Eigen::VectorXd value_;
};

class TimeFunctionNode final : public Stateless<TimeFunctionNode> {
 public:
  TimeFunctionNode(std::size_t size_out, TimeFunction f, std::string label)
      : size_out_(size_out), f_(std::move(f)), label_(std::move(label)) {}
  std::size_t size_in() const override { return 0; }
  std::size_t size_out() const override { return size_out_; }
  bool direct_feedthrough() const override { return false; }
  void output(double t, std::span<const double>, std::span<double> out) override { f_(t, out); }
  std::string describe() const override { return label_; }

 private:
  std::size_t size_out_;
  TimeFunction f_;
  std::string label_;
};

class SineNode final : public Stateless<SineNode> {
 public:
  SineNode(double frequency, double amplitude, double phase, double offset)
      : frequency_(frequency), amplitude_(amplitude), phase_(phase), offset_(offset) {}
  std::size_t size_in() const override { return 0; }
  std::size_t size_out() const override { return 1; }
  bool direct_feedthrough() const override { return false; }
  void output(double t, std::span<const double>, std::span<double> out) override {
    out[0] = amplitude_ * std::sin(2 * std::numbers::pi * frequency_ * t + phase_) + offset_;
  }
  std::string describe() const override {
    std::string s =
        "sine(frequency=" + format_number(frequency_) + ", amplitude=" + format_number(amplitude_);
    if (phase_ != 0) s += ", phase=" + format_number(phase_);
    if (offset_ != 0) s += ", offset=" + format_number(offset_);
    return s + ")";
  }

 private:
  double frequency_, amplitude_, phase_, offset_;
};

class StepNode final : public Stateless<StepNode> {
 public:
  StepNode(double time, double before, double after)
      : time_(time), before_(before), after_(after) {}
  std::size_t size_in() const override { return 0; }
  std::size_t size_out() const override { return 1; }
  bool direct_feedthrough() const override { return false; }
  void output(double t, std::span<const double>, std::span<double> out) override {
    out[0] = t < time_ ? before_ : after_;
  }
  std::string describe() const override {
    return "step(time=" + format_number(time_) + ", before=" + format_number(before_) +
           ", after=" + format_number(after_) + ")";
  }

 private:
  double time_, before_, after_;
};

class PassthroughNode final : public Stateless<PassthroughNode> {
 public:
  explicit PassthroughNode(std::size_t size) : size_(size) {}
  std::size_t size_in() const override { return size_; }
  std::size_t size_out() const override { return size_; }
  bool direct_feedthrough() const override { return true; }
  void output(double, std::span<const double> in, std::span<double> out) override {
    std::copy(in.begin(), in.end(), out.begin());
  }
  std::string describe() const override {
    return "passthrough(size=" + std::to_string(size_) + ")";
  }

 private:
  std::size_t size_;
};

class FunctionNode final : public Stateless<FunctionNode> {
 public:
  FunctionNode(std::size_t size_in, std::size_t size_out, InputFunction f, std::string label)
      : size_in_(size_in), size_out_(size_out), f_(std::move(f)), label_(std::move(label)) {}
  std::size_t size_in() const override { return size_in_; }
  std::size_t size_out() const override { return size_out_; }
  bool direct_feedthrough() const override { return true; }
  void output(double t, std::span<const double> in, std::span<double> out) override {
    f_(t, in, out);
  }
  std::string describe() const override { return label_; }

 private:
  std::size_t size_in_, size_out_;
  InputFunction f_;
  std::string label_;
};

}  // namespace

NodeModelPtr constant_node(Eigen::VectorXd value) {
  if (value.size() == 0) throw ValidationError("constant", "value", "must not be empty");
  for (const double v : value) require_finite("constant", "value", v);
  return std::make_shared<ConstantNode>(std::move(value));
}

NodeModelPtr time_function_node(std::size_t size_out, TimeFunction f, std::string label) {
  require_size("function", "size_out", size_out);
  if (!f) throw InternalError("time_function_node: empty function");
  return std::make_shared<TimeFunctionNode>(size_out, std::move(f), std::move(label));
}

NodeModelPtr sine_node(double frequency, double amplitude, double phase, double offset) {
  require_finite("sine", "frequency", frequency);
  if (frequency < 0)
    throw ValidationError("sine", "frequency",
                          "must be >= 0 (got " + format_number(frequency) + ")");
  require_finite("sine", "amplitude", amplitude);
  require_finite("sine", "phase", phase);
  require_finite("sine", "offset", offset);
  return std::make_shared<SineNode>(frequency, amplitude, phase, offset);
}

NodeModelPtr step_node(double time, double before, double after) {
  require_finite("step", "time", time);
  require_finite("step", "before", before);
  require_finite("step", "after", after);
  return std::make_shared<StepNode>(time, before, after);
}

NodeModelPtr passthrough_node(std::size_t size) {
  require_size("passthrough", "size", size);
  return std::make_shared<PassthroughNode>(size);
}

NodeModelPtr function_node(std::size_t size_in, std::size_t size_out, InputFunction f,
                           std::string label) {
  require_size("function", "size_out", size_out);
  if (!f) throw InternalError("function_node: empty function");
  return std::make_shared<FunctionNode>(size_in, size_out, std::move(f), std::move(label));
}

}  // namespace nefsim
