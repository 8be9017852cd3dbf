#include "nefsim/models/lqr_controller.hpp"

#include <algorithm>
#include <utility>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/models/plant.hpp"

namespace nefsim::models {

Eigen::MatrixXd weight_matrix(const ParamValues& p, const std::string& name, Eigen::Index n,
                              Definiteness definiteness) {
  Eigen::MatrixXd w = p.matrix(name);
  if (w.rows() == 1 && w.cols() == 1 && n > 1) w = w(0, 0) * Eigen::MatrixXd::Identity(n, n);
  if (w.rows() != n || w.cols() != n)
    p.fail(name, "needs " + std::to_string(n) + " x " + std::to_string(n) + " (or " +
                     std::to_string(n) + " diagonal values), got " + std::to_string(w.rows()) +
                     " x " + std::to_string(w.cols()));
  if (!w.allFinite()) p.fail(name, "must be finite");
  if (!w.isApprox(w.transpose(), 1e-12)) p.fail(name, "must be symmetric");
  // Checked here, at the parameter, rather than left to the Riccati solver, whose error could
  // only name the design as a whole.
  const double smallest = symmetric_eigenvalues(w).minCoeff();
  if (definiteness == Definiteness::semi && smallest < -1e-12 * std::max(1.0, w.norm()))
    p.fail(name,
           "must be positive semi-definite (smallest eigenvalue " + format_number(smallest) + ")");
  if (definiteness == Definiteness::positive &&
      Eigen::LLT<Eigen::MatrixXd>(w).info() != Eigen::Success)
    p.fail(name, "must be positive definite (smallest eigenvalue " + format_number(smallest) + ")");
  return w;
}

ParamSchema lqr_design_schema() {
  using K = ParamKind;
  return {{"plant", K::text, true, "the plant node whose linearization the gains are designed on"},
          {"Q", K::weights, true, "state cost: a list (the diagonal) or a matrix"},
          {"R", K::weights, true, "input cost: a number or a matrix"}};
}

ParamSchema lqr_design_given_k_instead() {
  ParamSchema schema = lqr_design_schema();
  for (ParamSpec& s : schema) {
    s.required = false;
    s.absent = "give K instead";
  }
  return schema;
}

LqrDesign design_lqr(const ParamValues& p, const NodeResolver& resolve) {
  const LinearModel model = resolve_plant(p, resolve)->linearize();
  const Eigen::MatrixXd Q = weight_matrix(p, "Q", model.states(), Definiteness::semi);
  const Eigen::MatrixXd R = weight_matrix(p, "R", model.inputs(), Definiteness::positive);
  try {
    return design_lqr(model, Q, R);
  } catch (const ValidationError&) {
    throw;
  } catch (const Error& e) {
    p.fail("plant", std::string("LQR design failed: ") + e.what());
  }
}

namespace {

class LqrNode final : public NodeModel {
 public:
  LqrNode(Eigen::MatrixXd K, Eigen::VectorXd setpoint)
      : K_(std::move(K)), setpoint_(std::move(setpoint)), error_(setpoint_.size()) {}
  std::size_t size_in() const override { return static_cast<std::size_t>(K_.cols()); }
  std::size_t size_out() const override { return static_cast<std::size_t>(K_.rows()); }
  bool direct_feedthrough() const override { return true; }
  void output(double, std::span<const double> in, std::span<double> out) override {
    for (Eigen::Index i = 0; i < error_.size(); ++i)
      error_[i] = in[static_cast<std::size_t>(i)] - setpoint_[i];
    Eigen::Map<Eigen::VectorXd>(out.data(), K_.rows()).noalias() = -K_ * error_;
  }
  std::unique_ptr<NodeModel> clone() const override {
    return std::make_unique<LqrNode>(K_, setpoint_);
  }
  std::optional<Eigen::MatrixXd> feedback_gains() const override { return K_; }
  std::string describe() const override {
    std::string s = "lqr(K=[";
    for (Eigen::Index j = 0; j < K_.size(); ++j) s += (j ? ", " : "") + format_number(K_(j));
    return s + "])";
  }

