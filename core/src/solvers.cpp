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
  // numpy.linalg.lstsq's cut-off: singular values at most rcond * the largest are zero. (A
  // rank-revealing QR's pivots are not singular values: on LIF activities its rank, and so
  // its decoders, differed from Nengo's.)
  Eigen::BDCSVD<Eigen::MatrixXd> svd(full, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(rcond_);
  Eigen::MatrixXd X = svd.solve(Y);
  info.method = "svd";
  info.rmses = rmses(activities_from(full), X, Y);
  info.seconds = seconds_since(t0);
  return X;
}

namespace {

// One pass over A: the Gram matrix A^T A (both triangles), A^T Y, and what the solvers'
// regularisers are computed from.
struct GramPass {
  Eigen::MatrixXd G, AtY;
  double max = -std::numeric_limits<double>::infinity(), max_abs = 0.0;
  Eigen::VectorXd nonzero, positive;  // per neuron, the eval points where A != 0 and A > 0
};

GramPass gram_pass(const std::string& solver, const ActivitySource& A, const Eigen::MatrixXd& Y) {
  const Eigen::Index n = idx(A.cols);
  GramPass p;
  p.G = Eigen::MatrixXd::Zero(n, n);
  p.AtY = Eigen::MatrixXd::Zero(n, Y.cols());
  p.nonzero = Eigen::VectorXd::Zero(n);
  p.positive = Eigen::VectorXd::Zero(n);
  for_each_block(A, [&](Eigen::Index row0, const Eigen::MatrixXd& block) {
    check_finite(solver, block);
    p.max = std::max(p.max, block.maxCoeff());
    p.max_abs = std::max(p.max_abs, block.cwiseAbs().maxCoeff());
    p.nonzero += (block.array() != 0.0).cast<double>().colwise().sum().transpose().matrix();
    p.positive += (block.array() > 0.0).cast<double>().colwise().sum().transpose().matrix();
    const auto [lo, hi] = nonzero_columns(block);
    dense::add_gram(p.G, block, lo, hi - lo);
    p.AtY.middleRows(lo, hi - lo).noalias() +=
        block.middleCols(lo, hi - lo).transpose() * Y.middleRows(row0, block.rows());
  });
  p.G.triangularView<Eigen::StrictlyUpper>() = p.G.transpose();
  return p;
}

// sqrt(mean((A x - y)^2)) per column from G = A^T A and A^T Y: |Ax - y|^2 = x^T G x -
// 2 x^T A^T y + |y|^2 (the same rounding as primal_rmses).
Eigen::VectorXd gram_rmses(const Eigen::MatrixXd& G, const Eigen::MatrixXd& AtY,
                           const Eigen::MatrixXd& X, const Eigen::MatrixXd& Y) {
  Eigen::VectorXd out(Y.cols());
  for (Eigen::Index c = 0; c < Y.cols(); ++c) {
    const double sum_sq =
        X.col(c).dot(G * X.col(c)) - 2.0 * X.col(c).dot(AtY.col(c)) + Y.col(c).squaredNorm();
    out[c] = std::sqrt(std::max(sum_sq, 0.0) / static_cast<double>(Y.rows()));
  }
  return out;
}

void check_reg(const char* solver, double reg) {
  if (!(std::isfinite(reg) && reg >= 0))
    throw ValidationError(solver, "reg", "must be >= 0 (got " + format_number(reg) + ")");
}

}  // namespace

LstsqL2nz::LstsqL2nz(double reg) : reg_(reg) { check_reg("lstsq_l2nz", reg); }

Eigen::MatrixXd LstsqL2nz::solve(const ActivitySource& A, const Eigen::MatrixXd& Y,
                                 SolveInfo& info) const {
  const auto t0 = Clock::now();
  check_problem(name(), A, Y);
  const auto m = static_cast<double>(A.rows);
  GramPass p = gram_pass(name(), A, Y);
  // sigma_j = reg max|A| sqrt(mean(|A_j| > 0)); a neuron never active gets the largest.
  Eigen::VectorXd sigma = (reg_ * p.max_abs) * (p.nonzero / m).cwiseSqrt();
  const double largest = sigma.maxCoeff();
  for (double& s : sigma)
    if (s == 0.0) s = largest;
  const Eigen::VectorXd lambda = m * sigma.cwiseAbs2();
  const Eigen::MatrixXd G = p.G;  // A^T A, for the RMSEs
  p.G.diagonal() += lambda;
  Eigen::MatrixXd X = cholesky_solve(name(), p.G, p.AtY);
  info.method = "cholesky-primal";
  info.rmses = gram_rmses(G, p.AtY, X, Y);
  info.seconds = seconds_since(t0);
  return X;
}

