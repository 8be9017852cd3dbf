#pragma once
// A strictly convex QP with box constraints, min 1/2 U'HU + g'U subject to lo <= U <= hi, solved
// by a warm-started primal active-set method. MPC solves one per re-plan; the previous plan
// shifted by one sample is a near-optimal start with nearly the right active set, so a re-plan
// usually takes one or two iterations. Each iteration fixes the working set's variables at their
// bounds, solves for the free ones with a Cholesky of the reduced H, then either steps to the
// first bound in the way (adding it) or, at the subproblem's minimizer, releases the bound with
// the most negative multiplier; with none negative the point satisfies the KKT conditions.
// Nothing allocates after construction.

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "nefsim/core/errors.hpp"
#include "small_cholesky.hpp"

namespace nefsim::models::detail {

class BoxQp {
 public:
  /// Where a variable is held: free, or fixed at its lower or upper bound.
  enum Bound : signed char { at_lower = -1, free = 0, at_upper = 1 };

  /// H symmetric positive definite; lo <= hi entrywise (infinite bounds allowed).
  BoxQp(Eigen::MatrixXd H, Eigen::VectorXd lo, Eigen::VectorXd hi)
      : H_(std::move(H)),
        lo_(std::move(lo)),
        hi_(std::move(hi)),
        U_(Eigen::VectorXd::Zero(H_.rows())),
        bound_(static_cast<std::size_t>(H_.rows()), free),
        free_(static_cast<std::size_t>(H_.rows())),
        factor_(static_cast<std::size_t>(H_.rows() * H_.rows())),
        candidate_(static_cast<std::size_t>(H_.rows())),
        h_max_(H_.cwiseAbs().maxCoeff()),
        max_iterations_(10 * static_cast<int>(H_.rows()) + 20) {}

  /// Solves for this g, starting from the current solution() and bounds() (zero and all free
  /// at first, or what shift() left). Returns the number of iterations; throws SimulationError
  /// when it does not converge, which would mean H is not positive definite.
  int solve(const Eigen::VectorXd& g) {
    const Eigen::Index n = U_.size();
    // Make the start feasible and consistent with its working set.
    for (Eigen::Index i = 0; i < n; ++i) {
      signed char& b = bound_[static_cast<std::size_t>(i)];
      if (b == free && U_[i] <= lo_[i]) b = at_lower;
      if (b == free && U_[i] >= hi_[i]) b = at_upper;
      if (b != free) U_[i] = b == at_lower ? lo_[i] : hi_[i];
    }
    for (int iteration = 1; iteration <= max_iterations_; ++iteration) {
      const std::size_t nf = solve_free_subproblem(g);
      // The longest step toward the subproblem's minimizer that stays within the bounds.
      double alpha = 1;
      std::size_t blocking = nf;
      Bound side = free;
      for (std::size_t a = 0; a < nf; ++a) {
        const Eigen::Index i = free_[a];
        const double target = candidate_[a];
        if (target < lo_[i] && (lo_[i] - U_[i]) / (target - U_[i]) < alpha) {
          alpha = (lo_[i] - U_[i]) / (target - U_[i]);
          blocking = a;
          side = at_lower;
        } else if (target > hi_[i] && (hi_[i] - U_[i]) / (target - U_[i]) < alpha) {
          alpha = (hi_[i] - U_[i]) / (target - U_[i]);
          blocking = a;
          side = at_upper;
        }
      }
      for (std::size_t a = 0; a < nf; ++a) {
        const Eigen::Index i = free_[a];
        U_[i] = blocking == nf ? candidate_[a] : U_[i] + alpha * (candidate_[a] - U_[i]);
      }
      if (blocking != nf) {
        const Eigen::Index i = free_[blocking];
        U_[i] = side == at_lower ? lo_[i] : hi_[i];
        bound_[static_cast<std::size_t>(i)] = side;
        continue;
      }
      // At the subproblem's minimizer: the multiplier of a bound is the gradient pushing into it.
      const double tol =
          1e-12 * (g.lpNorm<Eigen::Infinity>() + h_max_ * U_.lpNorm<Eigen::Infinity>()) + 1e-300;
      double worst = -tol;
      Eigen::Index release = -1;
      for (Eigen::Index i = 0; i < n; ++i) {
        const signed char b = bound_[static_cast<std::size_t>(i)];
        if (b == free) continue;
        const double gradient = g[i] + H_.col(i).dot(U_);
        const double multiplier = b == at_lower ? gradient : -gradient;
        if (multiplier < worst) {
          worst = multiplier;
          release = i;
        }
      }
      if (release < 0) return iteration;
      bound_[static_cast<std::size_t>(release)] = free;
    }
    throw SimulationError("the MPC's QP did not converge in " + std::to_string(max_iterations_) +
                          " active-set iterations");
  }

  const Eigen::VectorXd& solution() const { return U_; }
  const std::vector<signed char>& bounds() const { return bound_; }

  /// The warm start for the same problem one block later (a receding horizon): drops the first
  /// `block` variables and repeats the last block, with their bounds.
  void shift(Eigen::Index block) {
    const Eigen::Index n = U_.size();
    for (Eigen::Index i = 0; i + block < n; ++i) {
      U_[i] = U_[i + block];
      bound_[static_cast<std::size_t>(i)] = bound_[static_cast<std::size_t>(i + block)];
    }
  }

 private:
  // Solves H_FF U_F = -(g_F + H_FW U_W) for the free variables F into candidate_; returns |F|.
  std::size_t solve_free_subproblem(const Eigen::VectorXd& g) {
    const Eigen::Index n = U_.size();
    std::size_t nf = 0;
    for (Eigen::Index i = 0; i < n; ++i)
      if (bound_[static_cast<std::size_t>(i)] == free) free_[nf++] = i;
    for (std::size_t a = 0; a < nf; ++a) {
      const Eigen::Index i = free_[a];
      double r = -g[i];
      for (Eigen::Index j = 0; j < n; ++j)
        if (bound_[static_cast<std::size_t>(j)] != free) r -= H_(i, j) * U_[j];
      candidate_[a] = r;
      for (std::size_t b = 0; b <= a; ++b) factor_[a * nf + b] = H_(i, free_[b]);
    }
    if (!cholesky_solve(factor_.data(), candidate_.data(), nf))
      throw SimulationError("the MPC's QP Hessian is not positive definite (check Q and R)");
    return nf;
  }

  Eigen::MatrixXd H_;
  Eigen::VectorXd lo_, hi_, U_;
  std::vector<signed char> bound_;
  std::vector<Eigen::Index> free_;  // the free variables of the current subproblem
  std::vector<double> factor_, candidate_;
  double h_max_;
  int max_iterations_;
};

}  // namespace nefsim::models::detail
