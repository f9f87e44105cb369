// Throughput of the dense networks (nn/) on SAC-sized work, against a plain
// Eigen GEMM of the same precision and the hidden layer's shape (the FLOP
// rate the kernels could reach), both in CPU time:
//   ilgap_nn_bench update --width 256 --batch 256 --obs 17 --act 6 [--double]
// One "update" is the network work of one SAC gradient step with twin
// critics: the target actor and both target critics forward on s', both
// critics forward and backward on (s, a), the actor forward, both critics
// forward and backward to the action, the actor backward, three Adam steps
// and two soft target updates. Prints one JSON object.
//   ilgap_nn_bench sac --env hopper --steps 20000 [--threads 2] [--eval-every N]
// SAC (walkers/sac.hpp) in a MuJoCo task: one JSON line per evaluation, then
// environment steps/s inside training (stepping, including the actor's
// forward pass, against the bare env.step rate measured on the same process)
// and updates/s of the real update.
#include <algorithm>
#include <ctime>
#include <iostream>
#include <random>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "ilgap/nn/adam.hpp"
#include "ilgap/nn/mlp.hpp"
#include "ilgap/ordered_pool.hpp"
#include "ilgap/walkers/mujoco_env.hpp"
#include "ilgap/walkers/sac.hpp"

namespace {

using namespace ilgap::nn;

template <class Scalar>
Matrix<Scalar> filled(Eigen::Index rows, Eigen::Index cols, double value) {
  return Matrix<Scalar>::Constant(rows, cols, static_cast<Scalar>(value));
}

// Rate of C = A B, A width x width and B width x batch (the hidden layer's
// product), repeated for `seconds` of CPU time.
template <class Scalar>
double gemm_flops_per_second(int width, int batch, double seconds) {
  Matrix<Scalar> a = Matrix<Scalar>::Random(width, width), b = Matrix<Scalar>::Random(width, batch),
                 c(width, batch);
  long reps = 0;
  const double start = ilgap::thread_cpu_seconds();
  do {
    c.noalias() = a * b;
    a(0, 0) += c(0, 0) * Scalar(1e-30);  // keep the product live
    ++reps;
  } while (ilgap::thread_cpu_seconds() - start < seconds);
  return 2.0 * width * width * batch * static_cast<double>(reps) /
         (ilgap::thread_cpu_seconds() - start);
}

template <class Scalar>
nlohmann::json update_bench(int width, int depth, int batch, int obs, int act, double seconds) {
  const MlpShape actor_shape = mlp_shape(obs, width, depth, 2 * act);
  const MlpShape critic_shape = mlp_shape(obs + act, width, depth, 1);
  Mlp<Scalar> actor = Mlp<Scalar>::orthogonal(actor_shape, 1);
  Mlp<Scalar> q1 = Mlp<Scalar>::orthogonal(critic_shape, 2),
              q2 = Mlp<Scalar>::orthogonal(critic_shape, 3);
  Mlp<Scalar> t1 = q1, t2 = q2;
  Adam<Scalar> actor_opt(actor_shape.parameter_count(), {}),
      q1_opt(critic_shape.parameter_count(), {}), q2_opt(critic_shape.parameter_count(), {});
  MlpTape<Scalar> ta, tq1, tq2, tt1, tt2;
  const Matrix<Scalar> s = filled<Scalar>(obs, batch, 0.1),
                       s_next = filled<Scalar>(obs, batch, 0.2);
  Matrix<Scalar> sa(obs + act, batch), dq(1, batch), dsa;
  Vector<Scalar> ga(actor_shape.parameter_count()), g1(critic_shape.parameter_count()),
      g2(critic_shape.parameter_count()), scratch(critic_shape.parameter_count());
  const auto one_update = [&] {
    // Critic targets.
    const auto& next = forward(actor, s_next, ta);
    sa.topRows(obs) = s_next;
    sa.bottomRows(act) = next.topRows(act).array().tanh().matrix();
    forward(t1, sa, tt1);
    forward(t2, sa, tt2);
    const Matrix<Scalar> y = tt1.output().cwiseMin(tt2.output());
    // Critic regression.
    sa.topRows(obs) = s;
    g1.setZero();
    g2.setZero();
    dq = forward(q1, sa, tq1) - y;
    backward(q1, tq1, dq, g1);
    dq = forward(q2, sa, tq2) - y;
    backward(q2, tq2, dq, g2);
    q1_opt.step(q1.parameters, g1);
    q2_opt.step(q2.parameters, g2);
    // Actor through the critics' action gradient.
    const auto& out = forward(actor, s, ta);
    sa.bottomRows(act) = out.topRows(act).array().tanh().matrix();
    forward(q1, sa, tq1);
    forward(q2, sa, tq2);
    dq.setConstant(Scalar(-1) / static_cast<Scalar>(batch));
    scratch.setZero();
    backward(q1, tq1, dq, scratch, &dsa);
    Matrix<Scalar> dout = Matrix<Scalar>::Zero(2 * act, batch);
    dout.topRows(act) = dsa.bottomRows(act);
    backward(q2, tq2, dq, scratch, &dsa);
    dout.topRows(act) += dsa.bottomRows(act);
    ga.setZero();
    backward(actor, ta, dout, ga);
    actor_opt.step(actor.parameters, ga);
    soft_update(t1.parameters, q1.parameters, 0.02);
    soft_update(t2.parameters, q2.parameters, 0.02);
  };
  one_update();  // allocate the tapes
  // The update and the GEMM alternate in blocks of 0.25 CPU seconds, and each
  // side's best block counts: alternating exposes both sides to the same
  // load, and the best block is the one least disturbed by it.
  // The reference: the hidden layer's product, W (width x width) times a
  // batch (width x batch), repeated.
  Matrix<Scalar> ga_ = Matrix<Scalar>::Random(width, width),
                 gb_ = Matrix<Scalar>::Random(width, batch), gc_(width, batch);
  double best_update = 0, best_gemm = 0;
  const int blocks = std::max(2, static_cast<int>(seconds / 0.5));
  for (int block = 0; block < blocks; ++block) {
    long updates = 0;
    double start = ilgap::thread_cpu_seconds();
    do {
      one_update();
      ++updates;
    } while ((ilgap::thread_cpu_seconds() - start) < 0.25);
    best_update =
        std::max(best_update, static_cast<double>(updates) / (ilgap::thread_cpu_seconds() - start));
    long reps = 0;
    start = ilgap::thread_cpu_seconds();
    do {
      gc_.noalias() = ga_ * gb_;
      ga_(0, 0) += gc_(0, 0) * Scalar(1e-30);
      ++reps;
    } while ((ilgap::thread_cpu_seconds() - start) < 0.25);
    best_gemm = std::max(best_gemm, 2.0 * width * width * batch * static_cast<double>(reps) /
                                        (ilgap::thread_cpu_seconds() - start));
  }
  // FLOPs: forward = 1, backward with input gradient = 2 forwards' worth.
  const double actor_f = forward_flops_per_sample(actor_shape) * batch,
               critic_f = forward_flops_per_sample(critic_shape) * batch;
  const double flops = actor_f * (1 + 1 + 2) + critic_f * (2 + 2 * 3 + 2 * 3);
  const double rate = best_update;
  const double gemm = best_gemm;
  return {{"width", width},
          {"depth", depth},
          {"batch", batch},
          {"obs", obs},
          {"act", act},
          {"precision", sizeof(Scalar) == 4 ? "float32" : "float64"},
          {"updates_per_second", rate},
          {"flops_per_update", flops},
          {"update_gflops", rate * flops * 1e-9},
          {"gemm_gflops", gemm * 1e-9},
          {"fraction_of_gemm", rate * flops / gemm}};
}

// Bare env.step rate in CPU time: uniform random actions, resets outside the
// timed region.
double bare_steps_per_second(const ilgap::walkers::EnvironmentFactory& env, long long steps) {
  auto e = env.make();
  ilgap::Rng rng(1);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::VectorXd action(env.act_dim());
  e->reset(rng);
  double timed = 0;
  for (long long i = 0; i < steps; ++i) {
    for (Eigen::Index k = 0; k < action.size(); ++k) action[k] = uniform(rng);
    const double t0 = ilgap::thread_cpu_seconds();
    const auto r = e->step(action, rng);
    timed += ilgap::thread_cpu_seconds() - t0;
    if (r.terminated || r.truncated || r.diverged) e->reset(rng);
  }
  return static_cast<double>(steps) / timed;
}

nlohmann::json sac_bench(const std::string& env_name, const ilgap::walkers::SacConfig& config) {
  namespace w = ilgap::walkers;
  const w::Task task = w::parse_task(env_name);
  const w::WalkerModel model(task);
  const w::MujocoWalker env(model, w::EnvOptions{});
  const auto result = w::train_sac(env, config, [](const w::SacPoint& p) {
    std::cout << nlohmann::json{{"env_steps", p.env_steps},
                                {"updates", p.updates},
                                {"eval_return", p.eval_return},
                                {"alpha", p.alpha},
                                {"seconds", p.seconds}}
                     .dump()
              << std::endl;
  });
  const auto steps = static_cast<double>(result.env_steps);
  const double in_training = steps / result.env_seconds;
  const double bare = bare_steps_per_second(env, std::min<long long>(result.env_steps, 50000));
  const double updates =
      static_cast<double>(result.updates) / std::max(result.update_seconds, 1e-9);
  const MlpShape actor = mlp_shape(env.obs_dim(), config.width, config.depth, 2 * env.act_dim());
  const MlpShape critic = mlp_shape(env.obs_dim() + env.act_dim(), config.width, config.depth, 1);
  // Per update: actor forward on s and s' and backward (2); target critics
  // forward (2); critics forward + backward (2 x 3); critics forward +
  // backward with input gradients for the actor (2 x 3).
  const double flops =
      config.batch * (forward_flops_per_sample(actor) * 4 + forward_flops_per_sample(critic) * 14);
  const double gemm = gemm_flops_per_second<float>(config.width, config.batch, 2.0);
  return {
      {"env", env_name},
      {"env_steps", result.env_steps},
      {"updates", result.updates},
      {"env_seconds", result.env_seconds},
      {"update_seconds", result.update_seconds},
      {"env_steps_per_second_in_training", in_training},
      {"bare_env_steps_per_second", bare},
      {"fraction_of_bare", in_training / bare},
      {"updates_per_second", updates},
      {"update_gflops", updates * flops * 1e-9},
      {"gemm_gflops", gemm * 1e-9},
      {"fraction_of_gemm", updates * flops / gemm},
      {"cpu_seconds_per_100k_steps", (result.env_seconds + result.update_seconds) * 1e5 / steps},
      {"final_eval_return", result.curve.empty() ? 0.0 : result.curve.back().eval_return}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Dense-network throughput against a plain GEMM"};
  int width = 256, depth = 2, batch = 256, obs = 17, act = 6;
  double seconds = 3;
  bool use_double = false;
  auto* update = app.add_subcommand("update", "one SAC-sized update (twin critics)");
  update->add_option("--width", width);
  update->add_option("--depth", depth);
  update->add_option("--batch", batch);
  update->add_option("--obs", obs);
  update->add_option("--act", act);
  update->add_option("--seconds", seconds);
  update->add_flag("--double", use_double);
  ilgap::walkers::SacConfig sac_config;
  sac_config.eval_every = 0;
  std::string env_name = "hopper";
  auto* sac = app.add_subcommand("sac", "SAC in a MuJoCo task: steps/s and updates/s");
  sac->add_option("--env", env_name);
  sac->add_option("--steps", sac_config.total_steps);
  sac->add_option("--learning-starts", sac_config.learning_starts);
  sac->add_option("--eval-every", sac_config.eval_every);
  sac->add_option("--eval-episodes", sac_config.eval_episodes);
  sac->add_option("--threads", sac_config.threads);
  sac->add_option("--seed", sac_config.seed);
  sac->add_option("--width", sac_config.width);
  sac->add_option("--train-freq", sac_config.train_freq);
  sac->add_option("--gradient-steps", sac_config.gradient_steps);
  sac->add_option("--gamma", sac_config.gamma);
  sac->add_option("--tau", sac_config.tau);
  sac->add_option("--learning-rate", sac_config.learning_rate);
  bool constant_rate = false;
  sac->add_flag("--constant-rate", constant_rate, "No linear decay of the learning rate");
  app.require_subcommand(1);
  CLI11_PARSE(app, argc, argv);
  if (sac->parsed()) {
    sac_config.linear_schedule = !constant_rate;
    std::cout << sac_bench(env_name, sac_config).dump() << "\n";
    return 0;
  }
  const auto result = use_double ? update_bench<double>(width, depth, batch, obs, act, seconds)
                                 : update_bench<float>(width, depth, batch, obs, act, seconds);
  std::cout << result.dump() << "\n";
}
