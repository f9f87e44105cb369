// Exact expected gaps (bounds/ilgap/expected_gap.hpp, enumerated_gap.hpp,
// docs/bounds.md): each reduction and the enumeration over datasets up to
// order against ilgap's own estimators, by enumerating every ordered dataset of
// a tiny instance with its probability, by 20,000 sampled datasets, and by
// datasets that share the claimed sufficient counts.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../support/run.hpp"
#include "ilgap/enumerated_gap.hpp"
#include "ilgap/estimators.hpp"
#include "ilgap/expected_gap.hpp"
#include "ilgap/instances.hpp"
#include "ilgap/occupancy.hpp"
#include "ilgap/rng.hpp"

namespace {

using ilgap::Algorithm;

struct Case {
  std::string instance;
  Algorithm estimator;
  int n, horizon, states = 0, actions = 0;
};

ilgap::TabularMDP build(const Case& c) {
  ilgap::InstanceParameters p;
  p.n = c.n;
  p.horizon = c.horizon;
  p.states = c.states;
  p.actions = c.actions;
  p.seed = 7;
  return ilgap::build_mdp(ilgap::make_instance(c.instance, p));
}

ilgap::ExpectedGap exact(const Case& c, const ilgap::TabularMDP& mdp) {
  ilgap::ExpectedGapQuery q{c.instance,   c.estimator,   c.n, c.horizon,
                            mdp.states(), mdp.actions(), {}};
  const auto e = ilgap::expected_gap(q);
  REQUIRE(e.has_value());
  return *e;
}

ilgap::Dataset dataset_of(const std::vector<const ilgap::ExpertTrajectory*>& chosen, int horizon) {
  std::vector<int> states, actions;
  for (const auto* path : chosen) {
    states.insert(states.end(), path->states.begin(), path->states.end());
    actions.insert(actions.end(), path->actions.begin(), path->actions.end());
  }
  return ilgap::Dataset(horizon, std::move(states), std::move(actions));
}

// Calls visit(data, probability) for every ordered dataset of n trajectories.
void for_each_dataset(const ilgap::TabularMDP& mdp, int n,
                      const std::function<void(const ilgap::Dataset&, double)>& visit) {
  const auto paths = ilgap::expert_trajectories(mdp, 4096);
  std::vector<std::size_t> index(static_cast<std::size_t>(n), 0);
  while (true) {
    std::vector<const ilgap::ExpertTrajectory*> chosen;
    double probability = 1.0;
    for (const auto i : index) {
      chosen.push_back(&paths[i]);
      probability *= paths[i].probability;
    }
    visit(dataset_of(chosen, mdp.horizon()), probability);
    std::size_t k = 0;
    while (k < index.size() && ++index[k] == paths.size()) index[k++] = 0;
    if (k == index.size()) return;
  }
}

// TV(ρ_t, p̂_t) of the data's state distribution at step t against the expert's.
double last_step_tv(const ilgap::TabularMDP& mdp, const ilgap::Occupancy& expert,
                    const ilgap::Dataset& data) {
  const int t = mdp.horizon() - 1;
  Eigen::VectorXd empirical = Eigen::VectorXd::Zero(mdp.states());
  for (int i = 0; i < data.size(); ++i) empirical(data.state(i, t)) += 1.0 / data.size();
  return 0.5 * (empirical - expert.state_marginal(t)).cwiseAbs().sum();
}

struct Moments {
  double sum = 0, squares = 0;
  int count = 0;
  void add(double v) {
    sum += v;
    squares += v * v;
    ++count;
  }
  double mean() const { return sum / count; }
  double standard_error() const {
    return std::sqrt(std::max(0.0, squares / count - mean() * mean()) / (count - 1));
  }
};

}  // namespace

