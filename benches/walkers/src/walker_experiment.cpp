#include "ilgap/walker_experiment.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <sstream>

#include "ilgap/append_file.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/fit.hpp"
#include "ilgap/io.hpp"
#include "ilgap/stop_signal.hpp"
#include "ilgap/walker_statistics.hpp"
#include "ilgap/walkers/replay.hpp"
#include "ilgap/walkers/streams.hpp"

namespace ilgap {

namespace {

namespace w = walkers;
using nlohmann::json;

using w::Stream;

std::uint64_t stream(const WalkerExperiment& e, Stream tag, int seed, int n = 0) {
  return w::stream_seed(e.base_seed, tag, seed, n);
}

// D's episodes are seeded one by one from this base, so the first N of a
// larger draw are the draw of N: with fixed demonstrations every seed reads
// the first N of seed 0's pool.
std::uint64_t demonstrations_seed(const WalkerExperiment& e, int seed) {
  return stream(e, Stream::demos, e.fixed_demonstrations ? 0 : seed);
}

int d1_size(const WalkerExperiment& e, int n) {
  if (const auto it = e.d1_sizes.find(n); it != e.d1_sizes.end()) return it->second;
  return std::clamp(static_cast<int>(std::floor(e.split * n)), 1, n - 1);
}

double mean_return(const std::vector<w::Trajectory>& episodes) {
  return w::return_stats(episodes).mean;
}

void check(const WalkerExperiment& e) {
  if (!e.expert_env || !e.learner_env || !e.expert)
    throw InputError("walker experiment: no environment or expert");
  if (e.ns.empty() || e.seeds < 1)
    throw InputError("walker experiment: needs N values and seeds >= 1");
  for (const int n : e.ns)
    if (n < 2) throw InputError(fmt::format("walker experiment: N = {} (need N >= 2 to split)", n));
  for (const auto& [n, n1] : e.d1_sizes)
    if (n1 < 1 || n1 >= n)
      throw InputError(
          fmt::format("walker experiment: |D1| = {} for N = {} (need 1 <= |D1| < N)", n1, n));
  if (e.ensemble < 2 || e.n_rep < 1 || e.eval_episodes < 1 || e.truth_episodes < 2)
    throw InputError("walker experiment: needs ensemble >= 2, n_rep, eval and truth episodes >= 1");
}

// Ridge BC on all of D: every game's start (the policy player's own class)
// and, with the ridge learner, the BC row of the results.
w::RidgeRegressor fit_bc(const WalkerExperiment& e, const std::vector<w::Trajectory>& d, int seed,
                         int n) {
  return w::RidgeRegressor::fit(w::stack_observations(d), w::stack_actions(d), e.bc,
                                stream(e, Stream::bc, seed, n));
}

// Every game of one (seed, N) uses the same streams (features, ARS
// directions, measurement episodes): the estimators differ only in the target.
w::GameResult play_game(const WalkerExperiment& e, const w::RidgeRegressor& bc,
                        const w::WeightedSample& target, int seed, int n) {
  w::GameConfig config = *e.game;
  config.seed = stream(e, Stream::game, seed, n);
  config.threads = 1;  // seeds run in parallel
  return w::play_moment_game(*e.learner_env, bc, target, config);
}

// The BC ensemble, RND regressor and oracle models of one (seed, N).
struct Learners {
  w::BcEnsemble ensemble;
  w::Regressor rnd;
};

Learners train_learners(const WalkerExperiment& e, const std::vector<w::Trajectory>& d1, int seed,
                        int n) {
  Learners l;
  l.ensemble = w::train_ensemble(d1, e.bc, e.ensemble, stream(e, Stream::ensemble, seed, n));
  l.rnd = w::train_rnd(l.ensemble, d1, e.bc, stream(e, Stream::rnd, seed, n));
  return l;
}

}  // namespace

w::ReturnStats expert_return_stats(const WalkerExperiment& e) {
  check(e);
  return w::return_stats(w::rollout_batch(*e.learner_env, e.expert, e.truth_episodes,
                                          stream(e, Stream::truth, 0), e.threads, false));
}

namespace {

// One replay target's D1 and D2, learners, replay rollouts and oracle parameters.
struct ReplaySide {
  std::vector<w::Trajectory> d1, d2, heldout, replay;
  Learners learners;
  std::array<w::OracleParams, 4> params{};
  w::OracleModels models(const WalkerExperiment& e) const {
    return {&learners.ensemble, &learners.rnd, &e.expert};
  }
};

// The paper's side: D1 the first n1 demonstrations (Table datasplit), D2 the
// rest; the code's: D1 the first code_d1, D2 all of D. Held out from the
// ensemble (for the calibration): D minus D1.
ReplaySide replay_side(const WalkerExperiment& e, const std::vector<w::Trajectory>& d, int n1,
                       w::ReplayTarget target, int seed, int n) {
  const bool paper = target == w::ReplayTarget::paper;
  ReplaySide side;
  side.d1.assign(d.begin(), d.begin() + n1);
  side.heldout.assign(d.begin() + n1, d.end());
  side.d2 = paper ? side.heldout : d;
  if (paper) {
    side.learners = train_learners(e, side.d1, seed, n);
  } else {
    side.learners.ensemble =
        w::train_ensemble(side.d1, e.bc, e.ensemble, stream(e, Stream::code_ensemble, seed, n));
    side.learners.rnd =
        w::train_rnd(side.learners.ensemble, side.d1, e.bc, stream(e, Stream::code_rnd, seed, n));
  }
  side.replay =
      w::rollout_batch(*e.learner_env, side.learners.ensemble.bc().as_policy(), e.n_rep,
                       stream(e, paper ? Stream::replay : Stream::code_replay, seed, n), 1, true);
  const w::OracleModels models = side.models(e);
  for (const w::OracleKind kind : w::kAllOracles) {
    const auto i = static_cast<std::size_t>(kind);
    side.params[i] = e.oracles[i];
    if (e.calibration)
      side.params[i] = w::calibrate_on_demonstrations(
          w::oracle_distances(kind, models, w::stack_observations(side.heldout)), *e.calibration);
  }
  return side;
}

}  // namespace

WalkerTrial run_walker_trial(const WalkerExperiment& e, int seed, int n,
                             const WalkerGameStore* store) {
  const int horizon = e.learner_env->max_steps();
  WalkerTrial trial;
  trial.n = n;
  trial.seed = seed;
  trial.n1 = d1_size(e, n);
  const auto d =
      w::rollout_batch(*e.expert_env, e.expert, n, demonstrations_seed(e, seed), 1, true);
  const w::RidgeRegressor bc = fit_bc(e, d, seed, n);
  const auto evaluate = [&](const w::ContinuousPolicy& policy) {
    return mean_return(w::rollout_batch(*e.learner_env, policy, e.eval_episodes,
                                        stream(e, Stream::eval, seed, n), 1, false));
  };
  // The BC row: the MLP learner on D with BC's stream, else the ridge BC itself.
  trial.bc_return = e.bc.learner == w::BcLearner::ridge
                        ? evaluate(bc.as_policy())
                        : evaluate(w::fit_regressor(w::stack_observations(d), w::stack_actions(d),
                                                    e.bc, stream(e, Stream::bc, seed, n))
                                       .as_policy());
  const ReplaySide paper = replay_side(e, d, trial.n1, w::ReplayTarget::paper, seed, n);
  const w::OracleModels models = paper.models(e);
  trial.bc_d1_return = mean_return(paper.replay);
  trial.value_d = mean_return(d);
  trial.value_d2 = mean_return(paper.d2);
  std::array<std::vector<double>, 4> prefix;  // P_t on the BC rollouts, per oracle
  for (const w::OracleKind kind : w::kAllOracles) {
    const auto i = static_cast<std::size_t>(kind);
    const w::WeightedSample sample = w::replay_estimate(paper.replay, paper.d2, models,
                                                        {kind, paper.params[i], e.rule, horizon});
    trial.value_re[i] = w::estimated_return(sample, horizon);
    double total = 0;
    Eigen::Index count = 0;
    for (Eigen::Index j = 0; j < sample.weights.size(); ++j)
      if (sample.source[j] == 0) total += sample.weights[j], ++count;
    trial.prefix_mean[i] = count > 0 ? total * e.n_rep * horizon / static_cast<double>(count) : 0;
    // A replay step's weight is P_t/(N_rep H) (replay.hpp).
    for (Eigen::Index j = 0; j < sample.weights.size(); ++j)
      if (sample.source[j] == 0) prefix[i].push_back(sample.weights[j] * e.n_rep * horizon);
  }
  const auto& exp_weights = prefix[static_cast<std::size_t>(w::OracleKind::exp)];
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    trial.prefix_correlation[i] = pearson_correlation(prefix[i], exp_weights);
    for (const double p : prefix[i])
      trial.prefix_histogram[i][static_cast<std::size_t>(
          std::clamp(static_cast<int>(p * kPrefixBins), 0, kPrefixBins - 1))] +=
          1.0 / static_cast<double>(prefix[i].size());
  }
  if (!e.game) return trial;
  // From BC the trials keep the columns (and cost) they had before the average iterate.
  const bool scratch = e.game->start == w::GameStart::scratch;
  std::optional<ReplaySide> code;
  for (std::size_t g = 0; g < e.games.size(); ++g) {
    if (store) {
      if (auto kept = store->load(g)) {
        trial.games.push_back(std::move(*kept));
        continue;
      }
      stop_if_signalled();  // a safe point: the games before are kept
    }
    const GameSpec& spec = e.games[g];
    w::WeightedSample target;
    w::OracleParams params;
    if (!spec.replay) {
      target = w::empirical_sample(d, horizon);
    } else {
      const auto i = static_cast<std::size_t>(spec.oracle);
      const bool is_paper = spec.target == w::ReplayTarget::paper;
      if (!is_paper && !code)
        code = replay_side(e, d, std::clamp(e.code_d1, 1, n - 1), spec.target, seed, n);
      const ReplaySide& side = is_paper ? paper : *code;
      params = side.params[i];
      target = w::replay_estimate(side.replay, side.d2, side.models(e),
                                  {spec.oracle, params, e.rule, horizon, spec.target});
    }
    const w::GameResult r = play_game(e, bc, target, seed, n);
    trial.games.push_back({evaluate(r.policy),
                           r.curve[static_cast<std::size_t>(r.policy_round)].moment_distance,
                           r.curve.front().moment_distance, scratch ? evaluate(r.average) : 0.0,
                           r.average_distance, params, r.curve});
    if (store) store->save(g, trial.games.back());
  }
  return trial;
}