Eigen::MatrixXd Nnls::solve(const ActivitySource& A, const Eigen::MatrixXd& Y,
                            SolveInfo& info) const {
  const auto t0 = Clock::now();
  check_problem(name(), A, Y);
  const GramPass p = gram_pass(name(), A, Y);
  Eigen::MatrixXd X(p.G.rows(), Y.cols());
  NnlsWorkspace work;
  for (Eigen::Index c = 0; c < Y.cols(); ++c) {
    Eigen::Ref<Eigen::VectorXd> x = X.col(c);
    work.solve(p.G, p.AtY.col(c), x);
  }
  info.method = "lawson-hanson";
  info.rmses = gram_rmses(p.G, p.AtY, X, Y);
  info.seconds = seconds_since(t0);
  return X;
}

NnlsL2::NnlsL2(double reg, bool nonzero) : reg_(reg), nonzero_(nonzero) {
  check_reg(nonzero ? "nnls_l2nz" : "nnls_l2", reg);
}

Eigen::MatrixXd NnlsL2::solve(const ActivitySource& A, const Eigen::MatrixXd& Y,
                              SolveInfo& info) const {
  const auto t0 = Clock::now();
  check_problem(name(), A, Y);
  const auto m = static_cast<double>(A.rows);
  const Eigen::Index d = Y.cols();
  // A^T max(Y, 0) for the solve and A^T Y for the RMSEs, in one pass.
  Eigen::MatrixXd both(Y.rows(), 2 * d);
  both << Y.cwiseMax(0.0), Y;
  const GramPass p = gram_pass(name(), A, both);
  Eigen::VectorXd sigma = Eigen::VectorXd::Constant(p.G.rows(), reg_ * p.max);
  if (nonzero_) {
    // Nengo's NnlsL2nz: reg max(A) sqrt(mean(A_j > 0)), and 1 where that is 0.
    sigma = sigma.cwiseProduct((p.positive / m).cwiseSqrt());
    for (double& s : sigma)
      if (s == 0.0) s = 1.0;
  }
  Eigen::MatrixXd GA = p.G;
  GA.diagonal() += m * sigma.cwiseAbs2();
  // NNLS of GA x ~ A^T max(y, 0), through its own normal equations GA^T GA (GA symmetric).
  Eigen::MatrixXd G2(GA.rows(), GA.cols());
  G2.noalias() = GA * GA;
  G2.triangularView<Eigen::StrictlyUpper>() = G2.transpose();  // exactly symmetric
  const Eigen::MatrixXd C = GA * p.AtY.leftCols(d);
  Eigen::MatrixXd X(GA.rows(), d);
  NnlsWorkspace work;
  for (Eigen::Index c = 0; c < d; ++c) {
    Eigen::Ref<Eigen::VectorXd> x = X.col(c);
    work.solve(G2, C.col(c), x);
  }
  info.method = "lawson-hanson (regularised normal equations)";
  info.rmses = gram_rmses(p.G, p.AtY.rightCols(d), X, Y);
  info.seconds = seconds_since(t0);
  return X;
}

LstsqDrop::LstsqDrop(double drop, SolverPtr solver1, SolverPtr solver2)
    : drop_(drop),
      solver1_(solver1 ? std::move(solver1) : std::make_shared<LstsqL2>(0.001)),
      solver2_(solver2 ? std::move(solver2) : std::make_shared<LstsqL2>(0.1)) {
  if (!(std::isfinite(drop) && drop >= 0 && drop <= 1))
    throw ValidationError("lstsq_drop", "drop",
                          "must be in [0, 1] (got " + format_number(drop) + ")");
}

std::map<std::string, double> LstsqDrop::params() const {
  std::map<std::string, double> p{{"drop", drop_}};
  const auto* l1 = dynamic_cast<const LstsqL2*>(solver1_.get());
  const auto* l2 = dynamic_cast<const LstsqL2*>(solver2_.get());
  if (l1 && l2) {
    p["reg1"] = l1->reg();
    p["reg2"] = l2->reg();
  }
  return p;
}

std::string LstsqDrop::describe() const {
  const std::map<std::string, double> p = params();
  if (p.size() == 3) return describe_call(name(), p);
  return name() + "(drop=" + format_number(drop_) + ", solver1=" + solver1_->describe() +
         ", solver2=" + solver2_->describe() + ")";
}