TEST_CASE("Exact expected gaps equal the expectation over every dataset of a tiny instance",
          "[bounds][expected-gap]") {
  const std::vector<Case> cases = {
      {"mm-lower-bound", Algorithm::mm, 5, 4},       {"mm-lower-bound", Algorithm::mm, 6, 4},
      {"mm-lower-bound", Algorithm::bc, 4, 4},       {"bc-lower-bound", Algorithm::bc, 3, 3, 3, 2},
      {"bc-lower-bound", Algorithm::bc, 2, 4, 3, 3}, {"bc-lower-bound", Algorithm::bc, 2, 3, 4, 2},
      {"re-lower-bound", Algorithm::bc, 4, 4},       {"re-lower-bound", Algorithm::bc, 3, 3, 5},
  };
  for (const auto& c : cases) {
    const auto mdp = build(c);
    const auto expert = ilgap::expert_reference(mdp);
    ilgap::TvMatchingLp lp(mdp);
    double total = 0.0, expected = 0.0;
    for_each_dataset(mdp, c.n, [&](const ilgap::Dataset& data, double probability) {
      total += probability;
      expected += probability * ilgap::estimate(c.estimator, mdp, expert, data, {}, lp).gap;
    });
    const auto e = exact(c, mdp);
    INFO(c.instance << " " << ilgap::to_string(c.estimator) << " N = " << c.n
                    << " H = " << c.horizon << " S = " << mdp.states() << " A = " << mdp.actions());
    REQUIRE(total == Approx(1.0).margin(1e-12));
    CHECK(e.unique);
    CHECK(expected > 0.0);
    CHECK(e.lower == Approx(expected).epsilon(1e-10).margin(1e-14));
  }
}

TEST_CASE("The enumeration over datasets up to order equals every ordered dataset's mean",
          "[bounds][expected-gap][enumeration]") {
  // The pairs without a closed form, on instances small enough to list every
  // ordered dataset (at most 6^5 = 7776 of them): ilgap's gap (CLP's vertex)
  // must lie in the enumeration's range over the optimal set.
  const std::vector<Case> cases = {
      {"re-lower-bound", Algorithm::re, 4, 3},       {"re-lower-bound", Algorithm::re, 5, 3},
      {"re-lower-bound", Algorithm::mm, 4, 3},       {"re-lower-bound", Algorithm::re, 3, 4},
      {"bc-lower-bound", Algorithm::re, 3, 3, 3, 2}, {"mm-lower-bound", Algorithm::re, 4, 4},
  };
  for (const auto& c : cases) {
    const auto mdp = build(c);
    const auto expert = ilgap::expert_reference(mdp);
    ilgap::TvMatchingLp lp(mdp);
    double expected = 0.0;
    for_each_dataset(mdp, c.n, [&](const ilgap::Dataset& data, double probability) {
      expected += probability * ilgap::estimate(c.estimator, mdp, expert, data, {}, lp).gap;
    });
    const auto e = ilgap::enumerated_expected_gap(mdp, c.estimator, c.n, {});
    INFO(c.instance << " " << ilgap::to_string(c.estimator) << " N = " << c.n
                    << " H = " << c.horizon << ": brute force " << expected << ", enumeration ["
                    << e.lower << ", " << e.upper << "], dropped " << e.dropped_mass);
    CHECK(e.dropped_mass < 1e-12);
    CHECK(e.upper > 0.0);
    CHECK(expected >= e.lower - 1e-10);
    CHECK(expected <= e.upper + 1e-10);
  }
}

