// Sliding-mode control of a single-input plant, designed on its linearization x' = A x + B u.
//
// Sliding surface (Utkin and Young's optimal surface):
//   1. An orthogonal T (from a Householder QR of B, its first row moved last and signed so that
//      b2 = |B| > 0) gives T B = [0; b2], so z = T x splits into z1 (n - 1 values the input does
//      not reach directly) and z2 = B'x / |B| (one):
//        z1' = A11 z1 + A12 z2,   z2' = A21 z1 + A22 z2 + b2 u,   with [A11 A12; A21 A22] = T A T'.
//   2. On the surface z2 is a function of z1, so the reduced system is stabilized by treating z2
//      as its input: the LQR of (A11, A12) for the cost integral of x'Qx = z'(T Q T')z, i.e.
//      weights Q11 on z1, q22 on z2 (the "R") and the cross term Q12, which is eliminated the
//      usual way: A^ = A11 - A12 Q12'/q22, Q^ = Q11 - Q12 Q12'/q22, P from the CARE of
//      (A^, A12, Q^, q22), and K1 = (A12' P + Q12') / q22, so z2 = -K1 z1 minimizes the cost.
//      (With Q = identity, the default, T Q T' = I and the cross term is zero.)
//   3. s = C x with C = [K1, 1] T: on s = 0 the motion follows z1' = (A11 - A12 K1) z1, stable.
//      The scale of s (which eta and phi are measured in) is that of z2: C B / |B| = 1.
// Control law: u = -(C B)^-1 (C A x + eta sat(s / phi)), so that on the linear model
// s' = -eta sat(s / phi): s reaches the boundary layer |s| <= phi in finite time at rate eta and
// decays inside it exponentially with time constant phi / eta (the layer replaces the sign
// function's chattering). The optional force limit clips u last.

#include <algorithm>
#include <cmath>
#include <optional>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/models/controllers.hpp"
#include "nefsim/models/lqr.hpp"
#include "nefsim/models/lqr_controller.hpp"
#include "nefsim/models/plant.hpp"

namespace nefsim::models {
namespace {

struct SlidingModeLaw {
  Eigen::VectorXd C;   // s = C . x
  Eigen::VectorXd CA;  // (C A)'
  double CB = 1;
  double eta = 1, phi = 0.05;
  std::optional<double> force_limit;
};

class SlidingMode final : public NodeModel {
 public:
  explicit SlidingMode(SlidingModeLaw law) : law_(std::move(law)) {}
  std::size_t size_in() const override { return static_cast<std::size_t>(law_.C.size()); }
  std::size_t size_out() const override { return 1; }
  bool direct_feedthrough() const override { return true; }
  void output(double, std::span<const double> in, std::span<double> out) override {
    const Eigen::Map<const Eigen::VectorXd> x(in.data(), law_.C.size());
    const double s = law_.C.dot(x);
    const double sat = std::clamp(s / law_.phi, -1.0, 1.0);
    double u = -(law_.CA.dot(x) + law_.eta * sat) / law_.CB;
    if (law_.force_limit) u = std::clamp(u, -*law_.force_limit, *law_.force_limit);
    out[0] = u;
  }
  std::unique_ptr<NodeModel> clone() const override { return std::make_unique<SlidingMode>(law_); }
  /// The sliding surface s = C x.
  std::optional<Eigen::MatrixXd> feedback_gains() const override {
    return Eigen::MatrixXd(law_.C.transpose());
  }
  std::string describe() const override {
    std::string d = "sliding_mode(C=[";
    for (Eigen::Index i = 0; i < law_.C.size(); ++i)
      d += (i ? ", " : "") + format_number(law_.C[i]);
    d += "], eta=" + format_number(law_.eta) + ", boundary_layer=" + format_number(law_.phi);
    if (law_.force_limit) d += ", force_limit=" + format_number(*law_.force_limit);
    return d + ")";
  }

