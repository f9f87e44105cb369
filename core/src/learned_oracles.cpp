#include "ilgap/learned_oracles.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/rng.hpp"

namespace ilgap {
namespace {

// A uniform action from `rng` (portable: no std::uniform_int_distribution).
int uniform_action(Rng& rng, int actions) {
  return std::min(actions - 1, static_cast<int>(uniform01(rng) * actions));
}

// Which (t, s) `data` visits, H x S.
Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> visited(const TabularMDP& mdp,
                                                            const Dataset& data) {
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> seen(mdp.horizon(), mdp.states());
  seen.setConstant(false);
  for (int i = 0; i < data.size(); ++i)
    for (int t = 0; t < data.horizon(); ++t) seen(t, data.state(i, t)) = true;
  return seen;
}

// `policy` where `data` visits (t, s) and options.fallback elsewhere; the
// random fallback draws an action for every (t, s) in order, visited or not,
// so the stream does not depend on the data.
Policy with_fallback(const TabularMDP& mdp, Policy policy, const Dataset& data,
                     EnsembleFallback fallback, Rng& rng) {
  if (fallback == EnsembleFallback::uniform) return policy;
  const auto seen = visited(mdp, data);
  for (int t = 0; t < mdp.horizon(); ++t)
    for (int s = 0; s < mdp.states(); ++s) {
      const int action = uniform_action(rng, mdp.actions());
      if (seen(t, s)) continue;
      policy.at(t).row(s).setZero();
      policy(t, s, action) = 1.0;
    }
  return policy;
}

Rng member_stream(const LearnedOracleOptions& options, int member) {
  const std::array<std::uint64_t, 1> word{static_cast<std::uint64_t>(member)};
  return Rng(mix_seed(options.seed, word));
}

// |D1| trajectories of d1 drawn with replacement.
Dataset bootstrap_resample(const Dataset& d1, Rng& rng) {
  std::vector<int> states, actions;
  const auto steps = static_cast<std::size_t>(d1.size()) * static_cast<std::size_t>(d1.horizon());
  states.reserve(steps);
  actions.reserve(steps);
  for (int j = 0; j < d1.size(); ++j) {
    const int i = std::min(d1.size() - 1, static_cast<int>(uniform01(rng) * d1.size()));
    for (int t = 0; t < d1.horizon(); ++t) {
      states.push_back(d1.state(i, t));
      actions.push_back(d1.action(i, t));
    }
  }
  return Dataset(d1.horizon(), std::move(states), std::move(actions));
}

}  // namespace

std::string_view learned_oracle_name(LearnedOracle oracle) {
  switch (oracle) {
    case LearnedOracle::exp:
      return "exp";
    case LearnedOracle::rnd:
      return "rnd";
    case LearnedOracle::var:
      return "var";
    case LearnedOracle::max:
      return "max";
  }
  return "?";
}

std::string_view ensemble_fallback_name(EnsembleFallback fallback) {
  return fallback == EnsembleFallback::uniform ? "uniform" : "random";
}

EnsembleFallback parse_ensemble_fallback(std::string_view name) {
  if (name == "uniform") return EnsembleFallback::uniform;
  if (name == "random") return EnsembleFallback::random;
  throw InputError(fmt::format("unknown ensemble fallback '{}' (uniform, random)", name));
}

std::vector<Policy> bc_ensemble(const TabularMDP& mdp, const Dataset& d1, const Policy& bc,
                                const LearnedOracleOptions& options) {
  if (options.ensemble < 2)
    throw InputError(
        fmt::format("ensemble: {} members; the oracles need at least 2", options.ensemble));
  std::vector<Policy> members{bc};
  for (int i = 1; i < options.ensemble; ++i) {
    Rng rng = member_stream(options, i);
    const Dataset resample = bootstrap_resample(d1, rng);
    members.push_back(with_fallback(mdp, behavioural_cloning(mdp, resample, BcFallback{}), resample,
                                    options.fallback, rng));
  }
  return members;
}

Eigen::MatrixXd learned_oracle_distances(LearnedOracle oracle, const TabularMDP& mdp,
                                         const Dataset& d1, const Policy& bc,
                                         const LearnedOracleOptions& options) {
  const int H = mdp.horizon(), S = mdp.states();
  Eigen::MatrixXd d(H, S);
  if (oracle == LearnedOracle::exp || oracle == LearnedOracle::rnd) {
    const Policy other = [&] {
      if (oracle == LearnedOracle::exp) return expert_policy(mdp);
      // The imitator has a stream of its own, after the ensemble's members.
      Rng rng = member_stream(options, options.ensemble);
      return with_fallback(mdp, bc, d1, options.fallback, rng);
    }();
    for (int t = 0; t < H; ++t)
      for (int s = 0; s < S; ++s) d(t, s) = (bc.at(t).row(s) - other.at(t).row(s)).norm();
    return d;
  }
  const auto members = bc_ensemble(mdp, d1, bc, options);
  const double k = static_cast<double>(members.size());
  for (int t = 0; t < H; ++t)
    for (int s = 0; s < S; ++s) {
      if (oracle == LearnedOracle::var) {
        Eigen::RowVectorXd mean = Eigen::RowVectorXd::Zero(mdp.actions());
        for (const auto& m : members) mean += m.at(t).row(s);
        mean /= k;
        double total = 0.0;
        for (const auto& m : members) total += (m.at(t).row(s) - mean).squaredNorm();
        d(t, s) = total / k;
      } else {
        double largest = 0.0;
        for (std::size_t i = 0; i < members.size(); ++i)
          for (std::size_t j = i + 1; j < members.size(); ++j)
            largest = std::max(largest, (members[i].at(t).row(s) - members[j].at(t).row(s)).norm());
        d(t, s) = largest;
      }
    }
  return d;
}

OracleParams calibrate_tabular_oracle(const Eigen::MatrixXd& distances, double beta_fraction) {
  if (!(beta_fraction > 0.0))
    throw InputError(fmt::format("beta_fraction: {} must be positive", beta_fraction));
  double smallest = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < distances.size(); ++i)
    if (distances.data()[i] > 0.0) smallest = std::min(smallest, distances.data()[i]);
  const double mu = std::isfinite(smallest) ? smallest / 2.0 : 0.5;
  return {mu, beta_fraction * mu};
}

