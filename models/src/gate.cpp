#include "nefsim/models/gate.hpp"

#include <algorithm>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim::models {
namespace {

class Gate final : public NodeModel {
 public:
  Gate(std::size_t size, double open_at, double close_at)
      : size_(size), open_at_(open_at), close_at_(close_at) {}
  std::size_t size_in() const override { return size_; }
  std::size_t size_out() const override { return size_; }
  bool direct_feedthrough() const override { return true; }
  void output(double t, std::span<const double> in, std::span<double> out) override {
    if (t >= open_at_ && t < close_at_) std::copy(in.begin(), in.end(), out.begin());
    else std::fill(out.begin(), out.end(), 0.0);
  }
  std::unique_ptr<NodeModel> clone() const override { return std::make_unique<Gate>(*this); }
  std::string describe() const override {
    return "gate(size=" + std::to_string(size_) + ", open_at=" + format_number(open_at_) +
           ", close_at=" + format_number(close_at_) + ")";
  }

 private:
  std::size_t size_;
  double open_at_, close_at_;
};

NodeModelPtr make_gate(const ParamValues& p, const NodeResolver&) {
  const long long size = p.integer("size");
  if (size < 1) p.fail("size", "must be >= 1 (got " + std::to_string(size) + ")");
  const double open_at = p.number("open_at");
  const double close_at = p.number("close_at");
  if (!(open_at < close_at))
    p.fail("close_at", "must be after open_at (" + format_number(open_at) + " s), got " +
                           format_number(close_at) + " s");
  return gate_node(static_cast<std::size_t>(size), open_at, close_at);
}

}  // namespace

NodeModelPtr gate_node(std::size_t size, double open_at, double close_at) {
  if (size < 1) throw ValidationError("gate", "size", "must be >= 1");
  if (!(open_at < close_at)) throw ValidationError("gate", "close_at", "must be after open_at");
  return std::make_shared<Gate>(size, open_at, close_at);
}

NodeModelType gate_node_type() {
  using K = ParamKind;
  return node_model_type(
      "gate", "passes its input while open_at <= t < close_at and outputs zeros otherwise",
      {{"size", K::integer, Default{1LL}, "values passed"},
       {"open_at", K::number, Default{0.0}, "time the gate opens, s"},
       {"close_at", K::number, Default{std::numeric_limits<double>::infinity()},
        "time the gate closes, s (inf: never)"}},
      &make_gate);
}

}  // namespace nefsim::models
