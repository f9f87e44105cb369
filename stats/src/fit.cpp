// Exponent fitting (fit.hpp): ordinary least squares of log(cell mean) on
// [1, log N, log H, log d], leaving out log H when every cell has the same H
// and log d unless the cells carry two distinct d, with a percentile bootstrap
// that resamples trials within each cell.
#include "ilgap/fit.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "ilgap/rng.hpp"

namespace ilgap {
namespace {

struct LogPoint {
  double log_n, log_h, log_d, log_mean;
};

struct Coefficients {
  double log_constant = 0, alpha = 0, beta = 0, gamma = 0;
};

// Least squares by column-pivoting QR; empty if the design is rank deficient
// (fewer than two distinct N, or the regressors collinear over the points).
std::optional<Coefficients> least_squares(const std::vector<LogPoint>& points, bool with_beta,
                                          bool with_gamma) {
  const auto rows = static_cast<Eigen::Index>(points.size());
  const Eigen::Index cols = 2 + (with_beta ? 1 : 0) + (with_gamma ? 1 : 0);
  if (rows < cols) return std::nullopt;
  Eigen::MatrixXd design(rows, cols);
  Eigen::VectorXd response(rows);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const auto& p = points[static_cast<std::size_t>(i)];
    Eigen::Index c = 0;
    design(i, c++) = 1.0;
    design(i, c++) = p.log_n;
    if (with_beta) design(i, c++) = p.log_h;
    if (with_gamma) design(i, c++) = p.log_d;
    response(i) = p.log_mean;
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(design);
  if (qr.rank() < cols) return std::nullopt;
  const Eigen::VectorXd x = qr.solve(response);
  return Coefficients{x(0), x(1), with_beta ? x(2) : 0.0, with_gamma ? x(cols - 1) : 0.0};
}

Interval percentile_interval(const std::vector<double>& values, double level) {
  return {sample_quantile(values, (1.0 - level) / 2.0), sample_quantile(values, (1.0 + level) / 2.0)};
}

}  // namespace

FitOutcome fit_exponents(const std::vector<CellSamples>& cells, int bootstrap_replicates,
                         std::uint64_t seed, double level) {
  if (!(level > 0.0 && level < 1.0))
    throw std::invalid_argument(fmt::format("fit_exponents: level {} is not in (0, 1)", level));
  if (bootstrap_replicates < 0)
    throw std::invalid_argument(
        fmt::format("fit_exponents: {} bootstrap replicates", bootstrap_replicates));

  // Cells that can be logged: non-empty, finite positive mean, positive N and H.
  std::vector<const CellSamples*> used;
  std::vector<LogPoint> points;
  for (const auto& cell : cells) {
    if (cell.values.empty() || !(cell.n > 0.0) || !(cell.horizon > 0.0)) continue;
    const double mean = sample_mean(cell.values);
    if (!(mean > 0.0) || !std::isfinite(mean)) continue;
    used.push_back(&cell);
    points.push_back({std::log(cell.n), std::log(cell.horizon),
                      cell.dimension > 0.0 ? std::log(cell.dimension) : 0.0, std::log(mean)});
  }
  std::set<double> distinct_n, distinct_h, distinct_d;
  for (const auto* cell : used) {
    distinct_n.insert(cell->n);
    distinct_h.insert(cell->horizon);
    if (cell->dimension > 0.0) distinct_d.insert(cell->dimension);
  }
  if (distinct_n.size() < 2)
    return {
        std::nullopt,
        fmt::format(
            "fit_exponents: {} of {} cells have a positive mean, with {} distinct N; at least two "
            "distinct N are needed",
            used.size(), cells.size(), distinct_n.size())};
  const bool with_beta = distinct_h.size() >= 2;
  const bool with_gamma = distinct_d.size() >= 2;
  const auto point = least_squares(points, with_beta, with_gamma);
  if (!point)
    return {std::nullopt,
            fmt::format("fit_exponents: log N, log H{} are collinear over the {} usable cells",
                        with_gamma ? " and log d" : "", used.size())};

  ExponentFit fit;
  fit.alpha = point->alpha;
  fit.constant = std::exp(point->log_constant);
  if (with_beta) fit.beta = point->beta;
  if (with_gamma) fit.gamma = point->gamma;
  fit.cells_used = static_cast<int>(used.size());

  // Bootstrap. Every replicate resamples every used cell in order, drawing index
  // min(k−1, ⌊u·k⌋) for each of its k trials. A cell whose resampled mean is not
  // positive is left out of that replicate only; a replicate whose remaining
  // cells cannot identify the exponents is dropped (bootstrap_replicates counts
  // the replicates kept). With no replicate kept, the intervals collapse to the
  // point estimates.
  Rng rng(seed);
  std::vector<double> alphas, betas, gammas;
  std::vector<LogPoint> resampled;
  for (int b = 0; b < bootstrap_replicates; ++b) {
    resampled.clear();
    for (std::size_t c = 0; c < used.size(); ++c) {
      const auto& values = used[c]->values;
      const int k = static_cast<int>(values.size());
      double sum = 0.0;
      for (int i = 0; i < k; ++i) {
        const int index = std::min(k - 1, static_cast<int>(uniform01(rng) * k));
        sum += values[static_cast<std::size_t>(index)];
      }
      const double mean = sum / k;
      if (mean > 0.0)
        resampled.push_back({points[c].log_n, points[c].log_h, points[c].log_d, std::log(mean)});
    }
    if (const auto replicate = least_squares(resampled, with_beta, with_gamma)) {
      alphas.push_back(replicate->alpha);
      betas.push_back(replicate->beta);
      gammas.push_back(replicate->gamma);
    }
  }
  fit.bootstrap_replicates = static_cast<int>(alphas.size());
  if (alphas.empty()) {
    fit.alpha_ci = {fit.alpha, fit.alpha};
    if (with_beta) fit.beta_ci = Interval{*fit.beta, *fit.beta};
    if (with_gamma) fit.gamma_ci = Interval{*fit.gamma, *fit.gamma};
  } else {
    fit.alpha_ci = percentile_interval(std::move(alphas), level);
    if (with_beta) fit.beta_ci = percentile_interval(std::move(betas), level);
    if (with_gamma) fit.gamma_ci = percentile_interval(std::move(gammas), level);
  }
  return {fit, {}};
}

}  // namespace ilgap
