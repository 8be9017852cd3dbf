// Linear MPC with input bounds, designed on the plant's linearization x' = A x + B u.
//
// Every sample_time h the controller re-plans from the measured state x0 and holds the first
// planned input until the next re-plan. Design, all in the constructor:
//   - zero-order hold over h: exp([[A, B], [0, 0]] h) = [[Ad, Bd], [0, I]], x_{k+1} = Ad x_k + Bd
//   u_k;
//   - cost  sum_{k<N} h (x_k'Q x_k + u_k'R u_k) + x_N'P x_N, the continuous cost integral sampled
//     at h (so Q and R mean what they mean for LQR) plus P from the CARE of (A, B, Q, R), the
//     continuous infinite-horizon cost-to-go, as the terminal cost;
//   - condensed: with x_k = Ad^k x0 + sum_{j<k} Ad^(k-1-j) Bd u_j, i.e. X = Sx x0 + Su U over
//     k = 1..N, the cost is 1/2 U'HU + (F x0)'U + const with
//       H = 2 (Su' Qbar Su + Rbar),  F = 2 Su' Qbar Sx,  Qbar = diag(hQ, ..., hQ, P),  Rbar =
//       diag(hR).
// Each re-plan solves that QP under lo <= u_k <= hi (box_qp.hpp), warm-started from the
// previous plan shifted by one sample.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include <unsupported/Eigen/MatrixFunctions>

#include "box_qp.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "nefsim/models/controllers.hpp"
#include "nefsim/models/lqr.hpp"
#include "nefsim/models/lqr_controller.hpp"
#include "nefsim/models/plant.hpp"

namespace nefsim::models {
namespace {

struct MpcDesign {
  Eigen::MatrixXd H, F;    // the condensed QP: 1/2 U'HU + (F x0)'U
  Eigen::VectorXd lo, hi;  // bounds on each entry of U
  Eigen::Index inputs = 1;
  double sample_time = 0.01;
  std::string description;
  Eigen::MatrixXd first_move;  // the unconstrained first move's gains, u0 = -K x0
};

// H and F for horizon N over sample time h; see the comment at the top.
void condense(const LinearModel& model, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
              const Eigen::MatrixXd& P, Eigen::Index N, double h, MpcDesign& d) {
  const Eigen::Index n = model.states(), m = model.inputs();
  Eigen::MatrixXd augmented = Eigen::MatrixXd::Zero(n + m, n + m);
  augmented.topLeftCorner(n, n) = model.A * h;
  augmented.topRightCorner(n, m) = model.B * h;
  const Eigen::MatrixXd E = augmented.exp();
  const Eigen::MatrixXd Ad = E.topLeftCorner(n, n), Bd = E.topRightCorner(n, m);

  Eigen::MatrixXd Sx(N * n, n), Su = Eigen::MatrixXd::Zero(N * n, N * m);
  Eigen::MatrixXd power = Eigen::MatrixXd::Identity(n, n);  // Ad^(k-1) in row block k-1
  for (Eigen::Index k = 1; k <= N; ++k) {
    const Eigen::MatrixXd AkB = power * Bd;  // Ad^(k-1) Bd: how u_j reaches x_k for j = k-1
    for (Eigen::Index j = 0; j + k <= N; ++j) Su.block((j + k - 1) * n, j * m, n, m) = AkB;
    power = (power * Ad).eval();
    Sx.middleRows((k - 1) * n, n) = power;
  }
  Eigen::MatrixXd QbarSu(N * n, N * m);
  for (Eigen::Index k = 0; k < N; ++k)
    QbarSu.middleRows(k * n, n) =
        (k + 1 < N ? Eigen::MatrixXd(h * Q) : P) * Su.middleRows(k * n, n);
  d.H = 2 * Su.transpose() * QbarSu;
  for (Eigen::Index k = 0; k < N; ++k) d.H.block(k * m, k * m, m, m) += 2 * h * R;
  d.H = (0.5 * (d.H + d.H.transpose())).eval();
  d.F = 2 * QbarSu.transpose() * Sx;
}

class Mpc final : public NodeModel {
 public:
  explicit Mpc(std::shared_ptr<const MpcDesign> d)
      : d_(std::move(d)),
        qp_(d_->H, d_->lo, d_->hi),
        g_(d_->F.rows()),
        u_(Eigen::VectorXd::Zero(d_->inputs)) {}
  std::size_t size_in() const override { return static_cast<std::size_t>(d_->F.cols()); }
  std::size_t size_out() const override { return static_cast<std::size_t>(d_->inputs); }
  bool direct_feedthrough() const override { return true; }
  void output(double t, std::span<const double> in, std::span<double> out) override {
    if (steps_per_sample_ == 0) steps_per_sample_ = steps_per_sample(t);
    if (step_ == next_plan_) {
      g_.noalias() = d_->F * Eigen::Map<const Eigen::VectorXd>(in.data(), d_->F.cols());
      qp_.solve(g_);
      u_ = qp_.solution().head(d_->inputs);
      qp_.shift(d_->inputs);
      next_plan_ += steps_per_sample_;
    }
    std::copy(u_.data(), u_.data() + u_.size(), out.begin());
  }
  void advance(double, std::span<const double>) override { ++step_; }
  std::unique_ptr<NodeModel> clone() const override { return std::make_unique<Mpc>(d_); }
  std::optional<Eigen::MatrixXd> feedback_gains() const override { return d_->first_move; }
  std::string describe() const override { return d_->description; }

