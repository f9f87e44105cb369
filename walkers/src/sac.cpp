#include "ilgap/walkers/sac.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>
#include <random>

#include "ilgap/errors.hpp"
#include "ilgap/nn/adam.hpp"
#include "ilgap/ordered_pool.hpp"
#include "ilgap/rng.hpp"

namespace ilgap::walkers {

namespace {

using MatrixF = Eigen::MatrixXf;
using VectorF = Eigen::VectorXf;
using Clock = std::chrono::steady_clock;

// SB3's clamp of the actor's log standard deviation.
constexpr float kLogStdMin = -20, kLogStdMax = 2;

// Stream tags inside the training seed.
enum : std::uint64_t {
  kActorInit = 0xac70,
  kCriticInit = 0xc217,
  kExplore = 0xe8,
  kEpisodes = 0xe915,
  kBatches = 0xba7c,
  kNoise = 0x2015e,
  kEvaluation = 0xe7a1,
};

std::uint64_t sub_seed(std::uint64_t seed, std::uint64_t tag, std::uint64_t index = 0) {
  return mix_seed(seed, std::array<std::uint64_t, 2>{tag, index});
}

// log(1 - tanh(u)^2) = 2 (log 2 - u - softplus(-2u)), stable for large |u|.
float log_one_minus_tanh2(float u) {
  const float x = -2 * u;
  const float softplus = x > 0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x));
  return 2 * (std::numbers::ln2_v<float> - u - softplus);
}

struct ReplayBuffer {
  MatrixF obs, next_obs, act;
  VectorF reward, done;
  Eigen::Index size = 0, next = 0;

  ReplayBuffer(Eigen::Index capacity, int obs_dim, int act_dim)
      : obs(obs_dim, capacity),
        next_obs(obs_dim, capacity),
        act(act_dim, capacity),
        reward(capacity),
        done(capacity) {}
  void add(const Eigen::VectorXd& s, const Eigen::VectorXd& a, double r, const Eigen::VectorXd& s2,
           bool terminal) {
    obs.col(next) = s.cast<float>();
    act.col(next) = a.cast<float>();
    next_obs.col(next) = s2.cast<float>();
    reward[next] = static_cast<float>(r);
    done[next] = terminal ? 1.0f : 0.0f;
    next = (next + 1) % obs.cols();
    size = std::min(size + 1, obs.cols());
  }
};

// The squashed Gaussian's sample a = tanh(mu + sigma eps) and log pi(a | s)
// for the actor outputs `out` (mu; raw log sigma) and noise eps.
struct Squashed {
  MatrixF action, sigma_eps;                                   // a and sigma eps
  VectorF log_prob;                                            // per column
  Eigen::Array<bool, Eigen::Dynamic, Eigen::Dynamic> clamped;  // log sigma clamped
};

Squashed squash(const MatrixF& out, const MatrixF& eps, int act) {
  Squashed s;
  const auto b = out.cols();
  s.action.resize(act, b);
  s.sigma_eps.resize(act, b);
  s.log_prob.setZero(b);
  s.clamped.resize(act, b);
  const float half_log_2pi = 0.5f * std::log(2 * std::numbers::pi_v<float>);
  for (Eigen::Index j = 0; j < b; ++j)
    for (int k = 0; k < act; ++k) {
      const float raw = out(act + k, j);
      const float log_std = std::clamp(raw, kLogStdMin, kLogStdMax);
      s.clamped(k, j) = raw != log_std;
      const float se = std::exp(log_std) * eps(k, j);
      const float u = out(k, j) + se;
      s.sigma_eps(k, j) = se;
      s.action(k, j) = std::tanh(u);
      s.log_prob[j] +=
          -0.5f * eps(k, j) * eps(k, j) - log_std - half_log_2pi - log_one_minus_tanh2(u);
    }
  return s;
}