TEST_CASE("The enumeration over datasets up to order reproduces the closed forms",
          "[bounds][expected-gap][enumeration]") {
  for (const Case& c :
       {Case{"re-lower-bound", Algorithm::bc, 6, 5}, Case{"mm-lower-bound", Algorithm::mm, 9, 4},
        Case{"mm-lower-bound", Algorithm::bc, 4, 5},
        Case{"bc-lower-bound", Algorithm::bc, 4, 3, 3, 2},
        Case{"bc-lower-bound", Algorithm::mm, 3, 3, 3, 2}}) {
    const auto mdp = build(c);
    const auto closed = exact(c, mdp);
    const auto e = ilgap::enumerated_expected_gap(mdp, c.estimator, c.n, {});
    INFO(c.instance << " " << ilgap::to_string(c.estimator) << " N = " << c.n
                    << " H = " << c.horizon);
    CHECK(e.unique == closed.unique);
    CHECK(e.lower == Approx(closed.lower).epsilon(1e-9).margin(1e-12));
    CHECK(e.upper == Approx(closed.upper).epsilon(1e-9).margin(1e-12));
  }
}

TEST_CASE("The enumeration refuses instances and sizes it cannot list, naming the count",
          "[bounds][expected-gap][enumeration]") {
  const Case big{"re-lower-bound", Algorithm::re, 200, 16};
  CHECK_THROWS_WITH(ilgap::enumerated_expected_gap(build(big), Algorithm::re, 200, {}),
                    Catch::Matchers::Contains("the enumeration's limit"));
  ilgap::EstimatorOptions sampled;
  sampled.replay_rollouts = 10;
  CHECK_THROWS_WITH(ilgap::enumerated_expected_gap(build({"re-lower-bound", Algorithm::re, 4, 3}),
                                                   Algorithm::re, 4, sampled),
                    Catch::Matchers::Contains("N_rep = inf"));
}

TEST_CASE("MM's gap on bc-lower-bound lies in the exact range over its optimal face",
          "[bounds][expected-gap]") {
  // Every dataset's gap is in [0, TV(ρ, p̂_{H−1})], and the range's upper end is
  // the exact expectation of that TV.
  for (const Case& c : {Case{"bc-lower-bound", Algorithm::mm, 3, 3, 3, 2},
                        Case{"bc-lower-bound", Algorithm::mm, 2, 3, 4, 2}}) {
    const auto mdp = build(c);
    const auto expert = ilgap::expert_reference(mdp);
    ilgap::TvMatchingLp lp(mdp);
    double expected_gap = 0.0, expected_tv = 0.0;
    bool inside = true;
    for_each_dataset(mdp, c.n, [&](const ilgap::Dataset& data, double probability) {
      const double gap = ilgap::estimate(c.estimator, mdp, expert, data, {}, lp).gap;
      const double tv = last_step_tv(mdp, expert.occupancy, data);
      inside = inside && gap >= -1e-12 && gap <= tv + 1e-12;
      expected_gap += probability * gap;
      expected_tv += probability * tv;
    });
    const auto e = exact(c, mdp);
    INFO("S = " << mdp.states() << ", E[gap] = " << expected_gap);
    CHECK(inside);
    CHECK_FALSE(e.unique);
    CHECK(e.lower == 0.0);
    CHECK(e.upper == Approx(expected_tv).epsilon(1e-10));
    CHECK(expected_gap <= e.upper + 1e-12);
  }
}

namespace {

// 20,000 sampled datasets per case; a false failure has probability < 1e-4 per check.
void check_against_sampling(const std::vector<Case>& cases) {
  const int datasets = 20000;
  for (const auto& c : cases) {
    const auto mdp = build(c);
    const auto expert = ilgap::expert_reference(mdp);
    const auto e = exact(c, mdp);
    ilgap::TvMatchingLp lp(mdp);
    ilgap::Rng rng(ilgap::trial_seed(20261217, c.instance, c.n, c.horizon, 0));
    Moments gap, tv;
    for (int k = 0; k < datasets; ++k) {
      const auto data = ilgap::sample_dataset(mdp, c.n, rng);
      gap.add(ilgap::estimate(c.estimator, mdp, expert, data, {}, lp).gap);
      tv.add(last_step_tv(mdp, expert.occupancy, data));
    }
    INFO(c.instance << " " << ilgap::to_string(c.estimator) << " N = " << c.n
                    << " H = " << c.horizon << ": mean " << gap.mean() << " ± "
                    << gap.standard_error() << ", exact [" << e.lower << ", " << e.upper << "]");
    CHECK(gap.standard_error() > 0.0);
    CHECK(gap.mean() >= e.lower - 4.0 * gap.standard_error());
    CHECK(gap.mean() <= e.upper + 4.0 * gap.standard_error());
    if (e.unique) CHECK(std::abs(gap.mean() - e.lower) < 4.0 * gap.standard_error());
    // MM on bc-lower-bound: the range's upper end is E[TV(ρ, p̂_{H−1})].
    if (!e.unique) CHECK(std::abs(tv.mean() - e.upper) < 4.0 * tv.standard_error());
  }
}

}  // namespace