WalkerExperimentResult run_walker_experiment(const WalkerExperiment& e) {
  const auto start = std::chrono::steady_clock::now();
  WalkerExperimentResult result;
  const w::ReturnStats truth = expert_return_stats(e);
  result.expert_return = truth.mean;
  result.expert_return_std = truth.stddev;
  result.expert_return_ci95 = truth.ci95;
  const std::size_t per_seed = e.ns.size();
  result.trials.resize(per_seed * static_cast<std::size_t>(e.seeds));
  w::parallel_for(static_cast<int>(result.trials.size()), e.threads, [&](int i, int) {
    const auto k = static_cast<std::size_t>(i);
    result.trials[k] = run_walker_trial(e, static_cast<int>(k / per_seed), e.ns[k % per_seed]);
  });
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

PhaseData phase_data(const WalkerExperiment& e, int n, int seed, w::OracleKind oracle) {
  check(e);
  PhaseData p;
  p.demos = w::rollout_batch(*e.expert_env, e.expert, n, demonstrations_seed(e, seed), 1, true);
  // The trial's own replay side: its learners, BC rollouts and (calibrated) oracle.
  const ReplaySide side = replay_side(e, p.demos, d1_size(e, n), w::ReplayTarget::paper, seed, n);
  const w::OracleModels models = side.models(e);
  p.d2 = side.d2;
  p.bc_rollouts = side.replay;
  const w::OracleParams params = side.params[static_cast<std::size_t>(oracle)];
  for (const auto& tr : p.bc_rollouts)
    p.bc_prefix.push_back(w::soft_prefix_weights(
        w::oracle_distances(oracle, models, tr.observations), params, e.rule));
  for (const auto& tr : p.d2)
    p.d2_prefix.push_back(w::soft_prefix_weights(
        w::oracle_distances(oracle, models, tr.observations), params, e.rule));
  if (e.game) {
    const int horizon = e.learner_env->max_steps();
    const w::WeightedSample target =
        w::replay_estimate(p.bc_rollouts, p.d2, models, {oracle, params, e.rule, horizon});
    const w::GameResult r = play_game(e, fit_bc(e, p.demos, seed, n), target, seed, n);
    p.re_rollouts = w::rollout_batch(*e.learner_env, r.policy, e.eval_episodes,
                                     stream(e, Stream::eval, seed, n), 1, true);
  }
  return p;
}

std::string game_name(const GameSpec& game) {
  if (!game.replay) return "mm";
  return fmt::format("re_{}{}", w::oracle_name(game.oracle),
                     game.target == w::ReplayTarget::code ? "_code" : "");
}

GameSpec parse_game_name(std::string_view name) {
  if (name == "mm") return {};
  std::string_view rest = name;
  GameSpec spec{true, w::OracleKind::max, w::ReplayTarget::paper};
  const auto fail = [&] {
    return InputError(fmt::format(
        "unknown game '{}' (mm, or re_<exp|rnd|var|max> with an optional _code suffix)", name));
  };
  if (rest.substr(0, 3) != "re_") throw fail();
  rest.remove_prefix(3);
  if (rest.size() > 5 && rest.substr(rest.size() - 5) == "_code") {
    spec.target = w::ReplayTarget::code;
    rest.remove_suffix(5);
  }
  try {
    spec.oracle = w::parse_oracle(rest);
  } catch (const InputError&) {
    throw fail();
  }
  return spec;
}

std::vector<GameSpec> default_games() {
  std::vector<GameSpec> games{GameSpec{}};
  for (const auto kind : w::kAllOracles) games.push_back({true, kind, w::ReplayTarget::paper});
  return games;
}

namespace {

struct Metric {
  std::string name, description;
  std::function<double(const WalkerTrial&)> value;
};

std::vector<Metric> metrics(const WalkerExperiment& e, double expert_return) {
  std::vector<Metric> m{
      {"bc_gap", "J(pi^E) - J(BC on D)",
       [=](const WalkerTrial& t) { return expert_return - t.bc_return; }},
      {"bc_d1_gap", "J(pi^E) - J(BC on D1)",
       [=](const WalkerTrial& t) { return expert_return - t.bc_d1_return; }},
      {"value_error_d", "|mean return of D - J(pi^E)|",
       [=](const WalkerTrial& t) { return std::abs(t.value_d - expert_return); }},
      {"value_error_d2", "|mean return of D2 - J(pi^E)|",
       [=](const WalkerTrial& t) { return std::abs(t.value_d2 - expert_return); }}};
  for (const w::OracleKind kind : w::kAllOracles) {
    const auto i = static_cast<std::size_t>(kind);
    m.push_back(
        {fmt::format("value_error_re_{}", w::oracle_name(kind)),
         fmt::format("|replay estimate (M_{}) of the return - J(pi^E)|", w::oracle_name(kind)),
         [=](const WalkerTrial& t) { return std::abs(t.value_re[i] - expert_return); }});
  }
  if (e.game)
    for (std::size_t k = 0; k < e.games.size(); ++k) {
      const std::string name = game_name(e.games[k]);
      m.push_back({name + "_gap", fmt::format("J(pi^E) - J({} game's policy)", name),
                   [=](const WalkerTrial& t) { return expert_return - t.games[k].game_return; }});
    }
  return m;
}

}  // namespace

std::string walker_trials_header(const WalkerExperiment& e) {
  std::string h = "n,n1,seed,bc_return,bc_d1_return,value_d,value_d2";
  for (const auto kind : w::kAllOracles) h += fmt::format(",value_re_{}", w::oracle_name(kind));
  for (const auto kind : w::kAllOracles) h += fmt::format(",prefix_mean_{}", w::oracle_name(kind));
  if (!e.game) return h;
  const bool scratch = e.game->start == w::GameStart::scratch;
  for (const GameSpec& g : e.games) {
    if (!scratch) {
      h += fmt::format(",{0}_return,{0}_ipm,{0}_bc_ipm", game_name(g));
      continue;
    }
    h += fmt::format(",{0}_return,{0}_ipm,{0}_avg_return,{0}_avg_ipm,{0}_start_ipm", game_name(g));
    if (g.replay) h += fmt::format(",{0}_mu,{0}_beta", game_name(g));
  }
  return h;
}

std::string walker_trial_fields(const WalkerExperiment& e, const WalkerTrial& t) {
  std::string row = fmt::format("{},{},{},{:.17g},{:.17g},{:.17g},{:.17g}", t.n, t.n1, t.seed,
                                t.bc_return, t.bc_d1_return, t.value_d, t.value_d2);
  for (const double v : t.value_re) row += fmt::format(",{:.17g}", v);
  for (const double v : t.prefix_mean) row += fmt::format(",{:.17g}", v);
  if (!e.game) return row;
  const bool scratch = e.game->start == w::GameStart::scratch;
  for (std::size_t g = 0; g < e.games.size(); ++g) {
    const WalkerGameOutcome& o = t.games[g];
    if (!scratch) {
      row += fmt::format(",{:.17g},{:.17g},{:.17g}", o.game_return, o.moment_distance,
                         o.start_moment_distance);
      continue;
    }
    row += fmt::format(",{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}", o.game_return,
                       o.moment_distance, o.average_return, o.average_moment_distance,
                       o.start_moment_distance);
    if (e.games[g].replay) row += fmt::format(",{:.17g},{:.17g}", o.oracle.mu, o.oracle.beta);
  }
  return row;
}

std::string walker_curve_rows(const WalkerExperiment& e, const WalkerTrial& t,
                              const std::string& prefix) {
  std::string rows;
  for (std::size_t g = 0; g < t.games.size(); ++g)
    for (const w::GameRound& c : t.games[g].curve)
      rows += fmt::format("{}{},{},{},{},{},{:.17g},{:.17g}\n", prefix, t.n, t.seed,
                          game_name(e.games[g]), c.round, c.env_steps, c.moment_distance,
                          c.true_return);
  return rows;
}

std::string walker_prefix_header() {
  std::string h = "n,seed";
  for (const auto kind : w::kAllOracles) h += fmt::format(",correlation_{}", w::oracle_name(kind));
  for (const auto kind : w::kAllOracles)
    for (int b = 0; b < kPrefixBins; ++b)
      h += fmt::format(",prefix_{}_{}", w::oracle_name(kind), b);
  return h;
}

std::string walker_prefix_fields(const WalkerTrial& t) {
  std::string row = fmt::format("{},{}", t.n, t.seed);
  for (const double r : t.prefix_correlation) row += fmt::format(",{:.17g}", r);
  for (const auto& bins : t.prefix_histogram)
    for (const double share : bins) row += fmt::format(",{:.17g}", share);
  return row;
}

json write_walker_results(const WalkerExperiment& e, const WalkerExperimentResult& r,
                          const json& config, const std::filesystem::path& out_dir) {
  std::filesystem::create_directories(out_dir);
  std::string csv = walker_trials_header(e) + "\n";
  for (const auto& t : r.trials) csv += walker_trial_fields(e, t) + "\n";
  write_checked_file(out_dir / "trials.csv", csv);
  if (e.game) {
    std::string curves = std::string(kWalkerCurvesHeader) + "\n";
    for (const auto& t : r.trials) curves += walker_curve_rows(e, t, "");
    write_file_atomically(out_dir / "curves.csv", curves);
  }

  json summary = {{"config", config},
                  {"expert_return",
                   {{"mean", r.expert_return},
                    {"std", r.expert_return_std},
                    {"ci95", {r.expert_return_ci95.lower, r.expert_return_ci95.upper}},
                    {"episodes", e.truth_episodes}}},
                  {"horizon", e.learner_env->max_steps()},
                  {"seconds", r.seconds},
                  {"metrics", json::object()}};
  std::ostringstream md;
  md << "# Walker experiment\n\n"
     << fmt::format(
            "Expert return J(pi^E) = {:.4f} (std {:.4f}, {} episodes). {} seeds per N; "
            "95% CIs (normal for means, percentile bootstrap for exponents).\n\n",
            r.expert_return, r.expert_return_std, e.truth_episodes, e.seeds)
     << "| metric | N | mean | 95% CI |\n|---|---|---|---|\n";
  std::ostringstream fits;
  fits << "\n| metric | fitted exponent of N | 95% CI | cells used |\n|---|---|---|---|\n";
  const int horizon = e.learner_env->max_steps();
  for (const Metric& m : metrics(e, r.expert_return)) {
    json entry = {{"description", m.description}, {"by_n", json::array()}};
    std::vector<CellSamples> cells;
    for (const int n : e.ns) {
      CellSamples cell{static_cast<double>(n), static_cast<double>(horizon), {}};
      for (const auto& t : r.trials)
        if (t.n == n) cell.values.push_back(m.value(t));
      const MeanEstimate est = mean_with_ci(cell.values);
      entry["by_n"].push_back(
          {{"n", n}, {"mean", est.mean}, {"ci95", {est.ci.lower, est.ci.upper}}});
      md << fmt::format("| {} | {} | {:.4g} | [{:.4g}, {:.4g}] |\n", m.name, n, est.mean,
                        est.ci.lower, est.ci.upper);
      cells.push_back(std::move(cell));
    }
    if (const FitOutcome outcome =
            fit_exponents(cells, e.bootstrap, w::xor_stream(e.base_seed, Stream::exponent_fit));
        outcome.fit) {
      const ExponentFit& fit = *outcome.fit;
      entry["fit"] = {{"alpha", fit.alpha},
                      {"alpha_ci95", {fit.alpha_ci.lower, fit.alpha_ci.upper}},
                      {"constant", fit.constant},
                      {"cells_used", fit.cells_used}};
      fits << fmt::format("| {} | {:.3f} | [{:.3f}, {:.3f}] | {} |\n", m.name, fit.alpha,
                          fit.alpha_ci.lower, fit.alpha_ci.upper, fit.cells_used);
    } else {
      entry["fit"] = {{"error", outcome.no_fit_reason}};
      fits << fmt::format("| {} | — | — | {} |\n", m.name, outcome.no_fit_reason);
    }
    summary["metrics"][m.name] = entry;
  }
  md << fits.str();
  if (e.game) {  // the games against each other and BC, paired over seeds
    const std::string env = config.value("env", ""), variant = config.value("variant", "");
    const WalkerCellReturns cell = walker_cell_returns(e, r.trials, r.expert_return, env, variant);
    summary["paired"] = walker_paired_statistics(cell, walker_grid_estimators(e));
    md << walker_statistics_markdown(
        {{"cells",
          json::array({{{"env", env}, {"variant", variant}, {"paired", summary["paired"]}}})}});
  }
  md << fmt::format("\nRun time {:.1f} s. Configuration: `{}`\n", r.seconds, config.dump());
  write_file_atomically(out_dir / "summary.json", summary.dump(1) + "\n");
  write_file_atomically(out_dir / "summary.md", md.str());
  return summary;
}

void write_phase_csv(const PhaseData& data, const std::filesystem::path& path) {
  std::ostringstream csv;
  const auto dim = data.demos.empty() ? 0 : data.demos.front().observations.rows();
  csv << kPhaseColumns;
  for (Eigen::Index i = 0; i < dim; ++i) csv << ",obs_" << i;
  csv << '\n';
  const auto emit = [&](const char* panel, const std::vector<w::Trajectory>& eps,
                        const std::vector<Eigen::VectorXd>* weights, bool complement) {
    for (std::size_t k = 0; k < eps.size(); ++k)
      for (int t = 0; t < eps[k].length(); ++t) {
        double weight = 1;
        if (weights) weight = (*weights)[k][t];
        if (complement) weight = 1 - weight;
        csv << fmt::format("{},{},{},{:.6g}", panel, k, t, weight);
        for (Eigen::Index i = 0; i < dim; ++i)
          csv << fmt::format(",{:.9g}", eps[k].observations(i, t));
        csv << '\n';
      }
  };
  emit("demos", data.demos, nullptr, false);
  emit("bc", data.bc_rollouts, &data.bc_prefix, false);
  emit("d2", data.d2, &data.d2_prefix, true);
  emit("re", data.re_rollouts, nullptr, false);
  write_file_atomically(path, csv.str());
}

}  // namespace ilgap