MatrixF normal_matrix(Eigen::Index rows, Eigen::Index cols, Rng& rng) {
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  MatrixF m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = gauss(rng);
  return m;
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

ContinuousPolicy deterministic_policy(const nn::Mlp<float>& actor) {
  auto shared = std::make_shared<const nn::Mlp<float>>(actor);
  const int act = actor.shape.outputs() / 2;
  return [shared, act](const Eigen::VectorXd& s) {
    const MatrixF out = (*shared)(s.cast<float>());
    return Eigen::VectorXd(out.topRows(act).array().tanh().matrix().cast<double>());
  };
}

ContinuousPolicy SacResult::policy() const { return deterministic_policy(actor); }

// The learner's whole state (train_sac is one call of learn).
struct SacLearner::State {
  SacConfig c;
  int obs, act;
  nn::MlpShape actor_shape, critic_shape;
  nn::Mlp<float> actor;
  std::array<nn::Mlp<float>, 2> q, q_target;
  nn::Adam<float> actor_opt;
  std::array<nn::Adam<float>, 2> q_opt;
  nn::Adam<float> alpha_opt;
  VectorF log_alpha;
  float target_entropy;
  ReplayBuffer buffer;
  Rng explore, batches, noise;
  long long steps = 0, updates = 0, episodes = 0;  // episodes begun
  double env_seconds = 0, update_seconds = 0;

  // Workspaces of the updates.
  nn::MlpTape<float> actor_tape, next_tape;
  std::array<nn::MlpTape<float>, 2> q_tape, target_tape;
  VectorF actor_grad;
  std::array<VectorF, 2> q_grad;
  std::array<MatrixF, 2> q_input_grad;
  MatrixF s, a, s2, x, x2;
  VectorF r, d;

  State(int obs_dim, int act_dim, const SacConfig& config)
      : c(config),
        obs(obs_dim),
        act(act_dim),
        actor_shape(nn::mlp_shape(obs, c.width, c.depth, 2 * act)),
        critic_shape(nn::mlp_shape(obs + act, c.width, c.depth, 1)),
        actor(nn::Mlp<float>::orthogonal(actor_shape, sub_seed(c.seed, kActorInit))),
        q{nn::Mlp<float>::orthogonal(critic_shape, sub_seed(c.seed, kCriticInit, 0)),
          nn::Mlp<float>::orthogonal(critic_shape, sub_seed(c.seed, kCriticInit, 1))},
        q_target(q),
        actor_opt(actor_shape.parameter_count(), adam_config()),
        q_opt{nn::Adam<float>(critic_shape.parameter_count(), adam_config()),
              nn::Adam<float>(critic_shape.parameter_count(), adam_config())},
        alpha_opt(1, adam_config()),
        log_alpha(VectorF::Constant(1, static_cast<float>(std::log(c.initial_alpha)))),
        target_entropy(-static_cast<float>(act)),
        buffer(static_cast<Eigen::Index>(std::min(c.buffer_size, c.total_steps)), obs, act),
        explore(sub_seed(c.seed, kExplore)),
        batches(sub_seed(c.seed, kBatches)),
        noise(sub_seed(c.seed, kNoise)),
        actor_grad(actor_shape.parameter_count()),
        q_grad{VectorF(critic_shape.parameter_count()), VectorF(critic_shape.parameter_count())},
        s(obs, c.batch),
        a(act, c.batch),
        s2(obs, c.batch),
        x(obs + act, c.batch),
        x2(obs + act, c.batch),
        r(c.batch),
        d(c.batch) {}

  nn::AdamConfig adam_config() const {
    return {.learning_rate = c.learning_rate, .optimistic = c.optimistic};
  }

  void update() {
    const int b = c.batch;
    const float inv_b = 1.0f / static_cast<float>(b);
    for (int j = 0; j < b; ++j) {
      const auto i =
          static_cast<Eigen::Index>(uniform01(batches) * static_cast<double>(buffer.size));
      s.col(j) = buffer.obs.col(i);
      a.col(j) = buffer.act.col(i);
      s2.col(j) = buffer.next_obs.col(i);
      r[j] = buffer.reward[i];
      d[j] = buffer.done[i];
    }
    // The actor's sample at s, and the temperature's step on it.
    const Squashed pi =
        squash(nn::forward(actor, s, actor_tape), normal_matrix(act, b, noise), act);
    VectorF alpha_grad(1);
    alpha_grad[0] = -(pi.log_prob.array() + target_entropy).mean();
    alpha_opt.step(log_alpha, alpha_grad);
    const float alpha = std::exp(log_alpha[0]);
    // Critic targets y = r + gamma (1 - d) (min_i Qbar_i(s', a') - alpha log pi(a' | s')).
    const Squashed next =
        squash(nn::forward(actor, s2, next_tape), normal_matrix(act, b, noise), act);
    x2.topRows(obs) = s2;
    x2.bottomRows(act) = next.action;
    x.topRows(obs) = s;
    x.bottomRows(act) = a;
    parallel_for(2, c.threads, [&](int i, int) {
      nn::forward(q_target[static_cast<std::size_t>(i)], x2,
                  target_tape[static_cast<std::size_t>(i)]);
    });
    const VectorF soft_value =
        (target_tape[0].output().cwiseMin(target_tape[1].output())).transpose() -
        alpha * next.log_prob;
    const VectorF y =
        r.array() + static_cast<float>(c.gamma) * (1 - d.array()) * soft_value.array();
    // Each critic on 1/2 mean (Q_i - y)^2.
    parallel_for(2, c.threads, [&](int i, int) {
      const auto k = static_cast<std::size_t>(i);
      const MatrixF dq = (nn::forward(q[k], x, q_tape[k]) - y.transpose()) * inv_b;
      q_grad[k].setZero();
      nn::backward(q[k], q_tape[k], dq, q_grad[k]);
      q_opt[k].step(q[k].parameters, q_grad[k]);
    });
    // The actor on mean(alpha log pi(a~ | s) - min_i Q_i(s, a~)), through the
    // updated critics' action gradient (reparameterised a~).
    x.bottomRows(act) = pi.action;
    parallel_for(2, c.threads, [&](int i, int) {
      nn::forward(q[static_cast<std::size_t>(i)], x, q_tape[static_cast<std::size_t>(i)]);
    });
    std::array<MatrixF, 2> dq{MatrixF::Zero(1, b), MatrixF::Zero(1, b)};
    for (int j = 0; j < b; ++j)
      dq[q_tape[1].output()(0, j) < q_tape[0].output()(0, j) ? 1 : 0](0, j) = -inv_b;
    parallel_for(2, c.threads, [&](int i, int) {
      const auto k = static_cast<std::size_t>(i);
      q_grad[k].setZero();  // discarded: the actor's loss does not train the critics
      nn::backward(q[k], q_tape[k], dq[k], q_grad[k], &q_input_grad[k]);
    });
    const MatrixF g = q_input_grad[0].bottomRows(act) + q_input_grad[1].bottomRows(act);
    MatrixF dout(2 * act, b);
    for (Eigen::Index j = 0; j < b; ++j)
      for (int k = 0; k < act; ++k) {
        const float ak = pi.action(k, j), se = pi.sigma_eps(k, j);
        const float dq_du = g(k, j) * (1 - ak * ak);
        // d log pi / d mu = 2 a, d log pi / d log sigma = -1 + 2 a sigma eps.
        dout(k, j) = dq_du + alpha * inv_b * 2 * ak;
        dout(act + k, j) =
            pi.clamped(k, j) ? 0.0f : dq_du * se + alpha * inv_b * (-1 + 2 * ak * se);
      }
    actor_grad.setZero();
    nn::backward(actor, actor_tape, dout, actor_grad);
    actor_opt.step(actor.parameters, actor_grad);
    for (std::size_t k = 0; k < 2; ++k)
      nn::soft_update(q_target[k].parameters, q[k].parameters, c.tau);
  }
};

SacLearner::SacLearner(int obs_dim, int act_dim, const SacConfig& c) {
  if (c.width < 1 || c.depth < 1 || c.train_freq < 1 || c.gradient_steps < 0 || c.batch < 1 ||
      c.total_steps < 1 || c.learning_starts < 0 || c.buffer_size < 1 || c.eval_every < 0 ||
      c.eval_episodes < 1 || !(c.gamma >= 0 && c.gamma <= 1) || !(c.tau > 0 && c.tau <= 1) ||
      !(c.learning_rate > 0) || !(c.initial_alpha > 0) || c.threads < 1)
    throw InputError("SAC: a configuration value is out of range (sac.hpp lists them)");
  state_ = std::make_unique<State>(obs_dim, act_dim, c);
}

SacLearner::~SacLearner() = default;
SacLearner::SacLearner(SacLearner&&) noexcept = default;
SacLearner& SacLearner::operator=(SacLearner&&) noexcept = default;

void SacLearner::learn(const EnvironmentFactory& env, long long steps,
                       const std::function<void(const SacPoint&)>& on_point) {
  State& st = *state_;
  const SacConfig& c = st.c;
  if (env.obs_dim() != st.obs || env.act_dim() != st.act)
    throw InputError("SAC: the environment's dimensions differ from the learner's");
  auto e = env.make();
  const auto next_episode = [&] {
    return Rng(
        episode_seed(sub_seed(c.seed, kEpisodes), static_cast<std::uint64_t>(st.episodes++)));
  };
  Rng episode_rng = next_episode();
  Eigen::VectorXd state = e->reset(episode_rng), action(st.act);
  const auto start = Clock::now();
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (const long long end = st.steps + steps; st.steps < end;) {
    const long long step = st.steps;
    const double t0 = thread_cpu_seconds();
    if (step < c.learning_starts) {
      for (int k = 0; k < st.act; ++k) action[k] = uniform(st.explore);
    } else {
      const MatrixF out = st.actor(state.cast<float>());
      action = squash(out, normal_matrix(st.act, 1, st.explore), st.act).action.cast<double>();
    }
    const StepResult res = e->step(action, episode_rng);
    const Eigen::VectorXd next_state = e->observation();
    const bool failed = res.terminated || res.diverged;
    st.buffer.add(state, action, res.reward, next_state, failed);
    if (failed || res.truncated) {
      episode_rng = next_episode();
      state = e->reset(episode_rng);
    } else {
      state = next_state;
    }
    st.env_seconds += thread_cpu_seconds() - t0;
    ++st.steps;
    if ((step + 1) % c.train_freq == 0 && step + 1 >= c.learning_starts) {
      const double t1 = thread_cpu_seconds();
      if (c.linear_schedule) {
        const double progress = static_cast<double>(step) / static_cast<double>(c.total_steps);
        const double lr = c.learning_rate * std::max(0.0, 1.0 - progress);
        st.actor_opt.set_learning_rate(lr);
        st.alpha_opt.set_learning_rate(lr);
        for (auto& o : st.q_opt) o.set_learning_rate(lr);
      }
      for (int u = 0; u < c.gradient_steps; ++u) st.update();
      st.updates += c.gradient_steps;
      st.update_seconds += thread_cpu_seconds() - t1;
    }
    if (c.eval_every > 0 && (step + 1) % c.eval_every == 0) {
      const auto episodes = rollout_batch(env, policy(), c.eval_episodes,
                                          sub_seed(c.seed, kEvaluation), c.threads, false);
      const SacPoint p{step + 1, st.updates, return_stats(episodes).mean, std::exp(st.log_alpha[0]),
                       seconds_since(start)};
      if (on_point) on_point(p);
    }
  }
}

const nn::Mlp<float>& SacLearner::actor() const { return state_->actor; }
ContinuousPolicy SacLearner::policy() const { return deterministic_policy(state_->actor); }
long long SacLearner::env_steps() const { return state_->steps; }
long long SacLearner::updates() const { return state_->updates; }
double SacLearner::env_seconds() const { return state_->env_seconds; }
double SacLearner::update_seconds() const { return state_->update_seconds; }

SacResult train_sac(const EnvironmentFactory& env, const SacConfig& config,
                    const std::function<void(const SacPoint&)>& on_point) {
  SacLearner learner(env.obs_dim(), env.act_dim(), config);
  SacResult result;
  learner.learn(env, config.total_steps, [&](const SacPoint& p) {
    result.curve.push_back(p);
    if (on_point) on_point(p);
  });
  result.actor = learner.actor();
  result.env_steps = learner.env_steps();
  result.updates = learner.updates();
  result.env_seconds = learner.env_seconds();
  result.update_seconds = learner.update_seconds();
  return result;
}

}  // namespace ilgap::walkers
