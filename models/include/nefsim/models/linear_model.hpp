#pragma once
// A continuous-time linear model dx/dt = A x + B u, e.g. a plant linearized about an
// equilibrium; what LQR, SMC and MPC are designed on.

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace nefsim::models {

struct LinearModel {
  Eigen::MatrixXd A;                     // n x n
  Eigen::MatrixXd B;                     // n x m
  std::vector<std::string> state_names;  // n labels, e.g. "x", "x_dot", "theta1", ...
  Eigen::Index states() const { return A.rows(); }
  Eigen::Index inputs() const { return B.cols(); }
};

}  // namespace nefsim::models
