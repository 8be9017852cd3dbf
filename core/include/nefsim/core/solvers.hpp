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
  /// "lstsq_l2(reg=0.1)".
  std::string describe() const;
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

/// Unregularised least squares (minimum-norm, by complete orthogonal decomposition), with
/// singular values below rcond * the largest treated as zero (Nengo's Lstsq, rcond 0.01).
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

/// Creates a registered solver from its name and parameters; ValidationError otherwise.
SolverPtr make_solver(const std::string& name, const std::map<std::string, double>& params = {});
std::vector<std::string> solver_names();

}  // namespace nefsim
