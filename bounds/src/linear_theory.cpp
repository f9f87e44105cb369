#include "ilgap/linear_theory.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>
#include <boost/math/special_functions/beta.hpp>

namespace ilgap {
namespace {

// Bisection for the smallest μ with sup_{η ∈ [eta_min, 1/μ]} F(η)/η ≤ μ, given
// that sup (the left side) is non-increasing in μ. `worst(upper)` is
// sup_{η ∈ [eta_min, upper]} F(η)/η.
template <class Worst>
double smallest_mu(double eta_min, Worst worst) {
  if (!(eta_min > 0.0)) throw std::invalid_argument("weak margin: eta_min must be positive");
  // μ = 1/eta_min leaves only η = eta_min, where F ≤ 1 = μ·η: always valid.
  double low = 0.0, high = 1.0 / eta_min;
  const auto valid = [&](double mu) { return worst(1.0 / mu) <= mu; };
  while (high - low > 1e-9 * high) {
    const double mid = 0.5 * (low + high);
    (mid > 0.0 && valid(mid) ? high : low) = mid;
  }
  return high;
}

}  // namespace

double sphere_margin_cdf(int dimension, double eta) {
  if (eta <= 0.0) return 0.0;
  if (dimension == 1) return eta > 1.0 ? 1.0 : 0.0;
  if (eta >= 1.0) return 1.0;
  return boost::math::ibeta(0.5, 0.5 * (dimension - 1), eta * eta);
}

double weak_margin_lemma_mu(int dimension, double c_max) {
  return 2.0 * c_max * std::sqrt(dimension);
}

double measured_weak_margin(const std::vector<double>& margins, const std::vector<double>& weights,
                            double eta_min) {
  if (margins.size() != weights.size())
    throw std::invalid_argument("measured_weak_margin: margins and weights differ in length");
  std::vector<std::size_t> order(margins.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return margins[a] < margins[b]; });
  std::vector<double> sorted, at_most;  // at_most[k] = Pr(margin ≤ sorted[k])
  double running = 0.0;
  for (const auto i : order) {
    running += weights[i];
    if (!sorted.empty() && sorted.back() == margins[i]) {
      at_most.back() = running;
    } else {
      sorted.push_back(margins[i]);
      at_most.push_back(running);
    }
  }
  // sup over η ∈ [eta_min, upper] of Pr(margin < η)/η: at η = eta_min, and just
  // above every atom m in [eta_min, upper) where it is Pr(margin ≤ m)/m.
  const auto worst = [&](double upper) {
    const auto first = std::lower_bound(sorted.begin(), sorted.end(), eta_min) - sorted.begin();
    double below = first > 0 ? at_most[static_cast<std::size_t>(first - 1)] : 0.0;
    double best = below / eta_min;
    for (auto k = static_cast<std::size_t>(first); k < sorted.size() && sorted[k] < upper; ++k)
      best = std::max(best, at_most[k] / sorted[k]);
    return best;
  };
  return smallest_mu(eta_min, worst);
}

double sphere_weak_margin(int dimension, double eta_min) {
  // F(η)/η for the population: sampled on a fine geometric grid (F is smooth).
  const auto worst = [&](double upper) {
    double best = sphere_margin_cdf(dimension, eta_min) / eta_min;
    const double top = std::min(upper, 1.0);
    for (int k = 1; k <= 2000 && top > eta_min; ++k) {
      const double eta = eta_min * std::pow(top / eta_min, k / 2000.0);
      best = std::max(best, sphere_margin_cdf(dimension, eta) / eta);
    }
    return best;
  };
  return smallest_mu(eta_min, worst);
}

double linear_cover_bound(int dimension, double xi) {
  return std::pow(2.0 * std::sqrt(dimension) / xi + 1.0, dimension);
}

std::vector<Eigen::VectorXd> linear_cover(int dimension, double xi) {
  if (dimension < 1 || !(xi > 0.0))
    throw std::invalid_argument(fmt::format("linear_cover: dimension {} and xi {}", dimension, xi));
  const double spacing = 2.0 * xi / std::sqrt(dimension);
  const int reach = static_cast<int>(std::floor((1.0 + xi) / spacing));
  if (std::pow(2.0 * reach + 1.0, dimension) > 1e6)
    throw std::invalid_argument(
        fmt::format("linear_cover: {}^{} lattice points are too many", 2 * reach + 1, dimension));
  std::vector<Eigen::VectorXd> net;
  std::vector<int> index(static_cast<std::size_t>(dimension), -reach);
  while (true) {
    Eigen::VectorXd point(dimension);
    for (int j = 0; j < dimension; ++j) point(j) = spacing * index[static_cast<std::size_t>(j)];
    if (const double norm = point.norm(); norm <= 1.0 + xi)
      net.push_back(norm > 1.0 ? Eigen::VectorXd(point / norm) : point);
    int j = 0;
    while (j < dimension && ++index[static_cast<std::size_t>(j)] > reach)
      index[static_cast<std::size_t>(j++)] = -reach;
    if (j == dimension) break;
  }
  return net;
}

}  // namespace ilgap