TEST_CASE("Exact expected gaps of BC match 20,000 sampled datasets within 4 standard errors",
          "[bounds][expected-gap]") {
  check_against_sampling({{"mm-lower-bound", Algorithm::bc, 4, 4},
                          {"mm-lower-bound", Algorithm::bc, 9, 8},
                          {"bc-lower-bound", Algorithm::bc, 50, 10},
                          {"bc-lower-bound", Algorithm::bc, 100, 6},
                          {"re-lower-bound", Algorithm::bc, 50, 12},
                          {"re-lower-bound", Algorithm::bc, 100, 8}});
}

// 80,000 LP solves: the cells are small (H ≤ 8) so that this takes a few seconds.
TEST_CASE("Exact expected gaps of MM match 20,000 sampled datasets within 4 standard errors",
          "[bounds][expected-gap][slow]") {
  check_against_sampling({{"mm-lower-bound", Algorithm::mm, 100, 4},
                          {"mm-lower-bound", Algorithm::mm, 400, 8},
                          {"bc-lower-bound", Algorithm::mm, 50, 4},
                          {"bc-lower-bound", Algorithm::mm, 200, 3}});
}

// 40,000 RE solves on LPs of 24 and 32 cells: a few seconds.
TEST_CASE(
    "The enumerated expected gap of RE matches 20,000 sampled datasets within 4 standard "
    "errors",
    "[bounds][expected-gap][enumeration][slow]") {
  for (const Case& c :
       {Case{"re-lower-bound", Algorithm::re, 6, 3}, Case{"re-lower-bound", Algorithm::re, 6, 4}}) {
    const auto mdp = build(c);
    const auto expert = ilgap::expert_reference(mdp);
    const auto e = ilgap::enumerated_expected_gap(mdp, c.estimator, c.n, {});
    ilgap::TvMatchingLp lp(mdp);
    ilgap::Rng rng(ilgap::trial_seed(20261217, c.instance, c.n, c.horizon, 1));
    Moments gap;
    for (int k = 0; k < 20000; ++k)
      gap.add(
          ilgap::estimate(c.estimator, mdp, expert, ilgap::sample_dataset(mdp, c.n, rng), {}, lp)
              .gap);
    INFO("H = " << c.horizon << ": mean " << gap.mean() << " ± " << gap.standard_error()
                << ", exact [" << e.lower << ", " << e.upper << "]");
    CHECK(gap.standard_error() > 0.0);
    CHECK(gap.mean() >= e.lower - 4.0 * gap.standard_error());
    CHECK(gap.mean() <= e.upper + 4.0 * gap.standard_error());
  }
}

namespace {

// A dataset rebuilt from `data` by `rewrite(trajectory, states, actions)`,
// which may change one trajectory's states and actions in place.
ilgap::Dataset rewritten(
    const ilgap::Dataset& data,
    const std::function<void(int, std::vector<int>&, std::vector<int>&)>& rewrite) {
  std::vector<int> states, actions;
  for (int i = 0; i < data.size(); ++i) {
    std::vector<int> s, a;
    for (int t = 0; t < data.horizon(); ++t) {
      s.push_back(data.state(i, t));
      a.push_back(data.action(i, t));
    }
    rewrite(i, s, a);
    states.insert(states.end(), s.begin(), s.end());
    actions.insert(actions.end(), a.begin(), a.end());
  }
  return ilgap::Dataset(data.horizon(), std::move(states), std::move(actions));
}

}  // namespace