 private:
  // The simulator step is the first t (the first step starts from 0); sample_time must be a
  // whole number of steps for the plan to be held for exactly one sample.
  long long steps_per_sample(double dt) const {
    const double ratio = d_->sample_time / dt;
    const double k = std::round(ratio);
    if (!std::isfinite(ratio) || k < 1 || std::abs(ratio - k) > 1e-9 * ratio)
      throw SimulationError("mpc: sample_time " + format_number(d_->sample_time) +
                            " s must be a whole multiple of the simulation step dt = " +
                            format_number(dt) + " s (it is " + format_number(ratio) + " steps)");
    return static_cast<long long>(k);
  }

  std::shared_ptr<const MpcDesign> d_;
  detail::BoxQp qp_;
  Eigen::VectorXd g_, u_;
  long long steps_per_sample_ = 0;  // found at the first step
  long long step_ = 0, next_plan_ = 0;
};

std::string mpc_description(long long horizon, double h, const ParamValues& p) {
  std::string s = "mpc(horizon=" + std::to_string(horizon) + ", sample_time=" + format_number(h);
  for (const char* name : {"force_limit", "u_min", "u_max"})
    if (p.has(name)) s += std::string(", ") + name + "=" + format_number(p.number(name));
  return s + ")";
}

NodeModelPtr make_mpc(const ParamValues& p, const NodeResolver& resolve) {
  const LinearModel model = resolve_plant(p, resolve)->linearize();
  const Eigen::Index n = model.states(), m = model.inputs();
  if (m < 1) p.fail("plant", "has no input to control");
  const Eigen::MatrixXd Q = weight_matrix(p, "Q", n, Definiteness::semi);
  const Eigen::MatrixXd R = weight_matrix(p, "R", m, Definiteness::positive);
  const long long horizon = p.integer("horizon");
  if (horizon < 1 || horizon > 1000)
    p.fail("horizon", "must be in 1..1000 samples (got " + std::to_string(horizon) + ")");
  const double h = p.positive("sample_time");

  double lo = -std::numeric_limits<double>::infinity(),
         hi = std::numeric_limits<double>::infinity();
  if (p.has("force_limit")) {
    for (const char* other : {"u_min", "u_max"})
      if (p.has(other)) p.fail(other, "give either force_limit or u_min/u_max, not both");
    hi = p.positive("force_limit");
    lo = -hi;
  }
  if (p.has("u_min")) lo = p.number("u_min");
  if (p.has("u_max")) hi = p.number("u_max");
  if (!(lo < hi))
    p.fail("u_max",
           "must be greater than u_min (" + format_number(lo) + "), got " + format_number(hi));

  auto d = std::make_shared<MpcDesign>();
  d->inputs = m;
  d->sample_time = h;
  d->description = mpc_description(horizon, h, p);
  d->lo = Eigen::VectorXd::Constant(horizon * m, lo);
  d->hi = Eigen::VectorXd::Constant(horizon * m, hi);
  try {
    condense(model, Q, R, solve_care(model.A, model.B, Q, R).P, horizon, h, *d);
  } catch (const ValidationError&) {
    throw;
  } catch (const Error& e) {
    p.fail("plant", std::string("MPC terminal cost (the CARE) failed: ") + e.what());
  }
  // Over a long horizon an unstable plant's open-loop growth makes H numerically singular,
  // and the QP would fail at its first step blaming Q and R: refused here, at the horizon.
  const Eigen::LLT<Eigen::MatrixXd> llt(d->H);
  if (llt.info() != Eigen::Success || !(llt.rcond() > 1e-13)) {
    const double growth =
        std::exp(eigenvalues(model.A).real().maxCoeff() * static_cast<double>(horizon) * h);
    char why[96];
    std::snprintf(why, sizeof why, "the open-loop plant grows by a factor of %.3g over it", growth);
    p.fail("horizon", std::to_string(horizon) + " samples of " + format_number(h) +
                          " s make the condensed QP singular in double precision (" + why +
                          "); shorten the horizon or lengthen sample_time");
  }
  // Reported gains: the unconstrained first move, u0 = -K x0 with K the first rows of H^-1 F.
  d->first_move = llt.solve(d->F).topRows(m);
  return std::make_shared<Mpc>(std::move(d));
}

}  // namespace

NodeModelType mpc_node_type() {
  using K = ParamKind;
  return node_model_type(
      "mpc",
      "linear MPC on the plant's linearization: re-plans every sample_time by a box-constrained QP "
      "over "
      "the horizon, with the LQR cost-to-go as terminal cost, and applies the first input",
      {{"plant", K::text, true, "the plant node whose linearization the controller is designed on"},
       {"Q", K::weights, true, "state cost, as for LQR: a list (the diagonal) or a matrix"},
       {"R", K::weights, true, "input cost, as for LQR: a number or a matrix"},
       {"horizon", K::integer, Default{20LL}, "prediction horizon in samples, 1..1000"},
       {"sample_time", K::number, Default{0.01},
        "re-planning period in s, a multiple of the simulation step"},
       {"force_limit", K::number, WhenAbsent{"unbounded"},
        "input bounds -force_limit <= u <= force_limit"},
       {"u_min", K::number, WhenAbsent{"-force_limit"},
        "lower input bound, instead of force_limit"},
       {"u_max", K::number, WhenAbsent{"force_limit"},
        "upper input bound, instead of force_limit"}},
      &make_mpc);
}

}  // namespace nefsim::models
