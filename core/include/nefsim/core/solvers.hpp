#pragma once
// Decoder solvers (Nengo's nengo.solvers): find decoders X (n x d) such that A X ~ Y, where
// A (m x n) holds the neurons' rates at m eval points and Y (m x d) the target values there.
// The activity matrix can be generated in row blocks so that large ensembles never hold all
// of A at once (A for 10,000 neurons at Nengo's 20,000 eval points would take 1.6 GB).

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace nefsim {

/// Rows of the activity matrix on demand: fill(row0, rows, out) writes A[row0 : row0+rows, :]
/// into out (rows x n, resized by the caller).
struct ActivitySource {
  std::size_t rows = 0;  // m, the number of eval points
  std::size_t cols = 0;  // n, the number of neurons
  std::function<void(std::size_t row0, std::size_t count, Eigen::MatrixXd& out)> fill;
};

/// An ActivitySource over an explicit matrix.
ActivitySource activities_from(const Eigen::MatrixXd& A);

struct SolveInfo {
  Eigen::VectorXd rmses;  // per target dimension: sqrt(mean((A X - Y)^2)) over eval points
  double seconds = 0.0;   // wall time of the solve
  std::string method;     // e.g. "cholesky-primal"
};

class Solver {
 public:
  virtual ~Solver() = default;
  /// Decoders (n x d) for targets Y (m x d).
  virtual Eigen::MatrixXd solve(const ActivitySource& A, const Eigen::MatrixXd& Y,
                                SolveInfo& info) const = 0;
  Eigen::MatrixXd solve(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Y, SolveInfo& info) const {
    return solve(activities_from(A), Y, info);
  }
  virtual std::string name() const = 0;
  virtual std::map<std::string, double> params() const = 0;
  /// Nengo's Solver.compositional: whether solving for L Y gives L X, so that full weights
  /// are the decoders times the post's encoders. Non-compositional solvers (NNLS, LstsqDrop)
  /// must solve for the weights directly.
  virtual bool compositional() const { return true; }
  /// "lstsq_l2(reg=0.1)": unique per solver and parameters (decoder caches key on it).
  virtual std::string describe() const;
};
using SolverPtr = std::shared_ptr<const Solver>;

/// Least squares with L2 regularisation, Nengo's default: sigma = reg * max(A) and
/// X = (A^T A + m sigma^2 I)^-1 A^T Y by Cholesky when m >= n (the primal), else
/// X = A^T (A A^T + m sigma^2 I)^-1 Y (the dual). The primal accumulates A^T A over row
/// blocks of A.
class LstsqL2 final : public Solver {
 public:
  explicit LstsqL2(double reg = 0.1);
  Eigen::MatrixXd solve(const ActivitySource& A, const Eigen::MatrixXd& Y,
                        SolveInfo& info) const override;
  using Solver::solve;
  std::string name() const override { return "lstsq_l2"; }
  std::map<std::string, double> params() const override { return {{"reg", reg_}}; }
  double reg() const { return reg_; }

 private:
  double reg_;
};

/// Unregularised least squares (minimum-norm, by singular value decomposition), with
/// singular values at most rcond * the largest treated as zero (Nengo's Lstsq, rcond 0.01,
/// as numpy.linalg.lstsq).
class Lstsq final : public Solver {
 public:
  explicit Lstsq(double rcond = 0.01);
  Eigen::MatrixXd solve(const ActivitySource& A, const Eigen::MatrixXd& Y,
                        SolveInfo& info) const override;
  using Solver::solve;
  std::string name() const override { return "lstsq"; }
  std::map<std::string, double> params() const override { return {{"rcond", rcond_}}; }

 private:
  double rcond_;
};

/// Nengo's LstsqL2nz: LstsqL2 with a regulariser per neuron, sigma_j = reg * max|A| *
/// sqrt(fraction of eval points where neuron j is active), and the largest sigma for a neuron
/// never active. Always the primal X = (A^T A + m diag(sigma^2))^-1 A^T Y (Nengo's Cholesky
/// does not take the dual with per-neuron sigmas), accumulated over row blocks.
class LstsqL2nz final : public Solver {
 public:
  explicit LstsqL2nz(double reg = 0.1);
  Eigen::MatrixXd solve(const ActivitySource& A, const Eigen::MatrixXd& Y,
                        SolveInfo& info) const override;
  using Solver::solve;
  std::string name() const override { return "lstsq_l2nz"; }
  std::map<std::string, double> params() const override { return {{"reg", reg_}}; }

 private:
  double reg_;
};

/// Non-negative least squares, per target column: argmin |A x - y| subject to x >= 0
/// (Nengo's Nnls, there scipy.optimize.nnls). Lawson and Hanson's active-set method run on
/// the Gram matrix A^T A, which is accumulated over row blocks (so A is never held whole).
class Nnls final : public Solver {
 public:
  Nnls() = default;
  Eigen::MatrixXd solve(const ActivitySource& A, const Eigen::MatrixXd& Y,
                        SolveInfo& info) const override;
  using Solver::solve;
  std::string name() const override { return "nnls"; }
  std::map<std::string, double> params() const override { return {}; }
  bool compositional() const override { return false; }
};

/// Nengo's NnlsL2, exactly its formulation: with G = A^T A + m diag(sigma^2), each column is
/// argmin |G x - A^T max(y, 0)| subject to x >= 0 (an NNLS on the regularised normal
/// equations, the targets clipped at zero as Nengo clips them). sigma = reg * max(A) for every
/// neuron, or (nonzero = true, Nengo's NnlsL2nz) reg * max(A) * sqrt(fraction of eval points
/// where neuron j is positive), 1 for a neuron never positive.
class NnlsL2 final : public Solver {
 public:
  explicit NnlsL2(double reg = 0.1, bool nonzero = false);
  Eigen::MatrixXd solve(const ActivitySource& A, const Eigen::MatrixXd& Y,
                        SolveInfo& info) const override;
  using Solver::solve;
  std::string name() const override { return nonzero_ ? "nnls_l2nz" : "nnls_l2"; }
  std::map<std::string, double> params() const override { return {{"reg", reg_}}; }
  bool compositional() const override { return false; }

 private:
  double reg_;
  bool nonzero_;
};

/// Nengo's LstsqDrop: decoders from solver1, then the fraction `drop` of all their entries
/// nearest zero set to zero (those below the magnitude at sorted index round(drop * n d)),
/// then each target column solved again by solver2 on the activities of the neurons it kept.
/// Nengo's defaults are solver1 = LstsqL2(reg=0.001), solver2 = LstsqL2(reg=0.1). Where
/// round(drop * n d) is past the last entry (Nengo raises an IndexError), all are dropped.
class LstsqDrop final : public Solver {
 public:
  explicit LstsqDrop(double drop = 0.25, SolverPtr solver1 = nullptr, SolverPtr solver2 = nullptr);
  Eigen::MatrixXd solve(const ActivitySource& A, const Eigen::MatrixXd& Y,
                        SolveInfo& info) const override;
  using Solver::solve;
  std::string name() const override { return "lstsq_drop"; }
  /// drop, and reg1 and reg2 when the solvers are LstsqL2 (as the registry makes them).
  std::map<std::string, double> params() const override;
  bool compositional() const override { return false; }
  /// "lstsq_drop(drop=0.25, reg1=0.001, reg2=0.1)", or with solver1=..., solver2=... spelled
  /// out when they are other solvers.
  std::string describe() const override;
  const SolverPtr& solver1() const { return solver1_; }
  const SolverPtr& solver2() const { return solver2_; }

 private:
  double drop_;
  SolverPtr solver1_, solver2_;
};

/// Lawson and Hanson's NNLS on a Gram matrix: x = argmin 1/2 x^T G x - c^T x subject to
/// x >= 0, for G = M^T M (symmetric positive semidefinite, both triangles stored) and
/// c = M^T b, which is argmin |M x - b| over x >= 0. The passive set's Cholesky factor grows
/// by one row as each variable enters and is refactored when variables leave. Reuse one
/// workspace across right-hand sides to allocate once. Throws BuildError when 3n iterations
/// do not converge.
class NnlsWorkspace {
 public:
  /// Returns the number of outer iterations taken.
  int solve(const Eigen::Ref<const Eigen::MatrixXd>& G, const Eigen::Ref<const Eigen::VectorXd>& c,
            Eigen::Ref<Eigen::VectorXd> x);

 private:
  bool append(const Eigen::Ref<const Eigen::MatrixXd>& G, Eigen::Index j);
  void refactor(const Eigen::Ref<const Eigen::MatrixXd>& G);
  void solve_passive(const Eigen::Ref<const Eigen::VectorXd>& c);

  Eigen::MatrixXd L_;  // the passive set's Cholesky factor, k x k in the top left
  Eigen::VectorXd z_, w_, rhs_;
  std::vector<Eigen::Index> passive_;  // in the factor's order
  std::vector<char> in_passive_, excluded_;
};

/// Creates a registered solver from its name and parameters; ValidationError otherwise.
SolverPtr make_solver(const std::string& name, const std::map<std::string, double>& params = {});
std::vector<std::string> solver_names();

}  // namespace nefsim
