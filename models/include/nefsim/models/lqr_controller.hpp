#pragma once
// The LQR controller node u = -K (x - x_ref), with K designed on a plant's linearization, and
// the same design as a connection transform (-K) for a spiking ensemble to represent u.

#include <Eigen/Dense>

#include "nefsim/core/parameters.hpp"
#include "nefsim/models/lqr.hpp"
#include "nefsim/models/node_model_types.hpp"

namespace nefsim::models {

enum class Definiteness { semi, positive };
/// A cost-matrix parameter read as an n x n symmetric matrix: a number is that times the
/// identity, a list its diagonal. Fails at the parameter on a wrong size, asymmetry, or when it
/// is not positive semi-definite (state costs) or positive definite (input costs).
Eigen::MatrixXd weight_matrix(const ParamValues& p, const std::string& name, Eigen::Index n,
                              Definiteness definiteness);

/// The parameters {plant, Q, R} of an LQR design.
ParamSchema lqr_design_schema();
/// Designs K for the named plant's linearization with the given Q and R.
LqrDesign design_lqr(const ParamValues& p, const NodeResolver& resolve);

/// out = -K (in - setpoint), with direct feedthrough.
NodeModelPtr lqr_node(Eigen::MatrixXd K, Eigen::VectorXd setpoint);
NodeModelType lqr_node_type();

}  // namespace nefsim::models
