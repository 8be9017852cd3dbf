// PID on one input y = in[index], textbook convention:
//   e = setpoint - y,   u = kp e + ki I + kd D,   I = integral of e dt,   D = filtered de/dt.
// The step h is inferred from successive t (the first step starts from t = 0). At step k, with
// this step's error e_k:
//   I_k = I_{k-1} + h e_k                                  (right rectangle: includes this step)
//   D_k = a D_{k-1} + (1 - a) (e_k - e_{k-1}) / h,  a = exp(-h / tau_d)
// D_k is the first-order filter tau_d D' + D = e' driven by the piecewise-linear error through
// the samples, discretized exactly, so a ramp's response is r (1 - exp(-t / tau_d)) at the
// samples; tau_d = 0 is the raw backward difference. The first sample has nothing to difference
// and gives D = 0. With rate_index, D = -in[rate_index] (a measured dy/dt) and nothing is filtered.
// output() computes u from the committed state and this step's input; advance() commits I_k,
// D_k and e_k (the simulator calls both with the same input).
//
// Anti-windup: integral_limit clamps the integral term, |ki I| <= limit; output_limit clips u,
// and while u is clipped the integrator keeps its value instead of growing in the direction that
// deepens the saturation (conditional integration), so it does not wind up during a long error.
//
// Sign: on the cartpole (theta > 0 leans toward +x and needs F > 0), e = -theta, so the gains
// on theta and theta_dot are negative: kp and kd are the same numbers as the LQR gains K for
// theta and theta_dot (u = -K x gives F = -K_theta theta - K_theta_dot theta_dot).

#include <algorithm>
#include <cmath>
#include <optional>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/models/controllers.hpp"

namespace nefsim::models {
namespace {

struct PidSettings {
  std::size_t size_in = 1;
  std::size_t index = 0;
  double kp = 0, ki = 0, kd = 0, setpoint = 0;
  std::optional<std::size_t> rate_index;
  double derivative_filter = 0.01;  // s
  std::optional<double> integral_limit, output_limit;
};

class Pid final : public NodeModel {
 public:
  explicit Pid(PidSettings s) : s_(s) {}
  std::size_t size_in() const override { return s_.size_in; }
  std::size_t size_out() const override { return 1; }
  bool direct_feedthrough() const override { return true; }
  void output(double t, std::span<const double> in, std::span<double> out) override {
    out[0] = step(t, in).u;
  }
  void advance(double t, std::span<const double> in) override {
    const Step k = step(t, in);
    integral_ = k.integral;
    derivative_ = k.derivative;
    last_error_ = k.error;
    last_t_ = t;
    started_ = true;
  }
  std::unique_ptr<NodeModel> clone() const override { return std::make_unique<Pid>(s_); }
  std::string describe() const override {
    std::string d = "pid(size_in=" + std::to_string(s_.size_in) +
                    ", index=" + std::to_string(s_.index) + ", kp=" + format_number(s_.kp) +
                    ", ki=" + format_number(s_.ki) + ", kd=" + format_number(s_.kd) +
                    ", setpoint=" + format_number(s_.setpoint);
    if (s_.rate_index) d += ", rate_index=" + std::to_string(*s_.rate_index);
    else d += ", derivative_filter=" + format_number(s_.derivative_filter);
    if (s_.integral_limit) d += ", integral_limit=" + format_number(*s_.integral_limit);
    if (s_.output_limit) d += ", output_limit=" + format_number(*s_.output_limit);
    return d + ")";
  }

 private:
  struct Step {
    double error, integral, derivative, u;
  };