Membership SoftOracle::per_step() const {
  Membership m(static_cast<int>(distances.rows()), static_cast<int>(distances.cols()));
  for (int t = 0; t < m.horizon(); ++t)
    for (int s = 0; s < m.states(); ++s) m.at(t, s) = membership(distances(t, s), params);
  return m;
}

Eigen::VectorXd soft_prefix_weights(const SoftOracle& oracle, const Dataset& data, int trajectory) {
  Eigen::VectorXd d(data.horizon());
  for (int t = 0; t < data.horizon(); ++t) d[t] = oracle.distances(t, data.state(trajectory, t));
  return soft_prefix_weights(d, oracle.params, oracle.rule);
}

Occupancy soft_replay_term_exact(const TabularMDP& mdp, const Policy& bc,
                                 const SoftOracle& oracle) {
  if (oracle.rule == PrefixRule::product) return replay_term_exact(mdp, bc, oracle.per_step());
  const int H = mdp.horizon(), S = mdp.states(), A = mdp.actions();
  // Per state, the BC mass by the prefix's distance sum, accumulated in time
  // order as soft_prefix_weights sums it (so the weights agree bit for bit).
  using Law = std::map<double, double>;
  constexpr std::size_t kMaxEntries = 20'000'000;
  std::vector<Law> carried(static_cast<std::size_t>(S));
  for (int s = 0; s < S; ++s)
    if (mdp.initial()(s) > 0.0)
      carried[static_cast<std::size_t>(s)][oracle.distances(0, s)] += mdp.initial()(s);
  Occupancy term(H, S, A);
  for (int t = 0; t < H; ++t) {
    std::vector<Law> next(t + 1 < H ? static_cast<std::size_t>(S) : 0);
    std::size_t entries = 0;
    for (int s = 0; s < S; ++s)
      for (const auto& [sum, mass] : carried[static_cast<std::size_t>(s)]) {
        const double p = membership(sum / static_cast<double>(t + 1), oracle.params);
        for (int a = 0; a < A; ++a) {
          const double m = mass * bc(t, s, a);
          if (m == 0.0) continue;
          term(t, s, a) += m * p;
          if (t + 1 == H) continue;
          for (const auto& [to, probability] : mdp.transitions(t).successors(s, a))
            next[static_cast<std::size_t>(to)][sum + oracle.distances(t + 1, to)] +=
                m * probability;
        }
      }
    for (const auto& law : next) entries += law.size();
    if (entries > kMaxEntries)
      throw InputError(fmt::format(
          "the running-average prefix weights are exact only while the prefix sums stay few: "
          "{} (state, sum) pairs at t = {} (use the product rule or a finite replay)",
          entries, t + 1));
    carried = std::move(next);
  }
  return term;
}

Occupancy soft_weighted_visits(const TabularMDP& mdp, const SoftOracle& oracle, const Dataset& data,
                               bool complement) {
  const Membership per_step = oracle.per_step();
  return weighted_visits(mdp.states(), mdp.actions(), data, [&](int i) {
    std::vector<double> w(static_cast<std::size_t>(data.horizon()));
    if (oracle.rule == PrefixRule::product) {
      w = prefix_weights(per_step, data, i);
    } else {
      const Eigen::VectorXd p = soft_prefix_weights(oracle, data, i);
      std::copy(p.begin(), p.end(), w.begin());
    }
    if (complement)
      for (auto& x : w) x = 1.0 - x;
    return w;
  });
}

}  // namespace ilgap
