#pragma once
// Linear-quadratic regulation: controllability, the continuous-time algebraic Riccati
// equation A'P + PA - P B R^-1 B' P + Q = 0, and the gain K = R^-1 B' P of u = -K x.

#include <string>

#include <Eigen/Dense>

#include "nefsim/models/linear_model.hpp"

namespace nefsim::models {

struct Controllability {
  bool controllable = false;
  /// The smallest over the eigenvalues lambda of A of sigma_min([A - lambda I, B]) divided by
  /// the norm of [A, B] (the PBH test): 0 for an uncontrollable mode.
  double margin = 0.0;
  std::string uncontrollable_mode;  // "lambda = 1.2" when not controllable
};
Controllability check_controllability(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B);

struct CareSolution {
  Eigen::MatrixXd P;      // symmetric positive semi-definite, stabilizing
  double residual = 0.0;  // ||A'P + PA - PBR^-1B'P + Q||_F / max(1, ||Q||_F)
  int iterations = 0;     // sign-function iterations plus accepted Newton-Kleinman steps
};
/// Solves the CARE. Throws nefsim::Error naming the cause when no stabilizing solution exists
/// (uncontrollable unstable mode, R not positive definite, Q not symmetric PSD, sizes).
CareSolution solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

struct LqrDesign {
  Eigen::MatrixXd K;  // m x n, u = -K x
  Eigen::MatrixXd P;
  Eigen::VectorXcd closed_loop_poles;  // eigenvalues of A - B K
  double residual = 0.0;
};
/// Checks controllability, solves the CARE and returns K. Q is n x n and R m x m; a Q given as
/// a vector is its diagonal. Throws nefsim::Error with the reason when the design fails.
LqrDesign design_lqr(const LinearModel& model, const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R);

/// The eigenvalues of a square matrix, and of a symmetric one (ascending): Eigen's solvers,
/// compiled once here rather than in every file that needs them (they are slow to compile).
Eigen::VectorXcd eigenvalues(const Eigen::MatrixXd& M);
Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& M);

}  // namespace nefsim::models