  // This step's terms from the committed state; changes nothing.
  Step step(double t, std::span<const double> in) const {
    const double e = s_.setpoint - in[s_.index];
    const double h = t - last_t_;
    double D = derivative_;
    if (s_.rate_index) {
      D = -in[*s_.rate_index];
    } else if (started_ && h > 0) {
      const double a = s_.derivative_filter > 0 ? std::exp(-h / s_.derivative_filter) : 0.0;
      D = a * derivative_ + (1 - a) * (e - last_error_) / h;
    }
    double I = h > 0 ? integral_ + h * e : integral_;
    if (s_.integral_limit && s_.ki != 0) {
      const double bound = *s_.integral_limit / std::abs(s_.ki);
      I = std::clamp(I, -bound, bound);
    }
    double u = s_.kp * e + s_.ki * I + s_.kd * D;
    if (s_.output_limit) {
      const double L = *s_.output_limit;
      if (std::abs(u) > L && s_.ki * (I - integral_) * u > 0) {
        I = integral_;
        u = s_.kp * e + s_.ki * I + s_.kd * D;
      }
      u = std::clamp(u, -L, L);
    }
    return {e, I, D, u};
  }

  PidSettings s_;
  double last_t_ = 0, integral_ = 0, derivative_ = 0, last_error_ = 0;
  bool started_ = false;  // false until the first step is committed: no error to difference yet
};

std::size_t input_index(const ParamValues& p, const std::string& name, std::size_t size_in) {
  const long long i = p.integer(name);
  if (i < 0 || static_cast<unsigned long long>(i) >= size_in)
    p.fail(name, "must be an input index in 0.." + std::to_string(size_in - 1) + " (size_in is " +
                     std::to_string(size_in) + "), got " + std::to_string(i));
  return static_cast<std::size_t>(i);
}

NodeModelPtr make_pid(const ParamValues& p, const NodeResolver&) {
  PidSettings s;
  const long long size_in = p.integer("size_in");
  if (size_in < 1) p.fail("size_in", "must be at least 1 (got " + std::to_string(size_in) + ")");
  s.size_in = static_cast<std::size_t>(size_in);
  s.index = input_index(p, "index", s.size_in);
  s.kp = p.number("kp");
  s.ki = p.number("ki");
  s.kd = p.number("kd");
  s.setpoint = p.number("setpoint");
  if (p.has("rate_index")) {
    s.rate_index = input_index(p, "rate_index", s.size_in);
    if (*s.rate_index == s.index)
      p.fail("rate_index", "must differ from index (it measures dy/dt, not y)");
  }
  s.derivative_filter = p.non_negative("derivative_filter");
  if (p.has("integral_limit")) s.integral_limit = p.positive("integral_limit");
  if (p.has("output_limit")) s.output_limit = p.positive("output_limit");
  return std::make_shared<Pid>(s);
}

}  // namespace

NodeModelType pid_node_type() {
  using K = ParamKind;
  const PidSettings d;  // its defaults are the schema's
  return node_model_type(
      "pid", "PID on one input: u = kp e + ki integral(e) + kd de/dt with e = setpoint - in[index]",
      {{"size_in", K::integer, Default{static_cast<long long>(d.size_in)},
        "size of the input vector, e.g. 4 for a whole cartpole state"},
       {"index", K::integer, Default{static_cast<long long>(d.index)},
        "the input that is the controlled variable y"},
       {"kp", K::number, Default{d.kp}, "proportional gain"},
       {"ki", K::number, Default{d.ki}, "integral gain, 1/s"},
       {"kd", K::number, Default{d.kd}, "derivative gain, s"},
       {"setpoint", K::number, Default{d.setpoint}, "the value y is regulated to"},
       {"rate_index", K::integer, WhenAbsent{"de/dt by differencing e"},
        "an input that measures dy/dt: de/dt = -in[rate_index], no differentiation"},
       {"derivative_filter", K::number, Default{d.derivative_filter},
        "time constant in s of the low-pass on the differentiated error (0: none)"},
       {"integral_limit", K::number, WhenAbsent{"no clamp"},
        "anti-windup: |ki * integral| is clamped to this"},
       {"output_limit", K::number, WhenAbsent{"no limit"},
        "|u| is clipped to this; the integrator holds while clipped"}},
      &make_pid);
}

}  // namespace nefsim::models