Eigen::MatrixXd LstsqDrop::solve(const ActivitySource& A, const Eigen::MatrixXd& Y,
                                 SolveInfo& info) const {
  const auto t0 = Clock::now();
  check_problem(name(), A, Y);
  SolveInfo first;
  Eigen::MatrixXd X = solver1_->solve(A, Y, first);
  // Nengo: threshold = sort(|X|)[round(drop * size)], entries below it dropped. np.round
  // rounds halves to even, as nearbyint does in the default rounding mode.
  std::vector<double> magnitudes(static_cast<std::size_t>(X.size()));
  for (Eigen::Index i = 0; i < X.size(); ++i)
    magnitudes[static_cast<std::size_t>(i)] = std::abs(X.data()[i]);
  const double at = std::nearbyint(drop_ * static_cast<double>(magnitudes.size()));
  double threshold = std::numeric_limits<double>::infinity();
  if (at < static_cast<double>(magnitudes.size())) {
    const auto k = static_cast<std::ptrdiff_t>(at);
    std::nth_element(magnitudes.begin(), magnitudes.begin() + k, magnitudes.end());
    threshold = magnitudes[static_cast<std::size_t>(k)];
  }
  X = (X.array().abs() < threshold).select(0.0, X);
  // Each column again on the neurons it kept (their activities a block at a time).
  std::string second_method;
  std::vector<Eigen::Index> kept;
  Eigen::MatrixXd scratch;
  for (Eigen::Index c = 0; c < X.cols(); ++c) {
    kept.clear();
    for (Eigen::Index j = 0; j < X.rows(); ++j)
      if (X(j, c) != 0.0) kept.push_back(j);
    if (kept.empty()) continue;
    ActivitySource sub;
    sub.rows = A.rows;
    sub.cols = kept.size();
    sub.fill = [&](std::size_t row0, std::size_t count, Eigen::MatrixXd& out) {
      scratch.resize(idx(count), idx(A.cols));
      A.fill(row0, count, scratch);
      out = scratch(Eigen::all, kept);
    };
    SolveInfo second;
    const Eigen::MatrixXd x = solver2_->solve(sub, Y.col(c), second);
    for (std::size_t i = 0; i < kept.size(); ++i) X(kept[i], c) = x(idx(i), 0);
    second_method = second.method;
  }
  info.method = first.method + ", then " + (second_method.empty() ? "none" : second_method);
  info.rmses = rmses(A, X, Y);
  info.seconds = seconds_since(t0);
  return X;
}

namespace {
// Below this fraction of its own squared norm left outside the passive columns' span, a
// column is taken as dependent on them (Lawson and Hanson's test, on the Gram matrix).
constexpr double kDependent = 1e-12;
}  // namespace

bool NnlsWorkspace::append(const Eigen::Ref<const Eigen::MatrixXd>& G, Eigen::Index j) {
  const auto k = static_cast<Eigen::Index>(passive_.size());
  for (Eigen::Index p = 0; p < k; ++p) rhs_[p] = G(passive_[static_cast<std::size_t>(p)], j);
  auto l = rhs_.head(k);
  L_.topLeftCorner(k, k).triangularView<Eigen::Lower>().solveInPlace(l);
  const double d2 = G(j, j) - l.squaredNorm();
  if (!(d2 > kDependent * G(j, j))) return false;
  L_.row(k).head(k) = l.transpose();
  L_(k, k) = std::sqrt(d2);
  passive_.push_back(j);
  in_passive_[static_cast<std::size_t>(j)] = 1;
  return true;
}

void NnlsWorkspace::solve_passive(const Eigen::Ref<const Eigen::VectorXd>& c) {
  const auto k = static_cast<Eigen::Index>(passive_.size());
  for (Eigen::Index p = 0; p < k; ++p) z_[p] = c[passive_[static_cast<std::size_t>(p)]];
  auto z = z_.head(k);
  const auto Lk = L_.topLeftCorner(k, k);
  Lk.triangularView<Eigen::Lower>().solveInPlace(z);
  Lk.triangularView<Eigen::Lower>().transpose().solveInPlace(z);
}