TEST_CASE("Datasets with equal sufficient counts give the estimator the same gap",
          "[bounds][expected-gap]") {
  ilgap::Rng rng(20261217);
  auto uniform_below = [&](int count) {
    return std::min(count - 1, static_cast<int>(ilgap::uniform01(rng) * count));
  };
  auto check_same_gap = [](const Case& c, const ilgap::TabularMDP& mdp, const ilgap::Dataset& a,
                           const ilgap::Dataset& b) {
    const auto expert = ilgap::expert_reference(mdp);
    ilgap::TvMatchingLp lp(mdp);
    ilgap::check_dataset_fits(mdp, b);
    const double first = ilgap::estimate(c.estimator, mdp, expert, a, {}, lp).gap;
    const double second = ilgap::estimate(c.estimator, mdp, expert, b, {}, lp).gap;
    CHECK(second == Approx(first).margin(1e-12));
    return first != 0.0 && !(a == b);
  };
  int informative = 0;
  for (int round = 0; round < 40; ++round) {
    {  // MM on mm-lower-bound: only Y = #{s_1 = 0}; s_0 is re-drawn, the order reversed.
      const Case c{"mm-lower-bound", Algorithm::mm, 16, 6};
      const auto mdp = build(c);
      const auto data = ilgap::sample_dataset(mdp, c.n, rng);
      const auto other = rewritten(data, [&](int i, std::vector<int>& s, std::vector<int>&) {
        s[0] = uniform_below(2);
        const int later = data.state(c.n - 1 - i, 1);
        std::fill(s.begin() + 1, s.end(), later);
      });
      informative += check_same_gap(c, mdp, data, other);
    }
    {  // BC on bc-lower-bound: the per-step counts; each step's column is shuffled.
      const Case c{"bc-lower-bound", Algorithm::bc, 12, 5, 5, 3};
      const auto mdp = build(c);
      const auto data = ilgap::sample_dataset(mdp, c.n, rng);
      std::vector<std::vector<int>> order(static_cast<std::size_t>(c.horizon));
      for (auto& o : order) {
        for (int i = 0; i < c.n; ++i) o.push_back(i);
        for (int i = c.n - 1; i > 0; --i) std::swap(o[i], o[uniform_below(i + 1)]);
      }
      const auto other = rewritten(data, [&](int i, std::vector<int>& s, std::vector<int>& a) {
        for (int t = 0; t < c.horizon; ++t) {
          const int source = order[t][i];  // step t of trajectory i comes from trajectory `source`
          s[t] = data.state(source, t);
          a[t] = data.action(source, t);
        }
      });
      informative += check_same_gap(c, mdp, data, other);
    }
    {  // BC on re-lower-bound: which (r, t) are seen; every leaver's sink is swapped.
      const Case c{"re-lower-bound", Algorithm::bc, 8, 8};
      const auto mdp = build(c);
      const auto data = ilgap::sample_dataset(mdp, c.n, rng);
      const auto other = rewritten(data, [&](int, std::vector<int>& s, std::vector<int>&) {
        for (auto& state : s)
          if (state == 2 || state == 3) state = 5 - state;
      });
      informative += check_same_gap(c, mdp, data, other);
    }
  }
  {  // RE on re-lower-bound: D1 as a set, D2 as counts; each half's order is reversed.
    const Case c{"re-lower-bound", Algorithm::re, 8, 6};
    const auto mdp = build(c);
    const auto data = ilgap::sample_dataset(mdp, c.n, rng);
    const int n1 = ilgap::split_size(c.n, 0.5);
    const auto other = rewritten(data, [&](int i, std::vector<int>& s, std::vector<int>& a) {
      const int source = i < n1 ? n1 - 1 - i : c.n - 1 - (i - n1);
      for (int t = 0; t < c.horizon; ++t) {
        s[t] = data.state(source, t);
        a[t] = data.action(source, t);
      }
    });
    auto range = [&](const ilgap::Dataset& d) {
      auto re = ilgap::replay_estimate(mdp, d, {});
      return ilgap::TvMatchingLp(mdp).optimal_value_range(re.target, re.bc);
    };
    const auto first = range(data), second = range(other);
    CHECK(second.lowest == Approx(first.lowest).margin(1e-12));
    CHECK(second.highest == Approx(first.highest).margin(1e-12));
    informative += first.highest < ilgap::expert_reference(mdp).value - 1e-9 && !(data == other);
  }
  // The rewrites are not vacuous: some of them change a dataset with a positive gap.
  CHECK(informative >= 10);
}

