#pragma once
// Shared by the controller tests (test_pid.cpp, test_sliding_mode.cpp, test_mpc.cpp): a linear
// test plant integrated by RK4, the linearized cartpole, node resolvers and a closed loop in the
// reference simulator's order.

#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nefsim/core/errors.hpp"
#include "nefsim/models/controllers.hpp"
#include "nefsim/models/lqr.hpp"
#include "nefsim/models/plant.hpp"

namespace nefsim::models::test_support {

using Eigen::MatrixXd;
using Eigen::VectorXd;

inline VectorXd vec(std::initializer_list<double> v) {
  VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (const double e : v) x[i++] = e;
  return x;
}

inline MatrixXd diag(std::initializer_list<double> v) { return vec(v).asDiagonal(); }

// x' = A x + B u by RK4 with the input held over each step, the step inferred from t.
class LinearPlant final : public Plant {
 public:
  LinearPlant(MatrixXd A, MatrixXd B, VectorXd x0)
      : A_(std::move(A)), B_(std::move(B)), x0_(std::move(x0)), x_(x0_) {}
  std::size_t size_in() const override { return static_cast<std::size_t>(B_.cols()); }
  std::size_t size_out() const override { return static_cast<std::size_t>(A_.rows()); }
  void output(double, std::span<const double>, std::span<double> out) override {
    std::copy(x_.data(), x_.data() + x_.size(), out.begin());
  }
  void advance(double t, std::span<const double> in) override {
    const VectorXd Bu = B_ * Eigen::Map<const VectorXd>(in.data(), B_.cols());
    const double h = t - t_;
    const VectorXd k1 = A_ * x_ + Bu, k2 = A_ * (x_ + h / 2 * k1) + Bu,
                   k3 = A_ * (x_ + h / 2 * k2) + Bu, k4 = A_ * (x_ + h * k3) + Bu;
    x_ += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t_ = t;
  }
  std::unique_ptr<NodeModel> clone() const override {
    return std::make_unique<LinearPlant>(A_, B_, x0_);
  }
  std::string describe() const override { return "linear_plant"; }
  LinearModel linearize() const override { return {A_, B_, {}}; }

 private:
  MatrixXd A_, B_;
  VectorXd x0_, x_;
  double t_ = 0;
};

// The cartpole linearized upright with M = 1, m = 1, l = 2, g = 9.81:
//   x'' = (F - m g theta) / M,  theta'' = ((M + m) g theta - F) / (M l).
inline LinearModel cartpole() {
  const double M = 1, m = 1, l = 2, g = 9.81;
  MatrixXd A = MatrixXd::Zero(4, 4);
  A(0, 1) = 1;
  A(1, 2) = -m * g / M;
  A(2, 3) = 1;
  A(3, 2) = (M + m) * g / (M * l);
  MatrixXd B(4, 1);
  B << 0, 1 / M, 0, -1 / (M * l);
  return {A, B, {"x", "x_dot", "theta", "theta_dot"}};
}

inline std::shared_ptr<LinearPlant> cartpole_plant(VectorXd x0 = VectorXd::Zero(4)) {
  const LinearModel c = cartpole();
  return std::make_shared<LinearPlant>(c.A, c.B, std::move(x0));
}

// Resolves names like the model-file loader: an unknown name fails at the parameter.
inline NodeResolver resolver(const std::map<std::string, NodeModelPtr>& nodes) {
  return [nodes](const std::string& name, const ParamValues& from,
                 const std::string& param) -> NodeModelPtr {
    const auto it = nodes.find(name);
    if (it == nodes.end()) from.fail(param, "no node named '" + name + "'");
    return it->second;
  };
}

inline NodeResolver cartpole_resolver(VectorXd x0 = VectorXd::Zero(4)) {
  return resolver({{"cart", cartpole_plant(std::move(x0))}, {"relay", passthrough_node(4)}});
}

// The attribute of the ValidationError that making the node throws.
inline std::string invalid_attr(const NodeModelType& type, const ParamValues& p,
                                const NodeResolver& r) {
  try {
    type.make(p, r);
  } catch (const ValidationError& e) {
    return e.attr();
  }
  ADD_FAILURE() << "no ValidationError";
  return {};
}

// Plant and controller in closed loop, in the reference simulator's order; each(k, x, u) sees
// the state at the start of step k (time k dt) and the control applied over the step.
template <class Each>
void close_loop(NodeModel& plant, NodeModel& controller, double dt, int steps, Each&& each) {
  std::vector<double> x(plant.size_out()), u(controller.size_out());
  for (int k = 0; k < steps; ++k) {
    const double t = (k + 1) * dt;
    plant.output(t, {}, x);
    controller.output(t, x, u);
    controller.advance(t, x);
    plant.advance(t, u);
    each(k, x, u);
  }
}

}  // namespace nefsim::models::test_support