int NnlsWorkspace::solve(const Eigen::Ref<const Eigen::MatrixXd>& G,
                         const Eigen::Ref<const Eigen::VectorXd>& c,
                         Eigen::Ref<Eigen::VectorXd> x) {
  const Eigen::Index n = G.rows();
  if (G.cols() != n || c.size() != n || x.size() != n)
    throw InternalError("nnls: a Gram matrix, right-hand side and solution of unequal sizes");
  if (L_.rows() != n) L_.resize(n, n);
  z_.resize(n);
  w_.resize(n);
  rhs_.resize(n);
  passive_.clear();
  passive_.reserve(static_cast<std::size_t>(n));
  in_passive_.assign(static_cast<std::size_t>(n), 0);
  excluded_.assign(static_cast<std::size_t>(n), 0);
  x.setZero();
  const double eps = std::numeric_limits<double>::epsilon();
  const double g_max = n > 0 ? G.cwiseAbs().maxCoeff() : 0.0;
  const double c_max = n > 0 ? c.cwiseAbs().maxCoeff() : 0.0;
  const long max_iterations = 3 * static_cast<long>(n);
  long iterations = 0;
  const auto count_iteration = [&] {
    if (++iterations > max_iterations)
      throw BuildError("nnls: Lawson-Hanson did not converge in " + std::to_string(max_iterations) +
                       " iterations");
  };
  // Drops the passive variables whose x is no longer positive (and `forced`), then refactors.
  std::vector<Eigen::Index> kept;
  kept.reserve(static_cast<std::size_t>(n));
  const auto drop_nonpositive = [&](Eigen::Index forced) {
    kept.clear();
    for (const Eigen::Index j : passive_) {
      if (j != forced && x[j] > 0.0) kept.push_back(j);
      else x[j] = 0.0;
      in_passive_[static_cast<std::size_t>(j)] = 0;
    }
    passive_.clear();
    for (const Eigen::Index j : kept)
      if (!append(G, j)) x[j] = 0.0;  // dependent on those before it, after rounding
  };
  for (;;) {
    // The negative gradient w = c - G x, and the most promising variable at zero.
    w_ = c;
    for (const Eigen::Index j : passive_) w_.noalias() -= G.col(j) * x[j];
    const double tol = 10.0 * eps * static_cast<double>(n) * (c_max + g_max * x.lpNorm<1>());
    Eigen::Index t = -1;
    double best = tol;
    for (Eigen::Index j = 0; j < n; ++j)
      if (!in_passive_[static_cast<std::size_t>(j)] && !excluded_[static_cast<std::size_t>(j)] &&
          w_[j] > best) {
        best = w_[j];
        t = j;
      }
    if (t < 0) break;
    count_iteration();
    if (!append(G, t)) {
      excluded_[static_cast<std::size_t>(t)] = 1;
      continue;
    }
    solve_passive(c);
    if (!(z_[static_cast<Eigen::Index>(passive_.size()) - 1] > 0.0)) {
      // Entering t does not help after rounding (w_t was at the tolerance's edge): undo. The
      // factor's leading block is still that of the remaining passive set.
      passive_.pop_back();
      in_passive_[static_cast<std::size_t>(t)] = 0;
      excluded_[static_cast<std::size_t>(t)] = 1;
      continue;
    }
    // Step towards z until it is feasible, dropping the variables that reach zero.
    for (;;) {
      double alpha = std::numeric_limits<double>::infinity();
      Eigen::Index blocking = -1;
      for (std::size_t p = 0; p < passive_.size(); ++p) {
        const double zp = z_[static_cast<Eigen::Index>(p)];
        if (zp > 0.0) continue;
        const double xj = x[passive_[p]];
        const double a = xj / (xj - zp);
        if (a < alpha) {
          alpha = a;
          blocking = passive_[p];
        }
      }
      if (blocking < 0) break;
      count_iteration();
      for (std::size_t p = 0; p < passive_.size(); ++p) {
        const Eigen::Index j = passive_[p];
        x[j] += alpha * (z_[static_cast<Eigen::Index>(p)] - x[j]);
      }
      drop_nonpositive(blocking);
      solve_passive(c);
    }
    for (std::size_t p = 0; p < passive_.size(); ++p)
      x[passive_[p]] = z_[static_cast<Eigen::Index>(p)];
  }
  return static_cast<int>(iterations);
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
    {"lstsq_l2nz", make_default<LstsqL2nz>,
     [](const Params& p) -> SolverPtr { return std::make_shared<LstsqL2nz>(p.at("reg")); }},
    {"lstsq_drop", make_default<LstsqDrop>,
     [](const Params& p) -> SolverPtr {
       return std::make_shared<LstsqDrop>(p.at("drop"), std::make_shared<LstsqL2>(p.at("reg1")),
                                          std::make_shared<LstsqL2>(p.at("reg2")));
     }},
    {"nnls", make_default<Nnls>,
     [](const Params&) -> SolverPtr { return std::make_shared<Nnls>(); }},
    {"nnls_l2", make_default<NnlsL2>,
     [](const Params& p) -> SolverPtr { return std::make_shared<NnlsL2>(p.at("reg")); }},
    {"nnls_l2nz", [] { return SolverPtr(std::make_shared<NnlsL2>(0.1, true)); },
     [](const Params& p) -> SolverPtr { return std::make_shared<NnlsL2>(p.at("reg"), true); }},
};

}  // namespace

std::vector<std::string> solver_names() { return registered_names<SolverPtr>(kRegistry); }

SolverPtr make_solver(const std::string& name, const Params& params) {
  return make_registered<SolverPtr>(kRegistry, "solver", "solver", name, params);
}

}  // namespace nefsim