TEST_CASE(
    "ilgap bounds expected-gap prints the exact value at N = 10^6, enumerates small instances "
    "and refuses large ones",
    "[bounds][expected-gap][cli]") {
  // E[min(1/√N, (1 − 2Y/N)^+)] by a direct sum of lgamma pmfs over every Y < N/2.
  const int n = 1000000, horizon = 1000;
  double sum = 0.0;
  for (int y = 0; 2 * y < n; ++y) {
    const double log_pmf =
        std::lgamma(n + 1.0) - std::lgamma(y + 1.0) - std::lgamma(n - y + 1.0) - n * std::log(2.0);
    sum += std::min(1.0 / std::sqrt(n), 1.0 - 2.0 * y / n) * std::exp(log_pmf);
  }
  const auto run = ilgap::test::run_ilgap(
      "bounds expected-gap --instance mm-lower-bound --estimator mm "
      "--n 1000000 -H 1000 --json");
  REQUIRE(run.exit_code == 0);
  const auto out = nlohmann::json::parse(run.out);
  CHECK(out["unique"].get<bool>());
  CHECK(out["lower"].get<double>() == Approx(0.5 * (horizon - 1) * sum).epsilon(1e-9));
  // The limit ½ E[min(1, Z^+)] = 0.157813 (docs/bounds.md), to 4 digits.
  CHECK(out["lower"].get<double>() * std::sqrt(n) / horizon == Approx(0.15766).margin(5e-5));

  const auto none =
      ilgap::test::run_ilgap("bounds expected-gap -i re-lower-bound -e re --n 200 -H 16");
  CHECK(none.exit_code == 2);
  CHECK_THAT(none.err, Catch::Matchers::Contains("the enumeration's limit"));
  const auto small =
      ilgap::test::run_ilgap("bounds expected-gap -i re-lower-bound -e re --n 4 -H 3 --json");
  REQUIRE(small.exit_code == 0);
  CHECK(nlohmann::json::parse(small.out)["method"] == "enumeration");
  const auto bad =
      ilgap::test::run_ilgap("bounds expected-gap -i mm-lower-bound -e mm --n 100 -H 3");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Catch::Matchers::Contains("horizon"));
}

namespace {

// bc-lower-bound with the good action of every (t, s) set to good[t][s]: the
// seeded instance with actions 0 and 1 swapped wherever they differ (A = 2).
ilgap::InstanceSpec with_good_actions(ilgap::InstanceSpec spec,
                                      const std::vector<std::vector<int>>& good) {
  for (int t = 0; t < spec.horizon; ++t)
    for (int s = 0; s + 1 < spec.states; ++s) {
      int& expert = spec.expert[static_cast<std::size_t>(t)][static_cast<std::size_t>(s)];
      const int wanted = good[static_cast<std::size_t>(t)][static_cast<std::size_t>(s)];
      if (expert == wanted) continue;
      auto swap = [&](int& a) { a = a == expert ? wanted : a == wanted ? expert : a; };
      if (t + 1 < spec.horizon)
        for (auto& entry : spec.transitions[static_cast<std::size_t>(t)])
          if (entry.state == s) swap(entry.action);
      for (auto& entry : spec.rewards[static_cast<std::size_t>(t)])
        if (entry.state == s) swap(entry.action);
      expert = wanted;
    }
  return spec;
}

}  // namespace

