#pragma once
// Decoders of one ensemble for targets at eval points, through any solver and any tuning
// curves (the reference LIF curves in the builder, the chip's discretized ones in the loihi
// backend). In one dimension the eval points are sorted by value and the neurons ordered as
// [encoder +1 by falling intercept, encoder -1 by rising intercept], which puts every row
// block's active neurons in one contiguous range that the solver's Gram update exploits
// (about a quarter of the dense work). Elsewhere the natural order. The order changes only
// the summation order, not the problem.

#include <cstddef>
#include <deque>
#include <functional>
#include <string>

#include <Eigen/Dense>

#include "nefsim/core/solvers.hpp"

namespace nefsim {

/// out[i] = rate of current J[i], for i < n.
using RateCurve = std::function<void(const double* J, double* out, std::size_t n)>;

struct TuningCurves {
  const Eigen::MatrixXd& encoders;         // n x d, unit length (for the order)
  const Eigen::VectorXd& intercepts;       // n (for the order)
  const Eigen::MatrixXd& scaled_encoders;  // n x d: J = bias + scaled_encoders x
  const Eigen::VectorXd& bias;             // n
  RateCurve rates;
};

/// Decoders (targets' columns x n) with A = rates(eval_points scaled_encoders' + bias).
/// Throws what the solver throws.
Eigen::MatrixXd solve_decoders(const Solver& solver, const TuningCurves& tuning,
                               const Eigen::MatrixXd& eval_points, const Eigen::MatrixXd& targets,
                               SolveInfo& info);

/// Solves each distinct problem once: a decoded connection and a probe on the same ensemble
/// usually share eval points, targets and solver (Nengo keeps a decoder cache for the same
/// reason). Problems are told apart by ensemble, solver description and exact equality of
/// eval points and targets, so a hit returns exactly the bits a new solve would.
class DecoderCache {
 public:
  Eigen::MatrixXd solve(std::size_t ensemble, const Solver& solver, const TuningCurves& tuning,
                        const Eigen::MatrixXd& eval_points, const Eigen::MatrixXd& targets,
                        SolveInfo& info);

 private:
  struct Entry {
    std::size_t ensemble;
    std::string solver;
    Eigen::MatrixXd eval_points, targets, decoders;
    SolveInfo info;
  };
  std::deque<Entry> entries_;
};

}  // namespace nefsim
