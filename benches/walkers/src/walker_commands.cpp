#include "ilgap/walker_commands.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "ilgap/data_dir.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/mean.hpp"
#include "ilgap/results_directory.hpp"
#include "ilgap/walkers/linear_policy.hpp"
#include "ilgap/walkers/oracles.hpp"
#include "ilgap/walkers/rollout.hpp"
#include "ilgap/walkers/streams.hpp"

namespace ilgap {

namespace {

using nlohmann::json;
namespace w = walkers;
using w::Stream;

Eigen::VectorXd concatenate(const std::vector<Eigen::VectorXd>& parts) {
  Eigen::Index n = 0;
  for (const auto& x : parts) n += x.size();
  Eigen::VectorXd out(n);
  Eigen::Index i = 0;
  for (const auto& x : parts) out.segment(i, x.size()) = x, i += x.size();
  return out;
}

// Columns obs_0..obs_{d-1}, act_0..act_{k-1} of a header.
std::string state_action_columns(Eigen::Index obs_dim, Eigen::Index act_dim) {
  std::string h;
  for (Eigen::Index i = 0; i < obs_dim; ++i) h += fmt::format(",obs_{}", i);
  for (Eigen::Index i = 0; i < act_dim; ++i) h += fmt::format(",act_{}", i);
  return h;
}

void append_state_action(std::string& row, const Eigen::MatrixXd& observations,
                         const Eigen::MatrixXd& actions, Eigen::Index column) {
  for (Eigen::Index i = 0; i < observations.rows(); ++i)
    row += fmt::format(",{:.17g}", observations(i, column));
  for (Eigen::Index i = 0; i < actions.rows(); ++i)
    row += fmt::format(",{:.17g}", actions(i, column));
}

// What a walker or compass preset sets in the experiment it describes: the grid
// of N and seeds, the learners' sizes and budgets, BC, the games played and the
// oracles' calibration.
template <class Preset>
void copy_shared_fields(const Preset& p, WalkerExperiment& e) {
  e.ns = p.ns;
  e.seeds = p.seeds;
  e.ensemble = p.ensemble;
  e.n_rep = p.n_rep;
  e.eval_episodes = p.eval_episodes;
  e.truth_episodes = p.truth_episodes;
  e.bc = p.bc;
  e.games = p.games;
  e.code_d1 = p.code_d1;
  e.calibration = p.calibration;
}

// The games and the calibration in a run's recorded configuration, where they
// differ from the BC-start presets' (whose record stays as it was).
template <class Preset>
void record_games(const Preset& p, json& config) {
  std::vector<std::string> games;
  bool code = false;
  for (const GameSpec& game : p.games) {
    games.push_back(game_name(game));
    code = code || (game.replay && game.target == w::ReplayTarget::code);
  }
  std::vector<std::string> default_names;
  for (const GameSpec& game : default_games()) default_names.push_back(game_name(game));
  if (games != default_names) config["games"] = games;
  if (code) config["code_d1"] = p.code_d1;
  if (p.calibration)
    config["oracle_calibration"] = {{"quantile", p.calibration->quantile},
                                    {"beta_fraction", p.calibration->beta_fraction},
                                    {"rule",
                                     "mu = quantile of the distances on held-out demonstration "
                                     "states, beta = beta_fraction x their IQR"}};
}

}  // namespace

json return_stats_json(const w::ReturnStats& s) {
  return {{"mean", s.mean},
          {"std", s.stddev},
          {"min", s.min},
          {"max", s.max},
          {"mean_length", s.mean_length}};
}

namespace {

// The tag itself is the final episodes' base seed (the weight files record it).
std::uint64_t final_evaluation_seed() { return static_cast<std::uint64_t>(Stream::eval); }

json final_evaluation_json(const w::ReturnStats& stats, int episodes, std::uint64_t seed) {
  json j = return_stats_json(stats);
  j["episodes"] = episodes;
  j["base_seed"] = seed;
  return j;
}

// Recorded in experts trained under action noise only.
void record_action_noise(const w::EnvOptions& options, json& metadata) {
  if (options.action_noise_sigma > 0)
    metadata["action_noise"] = {{"sigma", options.action_noise_sigma},
                                {"form", options.scalar_action_noise ? "scalar" : "per_dimension"}};
}

}  // namespace

ExpertTraining train_expert(w::Task task, const w::ArsConfig& config, int final_episodes,
                            const w::EnvOptions& options,
                            const std::function<void(const w::ArsLogEntry&)>& on_log) {
  const w::WalkerModel model(task);
  const w::MujocoWalker env(model, options);
  ExpertTraining t;
  t.options = options;
  t.ars = w::train_ars(env, env, config, on_log);
  t.final_eval_seed = final_evaluation_seed();
  t.final_eval = w::return_stats(w::rollout_batch(env, t.ars.best.as_policy(), final_episodes,
                                                  t.final_eval_seed, config.threads, false));
  t.model = model.path().filename().string();
  return t;
}

SacExpertTraining train_sac_expert(w::Task task, const w::SacConfig& config, int final_episodes,
                                   const w::EnvOptions& options,
                                   const std::function<void(const w::SacPoint&)>& on_point) {
  const w::WalkerModel model(task);
  const w::MujocoWalker env(model, options);
  SacExpertTraining t;
  t.options = options;
  w::SacLearner learner(env.obs_dim(), env.act_dim(), config);
  // Called inside learn, between steps: the learner's actor is the evaluated one.
  learner.learn(env, config.total_steps, [&](const w::SacPoint& p) {
    if (t.curve.empty() || p.eval_return > t.best_point.eval_return) {
      t.best = learner.actor();
      t.best_point = p;
    }
    t.curve.push_back(p);
    if (on_point) on_point(p);
  });
  if (t.curve.empty()) t.best = learner.actor();
  t.env_steps = learner.env_steps();
  t.updates = learner.updates();
  t.final_eval_seed = final_evaluation_seed();
  t.final_eval =
      w::return_stats(w::rollout_batch(env, w::deterministic_policy(t.best), final_episodes,
                                       t.final_eval_seed, config.threads, false));
  t.model = model.path().filename().string();
  return t;
}

json sac_expert_metadata(const SacExpertTraining& t, const w::SacConfig& c, int final_episodes,
                         const std::string& command) {
  json metadata = {
      {"trainer", "SAC"},
      {"command", command},
      {"seed", c.seed},
      {"config",
       {{"width", c.width},
        {"depth", c.depth},
        {"gamma", c.gamma},
        {"tau", c.tau},
        {"train_freq", c.train_freq},
        {"gradient_steps", c.gradient_steps},
        {"batch", c.batch},
        {"learning_rate", c.learning_rate},
        {"linear_schedule", c.linear_schedule},
        {"learning_starts", c.learning_starts},
        {"buffer_size", c.buffer_size},
        {"total_steps", c.total_steps},
        {"eval_every", c.eval_every},
        {"eval_episodes", c.eval_episodes},
        {"threads", c.threads}}},
      {"model", t.model},
      {"env_steps", t.env_steps},
      {"updates", t.updates},
      {"best_env_steps", t.best_point.env_steps},
      {"training_eval_return", t.best_point.eval_return},
      {"final_eval", final_evaluation_json(t.final_eval, final_episodes, t.final_eval_seed)},
      {"output", "(mu, log sigma); the expert plays tanh(mu(s))"}};
  record_action_noise(t.options, metadata);
  return metadata;
}

json expert_metadata(const ExpertTraining& t, const w::ArsConfig& c, int final_episodes,
                     const std::string& command) {
  json metadata = {
      {"trainer", "ARS V2-t"},
      {"command", command},
      {"seed", c.seed},
      {"config",
       {{"iterations", c.iterations},
        {"directions", c.directions},
        {"top", c.top},
        {"step_size", c.step_size},
        {"noise", c.noise},
        {"shift", c.shift},
        {"eval_every", c.eval_every},
        {"eval_episodes", c.eval_episodes},
        {"threads", c.threads}}},
      {"model", t.model},
      {"iterations_run", t.ars.iterations},
      {"env_steps", t.ars.env_steps},
      {"seconds", t.ars.seconds},
      {"best_iteration", t.ars.best_iteration},
      {"best_env_steps", t.ars.best_env_steps},
      {"training_eval_return", t.ars.best_return},
      {"final_eval", final_evaluation_json(t.final_eval, final_episodes, t.final_eval_seed)}};
  record_action_noise(t.options, metadata);
  return metadata;
}

PolicyEvaluation evaluate_policy(const w::EnvironmentFactory& env,
                                 const w::ContinuousPolicy& policy, int episodes,
                                 std::uint64_t seed, int threads) {
  const auto eps = w::rollout_batch(env, policy, episodes, seed, threads, false);
  PolicyEvaluation e;
  e.stats = w::return_stats(eps);
  for (const auto& episode : eps) e.falls += episode.terminated;
  return e;
}

std::vector<w::Trajectory> expert_demonstrations(const MujocoVariant& setup, int n,
                                                 std::uint64_t seed, int threads) {
  return w::rollout_batch(*setup.expert_env, setup.expert, n, w::stream_seed(seed, Stream::demos),
                          threads, true);
}

std::string trajectories_csv(const std::vector<w::Trajectory>& eps) {
  const Eigen::Index obs_dim = eps.empty() ? 0 : eps.front().observations.rows();
  const Eigen::Index act_dim = eps.empty() ? 0 : eps.front().actions.rows();
  std::string csv = "episode,t" + state_action_columns(obs_dim, act_dim) + ",reward\n";
  for (std::size_t e = 0; e < eps.size(); ++e)
    for (int t = 0; t < eps[e].length(); ++t) {
      csv += fmt::format("{},{}", e, t);
      append_state_action(csv, eps[e].observations, eps[e].actions, t);
      csv += fmt::format(",{:.17g}\n", eps[e].rewards[t]);
    }
  return csv;
}

std::string weighted_sample_csv(const w::WeightedSample& sample) {
  std::string csv = "source,t,weight" +
                    state_action_columns(sample.observations.rows(), sample.actions.rows()) + "\n";
  for (Eigen::Index j = 0; j < sample.weights.size(); ++j) {
    csv += fmt::format("{},{},{:.17g}", sample.source[j] == 0 ? "replay" : "d2", sample.steps[j],
                       sample.weights[j]);
    append_state_action(csv, sample.observations, sample.actions, j);
    csv += '\n';
  }
  return csv;
}

ReplayStudy run_replay_study(const MujocoVariant& setup, const ReplayStudyOptions& o) {
  const w::Task task = setup.model->task();
  ReplayStudy study;
  study.n1 = o.n1 > 0 ? o.n1 : default_d1(o.n, task, setup.variant.name);
  if (study.n1 >= o.n) throw InputError("need |D1| < N");
  const auto demos = expert_demonstrations(setup, o.n, o.seed, o.threads);
  const std::vector<w::Trajectory> d1(demos.begin(), demos.begin() + study.n1);
  const std::vector<w::Trajectory> d2(demos.begin() + study.n1, demos.end());
  const w::BcEnsemble ensemble =
      w::train_ensemble(d1, o.bc, o.k, w::stream_seed(o.seed, Stream::bc));
  const w::Regressor rnd = w::train_rnd(ensemble, d1, o.bc, w::stream_seed(o.seed, Stream::rnd));
  const w::OracleModels models{&ensemble, &rnd, &setup.expert};
  const auto replay = w::rollout_batch(*setup.learner_env, ensemble.bc().as_policy(), o.n_rep,
                                       w::stream_seed(o.seed, Stream::replay), o.threads, true);
  const auto truth = w::rollout_batch(*setup.learner_env, setup.expert, o.truth_episodes,
                                      w::stream_seed(o.seed, Stream::truth), o.threads, true);
  // Distances of every oracle on the BC rollouts.
  std::array<std::vector<Eigen::VectorXd>, 4> dist;
  for (const auto kind : w::kAllOracles)
    for (const auto& tr : replay)
      dist[static_cast<std::size_t>(kind)].push_back(
          w::oracle_distances(kind, models, tr.observations));
  for (const auto kind : w::kAllOracles)
    study.params[static_cast<std::size_t>(kind)] = w::paper_oracle_params(task, kind);
  if (o.calibrate) {
    const Eigen::VectorXd exp = concatenate(dist[0]);
    for (const auto kind : {w::OracleKind::rnd, w::OracleKind::var, w::OracleKind::max})
      study.params[static_cast<std::size_t>(kind)] = w::calibrate_to_exp(
          concatenate(dist[static_cast<std::size_t>(kind)]), exp, study.params[0]);
  }
  const w::ReturnStats bc = w::return_stats(replay);
  study.bc_return = bc.mean;
  study.bc_return_std = bc.stddev;
  study.expert_return = w::return_stats(truth).mean;
  const int horizon = setup.learner_env->max_steps();  // H of the samples' 1/H
  const Eigen::VectorXd true_m = w::state_action_moments(w::empirical_sample(truth, horizon));
  const auto moment_error = [&](const w::WeightedSample& sample) {
    return (w::state_action_moments(sample) - true_m).norm();
  };
  study.moment_error_d = moment_error(w::empirical_sample(demos, horizon));
  study.moment_error_d2 = moment_error(w::empirical_sample(d2, horizon));
  study.moment_error_bc = moment_error(w::empirical_sample(replay, horizon));
  for (const auto rule : {w::PrefixRule::product, w::PrefixRule::running_average}) {
    std::array<std::vector<double>, 4> weights;
    auto& summaries = study.by_rule[rule];
    for (const auto kind : w::kAllOracles) {
      const auto ki = static_cast<std::size_t>(kind);
      for (const auto& d : dist[ki]) {
        const Eigen::VectorXd p = w::soft_prefix_weights(d, study.params[ki], rule);
        weights[ki].insert(weights[ki].end(), p.data(), p.data() + p.size());
      }
      PrefixWeightSummary& s = summaries[ki];
      s.histogram.assign(20, 0);
      for (const double p : weights[ki])
        ++s.histogram[static_cast<std::size_t>(std::min(19, static_cast<int>(p * 20)))];
      s.correlation_with_exp = pearson_correlation(weights[ki], weights[0]);
      s.mean = sample_mean(weights[ki]);
      const w::WeightedSample sample =
          w::replay_estimate(replay, d2, models, {kind, study.params[ki], rule, horizon});
      s.moment_error = moment_error(sample);
      s.total_weight = sample.total_weight();
    }
  }
  const auto si = static_cast<std::size_t>(o.sample_oracle);
  study.sample = w::replay_estimate(replay, d2, models,
                                    {o.sample_oracle, study.params[si], o.sample_rule, horizon});
  return study;
}

json replay_study_json(const ReplayStudy& study, const ReplayStudyOptions& o) {
  json out;
  out["n"] = o.n;
  out["n1"] = study.n1;
  out["n2"] = o.n - study.n1;
  out["n_rep"] = o.n_rep;
  out["k"] = o.k;
  out["rollout_policy"] = "ensemble member 0 (ridge BC on all of D1)";
  out["bc_return"] = study.bc_return;
  out["bc_return_std"] = study.bc_return_std;
  out["expert_return"] = study.expert_return;
  out["moment_error"]["empirical_D"] = study.moment_error_d;
  out["moment_error"]["empirical_D2"] = study.moment_error_d2;
  out["moment_error"]["bc_rollouts"] = study.moment_error_bc;
  for (const auto kind : w::kAllOracles) {
    const std::string oname(w::oracle_name(kind));
    out["oracles"][oname]["mu"] = study.params[static_cast<std::size_t>(kind)].mu;
    out["oracles"][oname]["beta"] = study.params[static_cast<std::size_t>(kind)].beta;
  }
  for (const auto& [rule, summaries] : study.by_rule) {
    const std::string rname(w::prefix_rule_name(rule));
    for (const auto kind : w::kAllOracles) {
      const std::string oname(w::oracle_name(kind));
      const PrefixWeightSummary& s = summaries[static_cast<std::size_t>(kind)];
      out["prefix_weights"][rname][oname] = {{"histogram_20_bins", s.histogram},
                                             {"correlation_with_exp", s.correlation_with_exp},
                                             {"mean", s.mean}};
      out["moment_error"]["replay"][rname][oname] = s.moment_error;
      out["replay_total_weight"][rname][oname] = s.total_weight;
    }
  }
  return out;
}

std::vector<BcReturnRow> run_bc_returns(const BcReturnsOptions& o,
                                        const std::function<void(const BcReturnRow&)>& on_row) {
  if (o.ns.empty()) throw InputError("bc-returns: no N values");
  const int max_n = *std::max_element(o.ns.begin(), o.ns.end());
  std::vector<BcReturnRow> rows;
  for (const auto& name : o.variants) {
    const MujocoVariant setup =
        make_mujoco_variant(o.task, {name, o.shift_sigma}, 1000, o.expert_file);
    for (int s = 0; s < o.seeds; ++s) {
      const std::uint64_t seed = o.seed + static_cast<std::uint64_t>(s);
      const auto demos = expert_demonstrations(setup, max_n, seed, o.threads);
      for (const int n : o.ns) {
        const int n1 = default_d1(n, o.task, name);
        const std::vector<w::Trajectory> d1(demos.begin(), demos.begin() + n1);
        // The seed of member 0 of `walker replay`'s ensemble: the same BC.
        const auto bc =
            w::RidgeRegressor::fit(w::stack_observations(d1), w::stack_actions(d1), o.bc,
                                   w::ensemble_member_seed(w::stream_seed(seed, Stream::bc), 0));
        const auto eps = w::rollout_batch(*setup.learner_env, bc.as_policy(), o.episodes,
                                          w::stream_seed(seed, Stream::replay), o.threads, false);
        rows.push_back({name, n, n1, seed, w::return_stats(eps)});
        if (on_row) on_row(rows.back());
      }
    }
  }
  return rows;
}

WalkerBench bench_walker(const MujocoVariant& setup, int episodes, std::uint64_t seed,
                         int threads) {
  using clock = std::chrono::steady_clock;
  WalkerBench b;
  // (a) env.step against the bare mj_step x frame skip on the same trajectories.
  b.step = w::time_env_step(*setup.model, 20000, seed);
  // (b) rollout throughput.
  for (const int t : {1, threads}) {
    const auto t0 = clock::now();
    const auto eps = w::rollout_batch(*setup.learner_env, setup.expert, episodes, seed, t, false);
    const double s = std::chrono::duration<double>(clock::now() - t0).count();
    long long total = 0;
    for (const auto& e : eps) total += e.length();
    b.rollout_steps_per_second[t] = static_cast<double>(total) / s;
  }
  return b;
}

WalkerGridSetup make_walker_grid(const WalkerPreset& p, const std::string& preset_name,
                                 double shift_sigma, std::uint64_t seed) {
  WalkerGridSetup g;
  for (const WalkerCellSpec& spec : p.grid()) {
    const w::Task task = w::parse_task(spec.env);
    const auto noisy_expert = p.noisy_experts.find(spec.env);
    const std::filesystem::path expert_file =
        spec.variant == "noisy" && noisy_expert != p.noisy_experts.end()
            ? walker_data_dir() / noisy_expert->second
            : std::filesystem::path();
    g.variants.push_back(make_mujoco_variant(task, {spec.variant, shift_sigma, p.scalar_noise},
                                             p.horizon, expert_file));
    const MujocoVariant& v = g.variants.back();
    WalkerGridCell cell{spec.env, spec.variant, {}};
    WalkerExperiment& e = cell.experiment;
    e.expert_env = v.expert_env.get();
    e.learner_env = v.learner_env.get();
    e.expert = v.expert;
    for (const auto kind : w::kAllOracles)
      e.oracles[static_cast<std::size_t>(kind)] = w::paper_oracle_params(task, kind);
    copy_shared_fields(p, e);
    e.ns = spec.ns;
    e.seeds = spec.seeds;
    for (const int n : spec.ns) {
      if (n < 2)
        throw InputError(fmt::format("--ns: N = {} (need N >= 2 to split D into D1 and D2)", n));
      e.d1_sizes[n] = std::min(default_d1(n, task, spec.variant), n - 1);
    }
    e.base_seed = seed;
    e.game = p.game_for(spec.env);
    e.fixed_demonstrations = p.fixed_demonstrations;
    g.cells.push_back(std::move(cell));
  }
  json d1 = json::object();
  for (const auto& cell : g.cells)
    for (const auto& [n, n1] : cell.experiment.d1_sizes)
      d1[cell.env + "/" + cell.variant][std::to_string(n)] = n1;
  json oracles = json::object();
  for (const auto& cell : g.cells)
    for (const auto kind : w::kAllOracles) {
      const auto& params = cell.experiment.oracles[static_cast<std::size_t>(kind)];
      oracles[cell.env][std::string(w::oracle_name(kind))] = {{"mu", params.mu},
                                                              {"beta", params.beta}};
    }
  g.config = {{"kind", "walker-experiment"},
              {"preset", preset_name},
              {"envs", p.envs},
              {"variants", p.variants},
              {"shift_sigma", shift_sigma},
              {"ns", p.ns},
              {"d1", d1},
              {"seeds", p.seeds},
              {"seed", seed},
              {"horizon", p.horizon},
              {"ensemble", p.ensemble},
              {"n_rep", p.n_rep},
              {"eval_episodes", p.eval_episodes},
              {"truth_episodes", p.truth_episodes},
              {"rule", "average"},
              {"bc", bc_config_json(p.bc)},
              {"oracles", oracles},
              {"game", game_config_json(p.game)}};
  record_games(p, g.config);
  for (const auto& [env, game] : p.env_games) g.config["game_by_env"][env] = game_config_json(game);
  for (const auto& c : p.cells)
    g.config["cells"].push_back(
        {{"env", c.env}, {"variant", c.variant}, {"ns", c.ns}, {"seeds", c.seeds}});
  if (p.fixed_demonstrations) g.config["demonstrations"] = "fixed";
  if (p.scalar_noise) g.config["noise_form"] = "scalar";
  if (!p.noisy_experts.empty()) g.config["noisy_experts"] = p.noisy_experts;
  return g;
}

json walker_grid_recipe_json(const WalkerGridRecipe& r) {
  return {{"preset", r.preset},
          {"document", r.document},
          {"overrides", overrides_json(r.overrides)},
          {"shift_sigma", r.shift_sigma},
          {"seed", r.seed}};
}

WalkerGridRecipe parse_walker_grid_recipe(const json& document, const std::string& source) {
  WalkerGridRecipe r;
  try {
    r.preset = document.at("preset").get<std::string>();
    r.document = document.at("document");
    r.shift_sigma = document.at("shift_sigma").get<double>();
    r.seed = document.at("seed").get<std::uint64_t>();
  } catch (const json::exception& e) {
    throw InputError(fmt::format("{}: setup: {}", source, e.what()));
  }
  r.overrides = parse_overrides_json(document.value("overrides", json::object()), source);
  return r;
}

WalkerGridSetup make_walker_grid(const WalkerGridRecipe& r, const std::string& source) {
  WalkerPreset preset = parse_walker_preset(r.document, source);
  apply_overrides(preset, r.overrides);
  return make_walker_grid(preset, r.preset, r.shift_sigma, r.seed);
}

MergeReport merge_walker_shards(const std::vector<std::filesystem::path>& shard_dirs,
                                const std::filesystem::path& out, int threads) {
  if (shard_dirs.empty()) throw InputError("merge: no shard directories given");
  const auto source = (shard_dirs.front() / "sweep.json").string();
  const json stamp = read_stamp(shard_dirs.front());
  if (!stamp.contains("setup"))
    throw InputError(fmt::format("{}: no setup: not a shard of `ilgap walker experiment`", source));
  const WalkerGridSetup grid =
      make_walker_grid(parse_walker_grid_recipe(stamp["setup"], source), source + " (setup)");
  return merge_walker_grid(grid.cells, grid.config, shard_dirs, out, threads);
}

json limit_cycle_json(const w::LimitCycle& c) {
  json eig = json::array();
  for (const auto& l : c.eigenvalues)
    eig.push_back({{"re", l.real()}, {"im", l.imag()}, {"abs", std::abs(l)}});
  return {{"fixed_point",
           {{"theta_st", c.fixed_point[0]},
            {"theta_sw", c.fixed_point[1]},
            {"omega_st", c.fixed_point[2]},
            {"omega_sw", c.fixed_point[3]}}},
          {"period", c.period},
          {"step_length", c.step_length},
          {"speed", c.step_length / c.period},
          {"newton_iterations", c.newton_iterations},
          {"residual", c.residual},
          {"eigenvalues", eig}};
}

CompassExperimentReport run_compass_experiment(const CompassExperimentOptions& o) {
  const CompassPreset& p = o.preset;
  const CompassVariant s = make_compass_variant(o.instance, p.variant);
  WalkerExperiment e;
  copy_shared_fields(p, e);
  e.bootstrap = p.bootstrap;
  e.split = p.split;
  if (o.games) e.game = p.game;
  e.expert_env = s.expert_env.get();
  e.learner_env = s.learner_env.get();
  e.expert = s.expert.as_policy();
  e.oracles = s.instance.oracles;
  e.rule = o.rule;
  e.base_seed = o.seed;
  e.threads = o.threads;
  CompassExperimentReport report;
  report.phase_n = o.phase_n > 0 ? o.phase_n : e.ns[std::min<std::size_t>(1, e.ns.size() - 1)];
  const auto result = run_walker_experiment(e);
  json config = {
      {"command", o.command},
      {"preset", o.preset_name},
      {"instance", o.instance.empty() ? w::default_compass_path().string() : o.instance.string()},
      {"env", "compass"},
      {"variant", p.variant},
      {"seed", o.seed},
      {"threads", o.threads},
      {"ns", e.ns},
      {"seeds", e.seeds},
      {"split", e.split},
      {"ensemble", e.ensemble},
      {"n_rep", e.n_rep},
      {"eval_episodes", e.eval_episodes},
      {"truth_episodes", e.truth_episodes},
      {"rule", w::prefix_rule_name(e.rule)},
      {"bc", bc_config_json(e.bc)},
      {"limit_cycle", limit_cycle_json(s.model->limit_cycle())}};
  if (e.game) config["game"] = game_config_json(*e.game);
  record_games(p, config);
  for (const auto kind : w::kAllOracles)
    config["oracles"][std::string(w::oracle_name(kind))] = {
        {"mu", e.oracles[static_cast<std::size_t>(kind)].mu},
        {"beta", e.oracles[static_cast<std::size_t>(kind)].beta}};
  write_walker_results(e, result, config, o.out_dir);
  write_phase_csv(phase_data(e, report.phase_n, 0, o.phase_oracle), o.out_dir / "phase.csv");
  report.seconds = result.seconds;
  return report;
}

}  // namespace ilgap