 private:
  SlidingModeLaw law_;
};

// T orthogonal with T B = [0; ...; 0; |B|]: Householder's Q' B = [r; 0], first row moved last.
Eigen::MatrixXd input_aligned_basis(const Eigen::MatrixXd& B) {
  const Eigen::Index n = B.rows();
  const Eigen::MatrixXd Qh = Eigen::HouseholderQR<Eigen::MatrixXd>(B).householderQ();
  Eigen::MatrixXd T(n, n);
  T.topRows(n - 1) = Qh.rightCols(n - 1).transpose();
  T.row(n - 1) = Qh.col(0).transpose();
  if (T.row(n - 1).dot(B.col(0)) < 0)
    T.row(n - 1) *= -1;  // Householder's sign follows B's first entry
  return T;
}

// The surface row C (1 x n) for the design weights Q; steps 1-3 of the comment above.
Eigen::RowVectorXd sliding_surface(const ParamValues& p, const LinearModel& model,
                                   const Eigen::MatrixXd& Q) {
  const Eigen::Index n = model.states(), n1 = n - 1;
  const Eigen::MatrixXd T = input_aligned_basis(model.B);
  if (n == 1) return T;  // no reduced system: s is the state itself
  const Eigen::MatrixXd Az = T * model.A * T.transpose();  // A and Q in z coordinates
  Eigen::MatrixXd Qz = T * Q * T.transpose();
  Qz = (0.5 * (Qz + Qz.transpose())).eval();
  const double q22 = Qz(n1, n1);
  if (!(q22 > 1e-12 * std::max(1.0, Q.norm())))
    p.fail("Q", "puts no weight on the input direction B (" + format_number(q22) +
                    "); the sliding-surface design needs it positive");
  const Eigen::MatrixXd A12 = Az.topRightCorner(n1, 1);
  const Eigen::MatrixXd Q12 = Qz.topRightCorner(n1, 1);
  const Eigen::MatrixXd A_hat = Az.topLeftCorner(n1, n1) - A12 * Q12.transpose() / q22;
  Eigen::MatrixXd Q_hat = Qz.topLeftCorner(n1, n1) - Q12 * Q12.transpose() / q22;
  Q_hat = (0.5 * (Q_hat + Q_hat.transpose())).eval();
  Eigen::MatrixXd P;
  try {
    P = solve_care(A_hat, A12, Q_hat, Eigen::MatrixXd::Constant(1, 1, q22)).P;
  } catch (const ValidationError&) {
    throw;
  } catch (const Error& e) {
    p.fail("Q", std::string("sliding-surface design failed: ") + e.what());
  }
  Eigen::RowVectorXd K1C(n);
  K1C.head(n1) = (A12.transpose() * P + Q12.transpose()) / q22;
  K1C[n1] = 1;
  return K1C * T;
}

NodeModelPtr make_sliding_mode(const ParamValues& p, const NodeResolver& resolve) {
  const LinearModel model = resolve_plant(p, resolve)->linearize();
  const Eigen::Index n = model.states();
  if (model.inputs() != 1)
    p.fail("plant", "sliding-mode control needs a single-input plant; this one has " +
                        std::to_string(model.inputs()) + " inputs");
  const Controllability c = check_controllability(model.A, model.B);
  if (!c.controllable)
    p.fail("plant", "the linearization is not controllable (" + c.uncontrollable_mode + ")");
  const Eigen::MatrixXd Q = weight_matrix(p, "Q", n, Definiteness::semi);

  SlidingModeLaw law;
  law.eta = p.positive("eta");
  law.phi = p.positive("boundary_layer");
  if (p.has("force_limit")) law.force_limit = p.positive("force_limit");
  const Eigen::RowVectorXd C = sliding_surface(p, model, Q);
  law.C = C.transpose();
  law.CA = (C * model.A).transpose();
  law.CB = (C * model.B)(0, 0);  // [K1, 1] T B = [K1, 1] [0; |B|] = |B|
  return std::make_shared<SlidingMode>(std::move(law));
}

}  // namespace

NodeModelType sliding_mode_node_type() {
  using K = ParamKind;
  const SlidingModeLaw d;  // its defaults are the schema's
  return node_model_type(
      "sliding_mode",
      "sliding-mode control u = -(CB)^-1 (C A x + eta sat(C x / boundary_layer)) on the plant's "
      "linearization, "
      "with the Utkin-Young optimal sliding surface C x = 0",
      {{"plant", K::text, true,
        "the single-input plant node whose linearization the surface is designed on"},
       {"Q", K::weights, Default{Eigen::MatrixXd(Eigen::MatrixXd::Identity(1, 1))},
        "state weights of the sliding-surface design (a number: that times the identity)"},
       {"eta", K::number, Default{d.eta}, "reaching rate: s' = -eta outside the boundary layer"},
       {"boundary_layer", K::number, Default{d.phi},
        "width phi of the layer where sign(s) becomes s/phi"},
       {"force_limit", K::number, WhenAbsent{"no limit"}, "|u| is clipped to this"}},
      &make_sliding_mode);
}

}  // namespace nefsim::models
