// Controllability by the PBH test, the CARE by the matrix sign function of the Hamiltonian
// polished by Newton-Kleinman steps, and the LQR gain. These run once per model build, so the
// code favours robustness and clarity over speed: everything is dense and n is small.

#include "nefsim/models/lqr.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <optional>
#include <vector>

#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"

namespace nefsim::models {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;

// PBH tolerance on sigma_min([A - lambda I, B]) / ||[A, B]||. For an uncontrollable mode the
// computed margin is the eigenvalue's rounding error relative to ||[A, B]||: about 1e-16 times
// the eigenvalue's condition number, so 1e-10 leaves six orders of magnitude for ill-conditioned
// eigenvalues. Genuinely controllable plants in sensible units have margins many orders above it
// (the cart-pole's is about 1e-2).
constexpr double kControllabilityTol = 1e-10;
// Q and R are user input: allow the asymmetry and negative eigenvalues of rounding, relative to
// their norm, and nothing more.
constexpr double kSymmetryTol = 1e-10;
constexpr double kSemidefiniteTol = 1e-10;
// R must be invertible in floating point: its condition number must stay below ~1e14.
constexpr double kDefiniteTol = 100 * std::numeric_limits<double>::epsilon();
// The sign iteration converges quadratically once close, so a relative change of 1e-10 means
// the next iterate is accurate to rounding; stagnation below 1e-6 is rounding noise of an
// ill-conditioned Z, also converged. Far from convergence on the imaginary axis it never settles.
constexpr double kSignTol = 1e-10;
constexpr double kSignStagnation = 1e-6;
constexpr int kMaxSignIterations = 100;
// Newton-Kleinman solves its Lyapunov equation in Kronecker form, an n^2 x n^2 dense LU:
// ~0.1 s at n = 30, and cubic in n^2 beyond, where the sign function alone is used.
constexpr Index kMaxRefinedStates = 30;
constexpr int kMaxNewtonSteps = 3;

std::string shape(const MatrixXd& M) {
  return std::to_string(M.rows()) + " x " + std::to_string(M.cols());
}

std::string describe(std::complex<double> lambda) {
  char buf[64];
  if (lambda.imag() == 0) std::snprintf(buf, sizeof buf, "lambda = %.6g", lambda.real());
  else std::snprintf(buf, sizeof buf, "lambda = %.6g%+.6gi", lambda.real(), lambda.imag());
  return buf;
}

double norm1(const MatrixXd& M) { return M.cwiseAbs().colwise().sum().maxCoeff(); }

void require_pair(const MatrixXd& A, const MatrixXd& B, const std::string& where) {
  if (A.rows() == 0 || A.rows() != A.cols())
    throw Error(where + ": A must be square and non-empty (got " + shape(A) + ")");
  if (B.rows() != A.rows() || B.cols() == 0)
    throw Error(where + ": B must be n x m with n = " + std::to_string(A.rows()) +
                " rows like A and m >= 1 inputs (got " + shape(B) + ")");
  if (!A.allFinite()) throw Error(where + ": A contains a non-finite value");
  if (!B.allFinite()) throw Error(where + ": B contains a non-finite value");
}

struct Mode {
  std::complex<double> lambda;
  double margin;  // PBH: sigma_min([A - lambda I, B]) / ||[A, B]||_2
};

// One PBH margin per eigenvalue of A; the pair is validated by the caller.
std::vector<Mode> pbh_modes(const MatrixXd& A, const MatrixXd& B) {
  const Index n = A.rows(), m = B.cols();
  MatrixXd AB(n, n + m);
  AB << A, B;
  const double scale = Eigen::JacobiSVD<MatrixXd>(AB).singularValues()(0);
  const Eigen::VectorXcd lambdas = eigenvalues(A);
  std::vector<Mode> modes;
  // M = [A - lambda I, B] through its real form [[Re M, -Im M], [Im M, Re M]], whose singular
  // values are M's, each twice: its smallest is M's n-th. (A real SVD, so this file does not
  // compile Eigen's complex one as well.)
  MatrixXd real_form = MatrixXd::Zero(2 * n, 2 * (n + m));
  real_form.topLeftCorner(n, n + m) = AB;
  real_form.bottomRightCorner(n, n + m) = AB;
  for (const std::complex<double> lambda : lambdas) {
    real_form.topLeftCorner(n, n).diagonal() = A.diagonal().array() - lambda.real();
    real_form.block(n, n + m, n, n).diagonal() = A.diagonal().array() - lambda.real();
    real_form.block(0, n + m, n, n).diagonal().setConstant(lambda.imag());  // -Im M = Im(lambda) I
    real_form.block(n, 0, n, n).diagonal().setConstant(-lambda.imag());     // Im M = -Im(lambda) I
    const double sigma_min = Eigen::JacobiSVD<MatrixXd>(real_form).singularValues()(2 * n - 1);
    modes.push_back({lambda, scale > 0 ? sigma_min / scale : 0.0});  // [A, B] = 0 moves nothing
  }
  return modes;
}

// The uncontrollable mode with Re lambda >= 0 that makes (A, B) unstabilizable, if any.
std::optional<Mode> unstabilizable_mode(const MatrixXd& A, const MatrixXd& B) {
  // An uncontrollable mode at 0 is computed as +-rounding: count it as unstable.
  const double axis = kControllabilityTol * std::max(1.0, norm1(A));
  for (const Mode& mode : pbh_modes(A, B))
    if (mode.margin <= kControllabilityTol && mode.lambda.real() >= -axis) return mode;
  return std::nullopt;
}

// When the CARE fails, an unstabilizable pair is the root cause the user can act on, so it is
// named in preference to the numerical symptom.
[[noreturn]] void no_stabilizing_solution(const MatrixXd& A, const MatrixXd& B,
                                          const std::string& symptom) {
  if (const auto mode = unstabilizable_mode(A, B))
    throw Error(
        "CARE: no stabilizing solution: the pair (A, B) is not stabilizable "
        "(uncontrollable unstable mode " +
        describe(mode->lambda) + ")");
  throw Error("CARE: no stabilizing solution: " + symptom);
}

void require_symmetric(const MatrixXd& M, const char* name) {
  const double asymmetry = (M - M.transpose()).norm();
  if (asymmetry > kSymmetryTol * M.norm())
    throw Error(std::string("CARE: ") + name + " must be symmetric (||" + name + " - " + name +
                "'||_F = " + format_number(asymmetry) + ")");
}

void validate(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R) {
  require_pair(A, B, "CARE");
  const Index n = A.rows(), m = B.cols();
  if (Q.rows() != n || Q.cols() != n)
    throw Error("CARE: Q must be n x n = " + shape(A) + " like A (got " + shape(Q) + ")");
  if (R.rows() != m || R.cols() != m)
    throw Error("CARE: R must be m x m = " + std::to_string(m) + " x " + std::to_string(m) +
                " for the " + std::to_string(m) + " columns of B (got " + shape(R) + ")");
  if (!Q.allFinite()) throw Error("CARE: Q contains a non-finite value");
  if (!R.allFinite()) throw Error("CARE: R contains a non-finite value");
  require_symmetric(Q, "Q");
  require_symmetric(R, "R");
  const Eigen::VectorXd q = symmetric_eigenvalues(Q);
  if (q(0) < -kSemidefiniteTol * std::max(std::abs(q(0)), std::abs(q(n - 1))))
    throw Error("CARE: Q must be positive semi-definite (smallest eigenvalue " +
                format_number(q(0)) + ")");
  const Eigen::VectorXd r = symmetric_eigenvalues(R);
  if (!(r(0) > kDefiniteTol * r(m - 1)))
    throw Error("CARE: R must be positive definite (eigenvalues from " + format_number(r(0)) +
                " to " + format_number(r(m - 1)) + ")");
}

// sign(H) by Newton's iteration with determinant scaling (Byers 1987); none when it does not
// converge, which is what eigenvalues of H on or near the imaginary axis do.
std::optional<MatrixXd> matrix_sign(MatrixXd Z, int& iterations) {
  const double N = static_cast<double>(Z.rows());
  double previous_change = std::numeric_limits<double>::infinity();
  for (iterations = 1; iterations <= kMaxSignIterations; ++iterations) {
    const Eigen::PartialPivLU<MatrixXd> lu(Z);
    // log|det Z| from U's diagonal, since det Z itself overflows or underflows for modest n.
    const double log_det = lu.matrixLU().diagonal().array().abs().log().sum();
    if (!std::isfinite(log_det)) return std::nullopt;  // singular: an eigenvalue at 0
    const double c = std::exp(-log_det / N);           // scales |det(cZ)| to 1
    MatrixXd next = 0.5 * (c * Z + lu.inverse() / c);
    if (!next.allFinite()) return std::nullopt;
    const double change = norm1(next - Z), size = norm1(Z);
    Z = std::move(next);
    const bool stagnated = change <= kSignStagnation * size && change >= previous_change;
    if (change <= kSignTol * size || stagnated) return Z;
    previous_change = change;
  }
  return std::nullopt;
}

// ||A'P + PA - PGP + Q||_F / max(1, ||Q||_F), with G = B R^-1 B'.
double care_residual(const MatrixXd& A, const MatrixXd& G, const MatrixXd& Q, const MatrixXd& P) {
  const MatrixXd res = A.transpose() * P + P * A - P * G * P + Q;
  return res.norm() / std::max(1.0, Q.norm());
}

// One Newton-Kleinman step from a stabilizing P: with K = R^-1 B'P, A - BK = A - GP and
// K'RK = PGP, so the next iterate X solves (A - GP)'X + X(A - GP) + Q + PGP = 0.
MatrixXd newton_kleinman_step(const MatrixXd& A, const MatrixXd& G, const MatrixXd& Q,
                              const MatrixXd& P) {
  const Index n = A.rows();
  const MatrixXd At = (A - G * P).transpose();
  // vec(At X + X At') = (I (x) At + At (x) I) vec(X), column-major vec.
  MatrixXd L = MatrixXd::Zero(n * n, n * n);
  for (Index j = 0; j < n; ++j)
    for (Index l = 0; l < n; ++l) {
      if (j == l) L.block(j * n, l * n, n, n) += At;
      L.block(j * n, l * n, n, n).diagonal().array() += At(j, l);
    }
  const MatrixXd rhs = -(Q + P * G * P);
  const Eigen::VectorXd x =
      Eigen::PartialPivLU<MatrixXd>(L).solve(Eigen::Map<const Eigen::VectorXd>(rhs.data(), n * n));
  const Eigen::Map<const MatrixXd> X(x.data(), n, n);
  return 0.5 * (X + X.transpose());
}

}  // namespace

