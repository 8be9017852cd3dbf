#pragma once
// The LQR controller node u = -K (x - x_ref), with K designed on a plant's linearization, and
// the same design as a connection transform (-K) for a spiking ensemble to represent u.

#include <Eigen/Dense>

#include "nefsim/core/node_model_registry.hpp"
#include "nefsim/core/parameters.hpp"
#include "nefsim/models/lqr.hpp"
#include "nefsim/models/plant.hpp"

namespace nefsim::models {

enum class Definiteness { semi, positive };
/// A cost-matrix parameter read as an n x n symmetric matrix: a number is that times the
/// identity, a list its diagonal. Fails at the parameter on a wrong size, asymmetry, or when it
/// is not positive semi-definite (state costs) or positive definite (input costs).
Eigen::MatrixXd weight_matrix(const ParamValues& p, const std::string& name, Eigen::Index n,
                              Definiteness definiteness);

/// The parameters {plant, Q, R} of an LQR design.
ParamSchema lqr_design_schema();
/// The same, all optional, for a node that may take its gains K instead.
ParamSchema lqr_design_given_k_instead();
/// Designs K for the named plant's linearization with the given Q and R.
LqrDesign design_lqr(const ParamValues& p, const NodeResolver& resolve);

/// The connection transform -K designed on `plant` with costs Q (states) and R (inputs), for a
/// spiking ensemble to represent the command u = -K x. Q and R are checked here (sizes,
/// symmetry, definiteness; a ValidationError naming "lqr.Q" or "lqr.R"); the Riccati equation
/// is solved when the model is built, and the build reports K under `gains`.
TransformDesignPtr lqr_transform(std::shared_ptr<const Plant> plant, const Eigen::MatrixXd& Q,
                                 const Eigen::MatrixXd& R);
/// `transform: {lqr: {plant, Q, R}}` in a model file.
TransformDesignType lqr_transform_type();

/// out = -K (in - setpoint), with direct feedthrough.
NodeModelPtr lqr_node(Eigen::MatrixXd K, Eigen::VectorXd setpoint);
NodeModelType lqr_node_type();

}  // namespace nefsim::models