TEST_CASE("BC's exact expected gap on bc-lower-bound is the Bayes risk of every offline learner",
          "[bounds][expected-gap][bayes]") {
  // Theorem bclb's prior: the good action of each (t, s) uniform and
  // independent. The Bayes-optimal learner, found by brute force over every
  // deterministic policy for every dataset, must have exactly BC's closed-form
  // expected gap; a learner that ignores the data must do worse.
  for (const Case& c : {Case{"bc-lower-bound", Algorithm::bc, 2, 2, 3, 2},
                        Case{"bc-lower-bound", Algorithm::bc, 1, 3, 3, 2},
                        Case{"bc-lower-bound", Algorithm::bc, 2, 2, 4, 2}}) {
    const auto base = ilgap::make_instance(c.instance, {c.n, c.horizon, c.states, c.actions, 7});
    const int H = c.horizon, S = c.states, A = c.actions, good_cells = H * (S - 1);
    const int assignments = 1 << good_cells, policies = 1 << (H * S);
    auto table = [&](int bits, int columns) {
      std::vector<std::vector<int>> out(static_cast<std::size_t>(H));
      for (int t = 0; t < H; ++t)
        for (int s = 0; s < columns; ++s) out[t].push_back((bits >> (t * columns + s)) & 1);
      return out;
    };
    // Per dataset (its steps as a key), the joint weight of each assignment.
    std::map<std::vector<int>, std::vector<double>> joint;
    std::vector<std::vector<double>> gaps(static_cast<std::size_t>(assignments));
    double uniform_learner = 0.0;
    for (int g = 0; g < assignments; ++g) {
      auto good = table(g, S - 1);
      for (auto& row : good) row.push_back(0);  // the bad state
      const auto mdp = ilgap::build_mdp(with_good_actions(base, good));
      const double expert_value = ilgap::expert_reference(mdp).value;
      for (int p = 0; p < policies; ++p)
        gaps[g].push_back(expert_value -
                          ilgap::value(mdp, ilgap::Policy::deterministic(H, S, A, table(p, S))));
      uniform_learner +=
          (expert_value - ilgap::value(mdp, ilgap::Policy::uniform(H, S, A))) / assignments;
      for_each_dataset(mdp, c.n, [&](const ilgap::Dataset& data, double probability) {
        std::vector<int> key;
        for (int i = 0; i < data.size(); ++i)
          for (int t = 0; t < H; ++t) {
            key.push_back(data.state(i, t));
            key.push_back(data.action(i, t));
          }
        auto& weights = joint[key];
        weights.resize(static_cast<std::size_t>(assignments), 0.0);
        weights[g] += probability / assignments;
      });
    }
    double bayes_risk = 0.0;
    for (const auto& [key, weights] : joint) {
      double best = std::numeric_limits<double>::infinity();
      for (int p = 0; p < policies; ++p) {
        double risk = 0.0;
        for (int g = 0; g < assignments; ++g) risk += weights[g] * gaps[g][p];
        best = std::min(best, risk);
      }
      bayes_risk += best;
    }
    const auto e = exact(c, ilgap::build_mdp(base));
    INFO("N = " << c.n << " H = " << H << " S = " << S << ": Bayes risk " << bayes_risk << ", BC "
                << e.lower << ", data ignored " << uniform_learner);
    CHECK(bayes_risk == Approx(e.lower).epsilon(1e-12));
    CHECK(uniform_learner > bayes_risk + 0.01);
  }
}