Eigen::VectorXcd eigenvalues(const MatrixXd& M) {
  return Eigen::EigenSolver<MatrixXd>(M, false).eigenvalues();
}

Eigen::VectorXd symmetric_eigenvalues(const MatrixXd& M) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(M, Eigen::EigenvaluesOnly).eigenvalues();
}

Controllability check_controllability(const MatrixXd& A, const MatrixXd& B) {
  require_pair(A, B, "controllability");
  Controllability result;
  const std::vector<Mode> modes = pbh_modes(A, B);
  const Mode& worst = *std::min_element(
      modes.begin(), modes.end(), [](const Mode& a, const Mode& b) { return a.margin < b.margin; });
  result.margin = worst.margin;
  result.controllable = worst.margin > kControllabilityTol;
  if (!result.controllable) result.uncontrollable_mode = describe(worst.lambda);
  return result;
}

CareSolution solve_care(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q_in,
                        const MatrixXd& R_in) {
  validate(A, B, Q_in, R_in);
  const Index n = A.rows();
  // Q and R pass validation when symmetric within rounding; the CARE is posed with their
  // symmetric parts.
  const MatrixXd Q = 0.5 * (Q_in + Q_in.transpose()), R = 0.5 * (R_in + R_in.transpose());
  // G = B R^-1 B' = W'W with W = L^-1 B' (R = LL'): symmetric PSD by construction, no inverse.
  const MatrixXd W = R.llt().matrixL().solve(B.transpose());
  const MatrixXd G = W.transpose() * W;

  MatrixXd H(2 * n, 2 * n);
  H << A, -G, -Q, -A.transpose();
  CareSolution solution;
  const std::optional<MatrixXd> S = matrix_sign(H, solution.iterations);
  if (!S)
    no_stabilizing_solution(A, B,
                            "the Hamiltonian has eigenvalues on or near the imaginary axis "
                            "(its sign iteration did not converge in " +
                                std::to_string(kMaxSignIterations) +
                                " iterations); usually a mode of "
                                "A on the imaginary axis that Q does not weight");

  // The stable invariant subspace of H, ker(sign(H) + I), is spanned by [I; P]; so
  // (S + I)[I; P] = 0, an overdetermined 2n x n system for P.
  const MatrixXd I = MatrixXd::Identity(n, n);
  MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  lhs << S->topRightCorner(n, n), S->bottomRightCorner(n, n) + I;
  rhs << S->topLeftCorner(n, n) + I, S->bottomLeftCorner(n, n);
  MatrixXd P = lhs.colPivHouseholderQr().solve(-rhs);
  P = 0.5 * (P + P.transpose());
  if (!P.allFinite()) no_stabilizing_solution(A, B, "the solution P is not finite");

  solution.residual = care_residual(A, G, Q, P);
  // Newton-Kleinman converges quadratically from a stabilizing P; keep a step only while it
  // lowers the residual, since at rounding level further steps just trade noise.
  for (int step = 0; step < kMaxNewtonSteps && n <= kMaxRefinedStates; ++step) {
    MatrixXd next = newton_kleinman_step(A, G, Q, P);
    const double residual = care_residual(A, G, Q, next);
    if (!(residual < solution.residual)) break;
    P = std::move(next);
    solution.residual = residual;
    ++solution.iterations;
  }

  const double max_real = eigenvalues(A - G * P).real().maxCoeff();
  if (!(max_real < 0))
    no_stabilizing_solution(A, B,
                            "the closed loop A - B R^-1 B'P is not stable (largest real "
                            "part of its eigenvalues " +
                                format_number(max_real) + ")");
  solution.P = std::move(P);
  return solution;
}

LqrDesign design_lqr(const LinearModel& model, const MatrixXd& Q_in, const MatrixXd& R) {
  const MatrixXd& A = model.A;
  const MatrixXd& B = model.B;
  const Index n = A.rows();
  // State weights are usually written as a list: a column of n weights is Q's diagonal.
  const MatrixXd Q =
      (n > 1 && Q_in.rows() == n && Q_in.cols() == 1) ? MatrixXd(Q_in.col(0).asDiagonal()) : Q_in;

  const Controllability c = check_controllability(A, B);
  if (!c.controllable)
    throw Error("LQR: not controllable: the input cannot move the mode " + c.uncontrollable_mode +
                " (PBH margin " + format_number(c.margin) +
                "); an uncontrollable but stable mode would still admit a solution, but the "
                "plants here must be controllable: check the linearization and B");

  CareSolution care = solve_care(A, B, Q, R);
  LqrDesign design;
  design.K = R.llt().solve(B.transpose() * care.P);
  design.closed_loop_poles = eigenvalues(A - B * design.K);
  design.P = std::move(care.P);
  design.residual = care.residual;
  return design;
}

}  // namespace nefsim::models
