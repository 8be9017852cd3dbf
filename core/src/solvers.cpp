#include "nefsim/core/solvers.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>

#include "dense_kernels.hpp"
#include "nefsim/core/errors.hpp"
#include "nefsim/core/format.hpp"
#include "registry.hpp"

namespace nefsim {
namespace {

using Clock = std::chrono::steady_clock;

// Rows of A held at once by the primal solve: 256 x 10,000 neurons is 20 MB. Fewer rows
// narrow each block's range of active neurons (see nonzero_columns) and need less fresh
// memory; more rows make each Gram update more efficient. Of 128, 256, 512 and 1024 rows,
// 256 was as fast as any (1-D LIF: 0.19 s at n = 2048, 11.5-12 s at n = 10,000).
constexpr std::size_t kBlockRows = 256;

Eigen::Index idx(std::size_t n) { return static_cast<Eigen::Index>(n); }

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void check_problem(const std::string& solver, const ActivitySource& A, const Eigen::MatrixXd& Y) {
  if (!A.fill) throw InternalError(solver + ": activity source without a fill function");
  if (A.rows == 0 || A.cols == 0)
    throw BuildError(solver + ": needs at least one eval point and one neuron (activities are " +
                     std::to_string(A.rows) + "x" + std::to_string(A.cols) + ")");
  if (idx(A.rows) != Y.rows())
    throw BuildError(solver + ": " + std::to_string(Y.rows()) + " target rows for " +
                     std::to_string(A.rows) + " eval points");
  if (!Y.allFinite()) throw BuildError(solver + ": the targets contain a non-finite value");
}

void check_finite(const std::string& solver, const Eigen::MatrixXd& activities) {
  if (!activities.allFinite())
    throw BuildError(solver + ": the neuron activities contain a non-finite value");
}

// Calls fn(row0, block) for consecutive row blocks of A, in order.
template <class Fn>
void for_each_block(const ActivitySource& A, Fn fn) {
  Eigen::MatrixXd block;
  for (std::size_t row0 = 0; row0 < A.rows; row0 += kBlockRows) {
    const std::size_t count = std::min(kBlockRows, A.rows - row0);
    block.resize(idx(count), idx(A.cols));
    A.fill(row0, count, block);
    fn(idx(row0), block);
  }
}

Eigen::MatrixXd materialise(const std::string& solver, const ActivitySource& A) {
  Eigen::MatrixXd full(idx(A.rows), idx(A.cols));
  A.fill(0, A.rows, full);
  check_finite(solver, full);
  return full;
}

// sqrt(mean((A X - Y)^2)) per column of Y, computing A X a block of rows at a time.
Eigen::VectorXd rmses(const ActivitySource& A, const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y) {
  Eigen::ArrayXd sum_sq = Eigen::ArrayXd::Zero(Y.cols());
  for_each_block(A, [&](Eigen::Index row0, const Eigen::MatrixXd& block) {
    const Eigen::MatrixXd err = block * X - Y.middleRows(row0, block.rows());
    sum_sq += err.array().square().colwise().sum().transpose();
  });
  return (sum_sq / static_cast<double>(A.rows)).sqrt().matrix();
}

// Solves G Z = B, factoring G in place (lower triangle used), G = the regularised Gram matrix.
Eigen::MatrixXd cholesky_solve(const std::string& solver, Eigen::Ref<Eigen::MatrixXd> G,
                               Eigen::MatrixXd B) {
  if (!dense::cholesky(G))
    throw BuildError(solver +
                     ": the Cholesky factorisation failed (the regularised Gram matrix is "
                     "not positive definite); increase reg");
  dense::cholesky_solve(G, B);
  return B;
}

// The columns [lo, hi) outside which a block of A is zero. A 1-D ensemble whose eval points
// are sorted and whose neurons are ordered by encoder sign and intercept (as the builder
// presents them) has about half its neurons silent in any block, all at the two ends, so
// the Gram update shrinks to a quarter of the work.
std::pair<Eigen::Index, Eigen::Index> nonzero_columns(const Eigen::MatrixXd& block) {
  Eigen::Index lo = 0, hi = block.cols();
  while (lo < hi && (block.col(lo).array() == 0.0).all()) ++lo;
  while (hi > lo && (block.col(hi - 1).array() == 0.0).all()) --hi;
  return {lo, hi};
}

// The primal solve's RMSEs from what it already holds, instead of a second pass over A:
// with L L^T = A^T A + lambda I,  |A x - y|^2 = |L^T x|^2 - lambda |x|^2 - 2 x.(A^T y) + |y|^2.
// Rounding leaves an absolute error of about 1e-16 |y|^2 in the sum, so an RMSE is exact to
// ~1e-16 |y|^2 / (m RMSE): far below any fit a decoder reaches, ~1e-8 for an exact fit.
Eigen::VectorXd primal_rmses(const Eigen::Ref<const Eigen::MatrixXd>& L, double lambda,
                             const Eigen::MatrixXd& X, const Eigen::MatrixXd& AtY,
                             const Eigen::MatrixXd& Y) {
  const Eigen::MatrixXd LtX = L.triangularView<Eigen::Lower>().transpose() * X;
  Eigen::VectorXd out(Y.cols());
  for (Eigen::Index c = 0; c < Y.cols(); ++c) {
    const double sum_sq = LtX.col(c).squaredNorm() - lambda * X.col(c).squaredNorm() -
                          2.0 * X.col(c).dot(AtY.col(c)) + Y.col(c).squaredNorm();
    out[c] = std::sqrt(std::max(sum_sq, 0.0) / static_cast<double>(Y.rows()));
  }
  return out;
}

}  // namespace

ActivitySource activities_from(const Eigen::MatrixXd& A) {
  // Refers to A, which must outlive the source (as it does inside Solver::solve).
  const Eigen::MatrixXd* a = &A;
  return {static_cast<std::size_t>(A.rows()), static_cast<std::size_t>(A.cols()),
          [a](std::size_t row0, std::size_t count, Eigen::MatrixXd& out) {
            out = a->middleRows(idx(row0), idx(count));
          }};
}

std::string Solver::describe() const { return describe_call(name(), params()); }

LstsqL2::LstsqL2(double reg) : reg_(reg) {
  if (!(std::isfinite(reg) && reg >= 0))
    throw ValidationError("lstsq_l2", "reg", "must be >= 0 (got " + format_number(reg) + ")");
}

// Nengo's LstsqL2 with its Cholesky solver: the primal when m >= n, else the dual.
Eigen::MatrixXd LstsqL2::solve(const ActivitySource& A, const Eigen::MatrixXd& Y,
                               SolveInfo& info) const {
  const auto t0 = Clock::now();
  check_problem(name(), A, Y);
  const auto m = static_cast<double>(A.rows);
  Eigen::MatrixXd X;
  if (A.rows >= A.cols) {
    // One pass accumulates the lower triangle of A^T A, A^T Y and max(A); the regularisation
    // m sigma^2 depends on max(A), so it is added to the diagonal afterwards.
    const Eigen::Index n = idx(A.cols);
    dense::SquareBuffer gram(n);
    Eigen::Map<Eigen::MatrixXd>& G = gram.matrix();
    Eigen::MatrixXd AtY = Eigen::MatrixXd::Zero(n, Y.cols());
    double max_a = -std::numeric_limits<double>::infinity();
    for_each_block(A, [&](Eigen::Index row0, const Eigen::MatrixXd& block) {
      check_finite(name(), block);
      max_a = std::max(max_a, block.maxCoeff());
      const auto [lo, hi] = nonzero_columns(block);
      dense::add_gram(G, block, lo, hi - lo);
      AtY.middleRows(lo, hi - lo).noalias() +=
          block.middleCols(lo, hi - lo).transpose() * Y.middleRows(row0, block.rows());
    });
    const double sigma = reg_ * max_a;
    G.diagonal().array() += m * (sigma * sigma);
    X = cholesky_solve(name(), G, AtY);
    info.method = "cholesky-primal";
    info.rmses = primal_rmses(G, m * sigma * sigma, X, AtY, Y);
  } else {
    const Eigen::MatrixXd full = materialise(name(), A);
    const double sigma = reg_ * full.maxCoeff();
    Eigen::MatrixXd G = Eigen::MatrixXd::Zero(full.rows(), full.rows());
    G.selfadjointView<Eigen::Lower>().rankUpdate(full);
    G.diagonal().array() += m * (sigma * sigma);
    X = full.transpose() * cholesky_solve(name(), G, Y);
    info.method = "cholesky-dual";
    info.rmses = rmses(activities_from(full), X, Y);
  }
  info.seconds = seconds_since(t0);
  return X;
}

Lstsq::Lstsq(double rcond) : rcond_(rcond) {
  if (!(std::isfinite(rcond) && rcond >= 0))
    throw ValidationError("lstsq", "rcond", "must be >= 0 (got " + format_number(rcond) + ")");
}

Eigen::MatrixXd Lstsq::solve(const ActivitySource& A, const Eigen::MatrixXd& Y,
                             SolveInfo& info) const {
  const auto t0 = Clock::now();
  check_problem(name(), A, Y);
  const Eigen::MatrixXd full = materialise(name(), A);
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(full.rows(), full.cols());
  cod.setThreshold(rcond_);  // before compute(): the rank it decides shapes the decomposition
  cod.compute(full);
  Eigen::MatrixXd X = cod.solve(Y);
  info.method = "complete-orthogonal";
  info.rmses = rmses(activities_from(full), X, Y);
  info.seconds = seconds_since(t0);
  return X;
}

namespace {

template <class T>
SolverPtr make_default() {
  return std::make_shared<T>();
}

const RegistryEntry<SolverPtr> kRegistry[] = {
    {"lstsq_l2", make_default<LstsqL2>,
     [](const Params& p) -> SolverPtr { return std::make_shared<LstsqL2>(p.at("reg")); }},
    {"lstsq", make_default<Lstsq>,
     [](const Params& p) -> SolverPtr { return std::make_shared<Lstsq>(p.at("rcond")); }},
};

}  // namespace

std::vector<std::string> solver_names() { return registered_names<SolverPtr>(kRegistry); }

SolverPtr make_solver(const std::string& name, const Params& params) {
  return make_registered<SolverPtr>(kRegistry, "solver", "solver", name, params);
}

}  // namespace nefsim
