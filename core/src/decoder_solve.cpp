#include "nefsim/core/decoder_solve.hpp"

#include <algorithm>
#include <numeric>
#include <utility>
#include <vector>

namespace nefsim {

Eigen::MatrixXd solve_decoders(const Solver& solver, const TuningCurves& tuning,
                               const Eigen::MatrixXd& eval_points, const Eigen::MatrixXd& targets,
                               SolveInfo& info) {
  const auto m = static_cast<std::size_t>(eval_points.rows()),
             n = static_cast<std::size_t>(tuning.bias.size());
  std::vector<Eigen::Index> rows(m), cols(n);
  std::iota(rows.begin(), rows.end(), 0);
  std::iota(cols.begin(), cols.end(), 0);
  if (eval_points.cols() == 1) {
    std::stable_sort(rows.begin(), rows.end(), [&](Eigen::Index a, Eigen::Index b) {
      return eval_points(a, 0) < eval_points(b, 0);
    });
    const auto key = [&](Eigen::Index j) {
      const bool positive = tuning.encoders(j, 0) > 0;
      return std::make_pair(positive ? 0 : 1,
                            positive ? -tuning.intercepts[j] : tuning.intercepts[j]);
    };
    std::stable_sort(cols.begin(), cols.end(),
                     [&](Eigen::Index a, Eigen::Index b) { return key(a) < key(b); });
  }
  const Eigen::MatrixXd points = eval_points(rows, Eigen::all);
  const Eigen::MatrixXd encoders = tuning.scaled_encoders(cols, Eigen::all);
  const Eigen::VectorXd bias = tuning.bias(cols);
  ActivitySource A;
  A.rows = m;
  A.cols = n;
  A.fill = [&](std::size_t row0, std::size_t count, Eigen::MatrixXd& out) {
    out.noalias() =
        points.middleRows(static_cast<Eigen::Index>(row0), static_cast<Eigen::Index>(count)) *
        encoders.transpose();
    out.rowwise() += bias.transpose();
    tuning.rates(out.data(), out.data(), static_cast<std::size_t>(out.size()));
  };
  // n x mid, neurons in cols order
  const Eigen::MatrixXd X = solver.solve(A, targets(rows, Eigen::all), info);
  Eigen::MatrixXd decoders(X.cols(), static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i)
    decoders.col(cols[i]) = X.row(static_cast<Eigen::Index>(i)).transpose();
  return decoders;
}

Eigen::MatrixXd DecoderCache::solve(std::size_t ensemble, const Solver& solver,
                                    const TuningCurves& tuning, const Eigen::MatrixXd& eval_points,
                                    const Eigen::MatrixXd& targets, SolveInfo& info) {
  const std::string name = solver.describe();
  for (const Entry& e : entries_)
    if (e.ensemble == ensemble && e.solver == name && e.eval_points.rows() == eval_points.rows() &&
        e.eval_points.cols() == eval_points.cols() && e.targets.rows() == targets.rows() &&
        e.targets.cols() == targets.cols() && e.eval_points == eval_points &&
        e.targets == targets) {
      info = e.info;
      return e.decoders;
    }
  Eigen::MatrixXd decoders = solve_decoders(solver, tuning, eval_points, targets, info);
  entries_.push_back(Entry{ensemble, name, eval_points, targets, decoders, info});
  return decoders;
}

}  // namespace nefsim
