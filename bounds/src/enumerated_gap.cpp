// Exact expected gaps by enumeration (enumerated_gap.hpp; docs/bounds.md).

#include "ilgap/enumerated_gap.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/occupancy.hpp"
#include "ilgap/tv_matching.hpp"

namespace ilgap {

std::vector<ExpertTrajectory> expert_trajectories(const TabularMDP& mdp, int limit) {
  std::vector<ExpertTrajectory> done;
  std::function<void(ExpertTrajectory)> extend = [&](ExpertTrajectory path) {
    const int t = static_cast<int>(path.states.size()) - 1, s = path.states.back();
    path.actions.push_back(mdp.expert_action(t, s));
    if (t + 1 == mdp.horizon()) {
      if (static_cast<int>(done.size()) == limit)
        throw InputError(fmt::format(
            "{}: more than {} expert trajectories of positive probability; exact enumeration "
            "is for small instances",
            mdp.name(), limit));
      done.push_back(std::move(path));
      return;
    }
    for (const auto& succ : mdp.transitions(t).successors(s, path.actions.back())) {
      ExpertTrajectory next = path;
      next.states.push_back(succ.state);
      next.probability *= succ.probability;
      if (next.probability > 0.0) extend(std::move(next));
    }
  };
  for (int s = 0; s < mdp.states(); ++s)
    if (mdp.initial()(s) > 0.0) extend({{s}, {}, mdp.initial()(s)});
  std::stable_sort(done.begin(), done.end(),
                   [](const auto& a, const auto& b) { return a.probability > b.probability; });
  return done;
}

namespace {

// A multiset of trajectories: a count per trajectory, and its probability.
struct Multiset {
  std::vector<int> counts;
  double probability = 0.0;
};

// Every multiset of n draws from `paths` with its multinomial probability,
// Π_j C(m_j, c_j) p_j^{c_j} (m_j the draws left for types j, j + 1, …). A
// subtree's total probability is known before it is entered — its
// coefficient times (Σ_{i ≥ j} p_i)^{m_j} — so subtrees below `prune` are
// skipped whole and their mass is added to `dropped`.
std::vector<Multiset> multisets(const std::vector<ExpertTrajectory>& paths, int n,
                                const EnumerationLimits& limits, const std::string& what,
                                double& dropped) {
  const std::size_t types = paths.size();
  std::vector<double> tail(types + 1, 0.0);
  for (std::size_t j = types; j-- > 0;) tail[j] = tail[j + 1] + paths[j].probability;
  std::vector<Multiset> out;
  std::vector<int> counts(types, 0);
  dropped = 0.0;
  std::function<void(std::size_t, int, double)> visit = [&](std::size_t j, int m,
                                                            double log_coefficient) {
    const double mass = std::exp(log_coefficient + (m > 0 ? m * std::log(tail[j]) : 0.0));
    if (mass < limits.prune) {
      dropped += mass;
      return;
    }
    if (m == 0 || j + 1 == types) {
      if (static_cast<long>(out.size()) == limits.configurations)
        throw InputError(fmt::format(
            "{}: more than {} multisets of {} of the {} expert trajectories; the enumeration's "
            "limit",
            what, limits.configurations, n, types));
      counts[j] = m;
      out.push_back({counts, mass});
      counts[j] = 0;
      return;
    }
    const double log_p = std::log(paths[j].probability);
    for (int c = m; c >= 0; --c) {
      counts[j] = c;
      visit(j + 1, m - c,
            log_coefficient + c * log_p + std::lgamma(m + 1.0) - std::lgamma(c + 1.0) -
                std::lgamma(m - c + 1.0));
    }
    counts[j] = 0;
  };
  visit(0, n, 0.0);
  return out;
}

// The trajectories of each part in turn, each repeated by its count.
Dataset dataset_of(const std::vector<ExpertTrajectory>& paths, int horizon,
                   const std::vector<const Multiset*>& parts) {
  std::vector<int> states, actions;
  for (const auto* part : parts)
    for (std::size_t j = 0; j < paths.size(); ++j)
      for (int c = 0; c < part->counts[j]; ++c) {
        states.insert(states.end(), paths[j].states.begin(), paths[j].states.end());
        actions.insert(actions.end(), paths[j].actions.begin(), paths[j].actions.end());
      }
  return Dataset(horizon, std::move(states), std::move(actions));
}

std::vector<double> flattened(const StepMatrices& tables) {
  std::vector<double> out;
  for (int t = 0; t < tables.horizon(); ++t)
    out.insert(out.end(), tables.at(t).data(), tables.at(t).data() + tables.at(t).size());
  return out;
}

// RE sees D1 only through its membership and its BC policy: D1 multisets with
// equal ones form one class, whose probability is theirs summed.
std::vector<Multiset> d1_classes(const TabularMDP& mdp, const std::vector<ExpertTrajectory>& paths,
                                 const std::vector<Multiset>& d1, const BcFallback& fallback) {
  std::map<std::vector<double>, std::size_t> index;
  std::vector<Multiset> classes;
  for (const auto& part : d1) {
    const Dataset data = dataset_of(paths, mdp.horizon(), {&part});
    std::vector<double> key = flattened(behavioural_cloning(mdp, data, fallback));
    const Membership m = tabular_membership(mdp, data);
    for (int t = 0; t < m.horizon(); ++t)
      for (int s = 0; s < m.states(); ++s) key.push_back(m.at(t, s));
    const auto [it, added] = index.emplace(std::move(key), classes.size());
    if (added)
      classes.push_back(part);
    else
      classes[it->second].probability += part.probability;
  }
  return classes;
}

}  // namespace

ExpectedGap enumerated_expected_gap(const TabularMDP& mdp, Algorithm estimator, int n,
                                    const EstimatorOptions& options,
                                    const EnumerationLimits& limits) {
  const std::string what = fmt::format("exact expected gap of {} on {} at N = {}, H = {}",
                                       to_string(estimator), mdp.name(), n, mdp.horizon());
  if (estimator != Algorithm::bc && estimator != Algorithm::mm && estimator != Algorithm::re)
    throw InputError(fmt::format("{}: enumerated only for bc, mm and re", what));
  if (options.target != ReplayTarget::paper)
    throw InputError(fmt::format("{}: enumerated only for the paper's replay target", what));
  if (n < (estimator == Algorithm::re ? 2 : 1))
    throw InputError(fmt::format("{}: n = {} is too small", what, n));
  if (estimator == Algorithm::re &&
      (options.replay_rollouts != 0 || options.second_term != SecondTerm::d2))
    throw InputError(fmt::format(
        "{}: enumeration needs RE's exact replay term (N_rep = inf) and the D2 second term", what));
  const auto paths = expert_trajectories(mdp, limits.trajectories);

  // The datasets up to order: (D1 class, D2 multiset) for RE, multisets of N otherwise.
  std::vector<Multiset> first, second{{std::vector<int>(paths.size(), 0), 1.0}};
  double dropped_first = 0.0, dropped_second = 0.0;
  if (estimator == Algorithm::re) {
    const int n1 = split_size(n, options.split);
    first =
        d1_classes(mdp, paths, multisets(paths, n1, limits, what, dropped_first), options.fallback);
    second = multisets(paths, n - n1, limits, what, dropped_second);
  } else {
    first = multisets(paths, n, limits, what, dropped_first);
  }
  const double configurations = static_cast<double>(first.size()) * second.size();
  if (configurations > static_cast<double>(limits.configurations))
    throw InputError(fmt::format(
        "{}: {:.3g} datasets up to order ({} expert trajectories) exceed the enumeration's "
        "limit of {}",
        what, configurations, paths.size(), limits.configurations));

  const ExpertReference expert = expert_reference(mdp);
  // The gap's range over the optimal set, per distinct LP (D1 class and target).
  std::map<std::pair<std::size_t, std::vector<double>>, std::pair<double, double>> solved;
  double lower = 0.0, upper = 0.0;
  bool unique = true;
  for (std::size_t i = 0; i < first.size(); ++i)
    for (const auto& part : second) {
      const double probability = first[i].probability * part.probability;
      const Dataset data = dataset_of(paths, mdp.horizon(), {&first[i], &part});
      std::pair<double, double> gap;
      if (estimator == Algorithm::bc) {
        const double value =
            expected_reward(mdp, occupancy(mdp, behavioural_cloning(mdp, data, options.fallback)));
        gap = {expert.value - value, expert.value - value};
      } else {
        Occupancy target;
        Policy fallback;
        if (estimator == Algorithm::mm) {
          target = empirical_occupancy(mdp, data);
          fallback = behavioural_cloning(mdp, data, options.fallback);
        } else {
          ReplayEstimate re = replay_estimate(mdp, data, options);
          target = std::move(re.target);
          fallback = std::move(re.bc);
        }
        auto key = std::pair{i, flattened(target)};
        const auto found = solved.find(key);
        if (found != solved.end()) {
          gap = found->second;
        } else {
          TvMatchingLp lp(mdp);
          const auto range = lp.optimal_value_range(target, fallback);
          gap = {expert.value - range.highest, expert.value - range.lowest};
          solved.emplace(std::move(key), gap);
        }
      }
      unique = unique && gap.second - gap.first <= kCertificateTolerance * mdp.horizon();
      lower += probability * gap.first;
      upper += probability * gap.second;
    }
  if (unique) lower = upper = 0.5 * (lower + upper);
  return {lower, upper, unique, dropped_first + dropped_second - dropped_first * dropped_second,
          fmt::format("a sum over {:.0f} datasets up to order ({} expert trajectories; {}), "
                      "{} LP solves",
                      configurations, paths.size(),
                      estimator == Algorithm::re ? "D1 by membership and BC, D2 by counts"
                                                 : "multisets of N",
                      solved.size())};
}

}  // namespace ilgap