 private:
  Eigen::MatrixXd K_;
  Eigen::VectorXd setpoint_, error_;
};

NodeModelPtr make_lqr(const ParamValues& p, const NodeResolver& resolve) {
  Eigen::MatrixXd K;
  if (p.has("K")) {
    for (const char* design : {"plant", "Q", "R"})
      if (p.has(design)) p.fail(design, "give either K or plant, Q and R, not both");
    K = p.matrix("K");
  } else {
    K = design_lqr(p, resolve).K;
  }
  Eigen::VectorXd setpoint = Eigen::VectorXd::Zero(K.cols());
  if (const auto s = p.optional_vector("setpoint")) {
    if (s->size() != K.cols())
      p.fail("setpoint", "needs " + std::to_string(K.cols()) + " values (one per state), got " +
                             std::to_string(s->size()));
    setpoint = *s;
  }
  return lqr_node(K, setpoint);
}

class LqrTransform final : public TransformDesign {
 public:
  LqrTransform(std::shared_ptr<const Plant> plant, Eigen::MatrixXd Q, Eigen::MatrixXd R)
      : plant_(std::move(plant)), Q_(std::move(Q)), R_(std::move(R)) {}
  std::size_t size_in() const override { return static_cast<std::size_t>(Q_.rows()); }
  std::size_t size_out() const override { return static_cast<std::size_t>(R_.rows()); }
  DesignedTransform design() const override {
    const Eigen::MatrixXd K = design_lqr(plant_->linearize(), Q_, R_).K;
    return {-K, K};
  }
  std::string describe() const override {
    return "lqr(" + std::to_string(size_out()) + "x" + std::to_string(size_in()) + ", plant " +
           plant_->describe() + ")";
  }

 private:
  std::shared_ptr<const Plant> plant_;
  Eigen::MatrixXd Q_, R_;
};

TransformDesignPtr make_lqr_transform(const ParamValues& p, const NodeResolver& resolve) {
  const std::shared_ptr<const Plant> plant = resolve_plant(p, resolve);
  const LinearModel model = plant->linearize();
  return std::make_shared<LqrTransform>(
      plant, weight_matrix(p, "Q", model.states(), Definiteness::semi),
      weight_matrix(p, "R", model.inputs(), Definiteness::positive));
}

}  // namespace

TransformDesignPtr lqr_transform(std::shared_ptr<const Plant> plant, const Eigen::MatrixXd& Q,
                                 const Eigen::MatrixXd& R) {
  if (!plant) throw ValidationError("lqr", "plant", "is not set");
  const LinearModel model = plant->linearize();
  ParamValues p("lqr");
  p.set("Q", Q);
  p.set("R", R);
  return std::make_shared<LqrTransform>(
      std::move(plant), weight_matrix(p, "Q", model.states(), Definiteness::semi),
      weight_matrix(p, "R", model.inputs(), Definiteness::positive));
}

TransformDesignType lqr_transform_type() {
  return transform_design_type("lqr",
                               "the gains -K of an LQR designed on a plant's linearization, so "
                               "that the post receives u = -K x",
                               lqr_design_schema(), &make_lqr_transform);
}

NodeModelPtr lqr_node(Eigen::MatrixXd K, Eigen::VectorXd setpoint) {
  if (setpoint.size() != K.cols())
    throw ValidationError("lqr", "setpoint", "needs " + std::to_string(K.cols()) + " values");
  return std::make_shared<LqrNode>(std::move(K), std::move(setpoint));
}

NodeModelType lqr_node_type() {
  ParamSchema schema = lqr_design_given_k_instead();
  schema.push_back({"K", ParamKind::matrix, WhenAbsent{"designed from plant, Q and R"},
                    "the gains themselves instead of plant, Q and R"});
  schema.push_back(
      {"setpoint", ParamKind::vector, WhenAbsent{"all 0"}, "the state to regulate to"});
  return node_model_type("lqr",
                         "the linear-quadratic regulator u = -K (x - setpoint), K designed on the "
                         "plant's linearization",
                         std::move(schema), &make_lqr);
}

}  // namespace nefsim::models
