// MuJoCo simulation of the Hopper and Walker2d tasks (target ilgap_mujoco_walkers).
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <mutex>
#include <random>
#include <string>

#include "ilgap/errors.hpp"
#include "ilgap/walkers/mujoco_env.hpp"

namespace ilgap::walkers {

namespace {

// MuJoCo's default handlers print and append to MUJOCO_LOG.TXT in the working
// directory (and exit on an error). ilgap reads an unstable simulation from
// mjData's warning counters instead (WalkerEnv::step), and turns an error into
// the one exit path.
void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = [](const char*) {};
    mju_user_error = [](const char* message) {
      throw SolverError(std::string("MuJoCo: ") + message);
    };
  });
}

// MuJoCo found NaN, infinity or a huge value in the state and reset it.
bool diverged(const mjData* d) {
  return d->warning[mjWARN_BADQPOS].number + d->warning[mjWARN_BADQVEL].number +
             d->warning[mjWARN_BADQACC].number >
         0;
}

}  // namespace

void ModelDeleter::operator()(mjModel_* model) const { mj_deleteModel(model); }
void DataDeleter::operator()(mjData_* data) const { mj_deleteData(data); }

WalkerModel::WalkerModel(Task task, const std::filesystem::path& mjcf) : task_(task), path_(mjcf) {
  install_mujoco_handlers();
  std::array<char, 1000> error{};
  model_.reset(mj_loadXML(mjcf.c_str(), nullptr, error.data(), static_cast<int>(error.size())));
  if (!model_) throw InputError("cannot load MJCF " + mjcf.string() + ": " + error.data());
  const TaskSpec& s = spec();
  if (model_->nq != s.nq || model_->nv != s.nv || model_->nu != s.act_dim)
    throw InputError("MJCF " + mjcf.string() + " does not have the dimensions of " +
                     std::string(task_name(task)));
}

double WalkerModel::timestep() const { return model_->opt.timestep; }

WalkerEnv::WalkerEnv(const WalkerModel& model, EnvOptions options)
    : model_(&model), options_(options), data_(mj_makeData(model.raw())) {
  if (!data_) throw InputError("mj_makeData failed");
  if (options_.frame_skip < 1 || options_.max_steps < 1)
    throw InputError("frame_skip and max_steps must be positive");
  dt_ = model.timestep() * options_.frame_skip;
}

Eigen::VectorXd WalkerEnv::reset(Rng& rng) {
  const mjModel* m = model_->raw();
  mjData* d = data_.get();
  mj_resetData(m, d);
  const double c = options_.reset_noise;
  for (int i = 0; i < m->nq; ++i) d->qpos[i] = m->qpos0[i] + c * (2 * uniform01(rng) - 1);
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = c * (2 * uniform01(rng) - 1);
  if (options_.init_velocity_sigma > 0) {
    std::normal_distribution<double> shift(0.0, options_.init_velocity_sigma);
    for (int i = 0; i < m->nv; ++i) d->qvel[i] += shift(rng);
  }
  mj_forward(m, d);
  steps_ = 0;
  return observation();
}

StepResult WalkerEnv::step(const Eigen::VectorXd& action, Rng& rng) {
  const mjModel* m = model_->raw();
  mjData* d = data_.get();
  std::array<double, 8> applied{};
  const auto nu = static_cast<std::size_t>(m->nu);
  std::normal_distribution<double> noise(0.0, options_.action_noise_sigma);
  const bool noisy = options_.action_noise_sigma > 0;
  const double shared = noisy && options_.scalar_action_noise ? noise(rng) : 0.0;
  for (std::size_t i = 0; i < nu; ++i) {
    double a = action[static_cast<Eigen::Index>(i)];
    if (noisy) a += options_.scalar_action_noise ? shared : noise(rng);
    applied[i] = std::clamp(a, -1.0, 1.0);
    d->ctrl[i] = applied[i];
  }
  const double x_before = d->qpos[0];
  for (int k = 0; k < options_.frame_skip; ++k) mj_step(m, d);
  ++steps_;
  StepResult result;
  if (diverged(d)) {
    // MuJoCo has put the state back to its initial one: the episode ends as
    // a failure here, and this step earns nothing.
    result.terminated = result.diverged = true;
    return result;
  }
  result.reward = step_reward(x_before, d->qpos[0], dt_, std::span(applied.data(), nu), options_);
  result.terminated = !is_healthy(model_->task(), qpos(), qvel());
  result.truncated = !result.terminated && steps_ >= options_.max_steps;
  return result;
}

void WalkerEnv::set_state(std::span<const double> qpos_in, std::span<const double> qvel_in) {
  const mjModel* m = model_->raw();
  if (qpos_in.size() != static_cast<std::size_t>(m->nq) ||
      qvel_in.size() != static_cast<std::size_t>(m->nv))
    throw InputError("set_state: wrong state size");
  std::copy(qpos_in.begin(), qpos_in.end(), data_->qpos);
  std::copy(qvel_in.begin(), qvel_in.end(), data_->qvel);
  mj_forward(m, data_.get());
}

Eigen::VectorXd WalkerEnv::observation() const {
  return make_observation(model_->task(), qpos(), qvel());
}

std::span<const double> WalkerEnv::qpos() const {
  return {data_->qpos, static_cast<std::size_t>(model_->raw()->nq)};
}
std::span<const double> WalkerEnv::qvel() const {
  return {data_->qvel, static_cast<std::size_t>(model_->raw()->nv)};
}

std::unique_ptr<Environment> MujocoWalker::make() const {
  return std::make_unique<WalkerEnv>(*model_, options_);
}

StepTiming time_env_step(const WalkerModel& model, int steps, std::uint64_t seed) {
  using clock = std::chrono::steady_clock;
  const EnvOptions options;
  const Eigen::VectorXd action = Eigen::VectorXd::Constant(model.act_dim(), 0.1);
  const mjModel* m = model.raw();

  WalkerEnv env(model, options);
  Rng env_rng(seed);
  int env_episode_steps = 0;
  env.reset(env_rng);

  // The bare loop starts its episodes from the states WalkerEnv::reset draws
  // with the same seed, so both loops integrate identical trajectories.
  WalkerEnv starts(model, options);
  Rng raw_rng(seed);
  std::unique_ptr<mjData_, DataDeleter> data(mj_makeData(m));
  mjData* d = data.get();
  int raw_episode_steps = 0;
  const auto raw_reset = [&] {
    starts.reset(raw_rng);
    mj_resetData(m, d);
    std::copy(starts.qpos().begin(), starts.qpos().end(), d->qpos);
    std::copy(starts.qvel().begin(), starts.qvel().end(), d->qvel);
    mj_forward(m, d);
    raw_episode_steps = 0;
  };
  raw_reset();

  constexpr int kBlock = 500;
  clock::duration env_time{}, raw_time{};
  for (int done = 0; done < steps; done += kBlock) {
    for (int i = 0; i < kBlock; ++i) {
      const auto start = clock::now();
      const StepResult result = env.step(action, env_rng);
      env_time += clock::now() - start;
      if (result.terminated || ++env_episode_steps >= options.max_steps) {
        env.reset(env_rng);
        env_episode_steps = 0;
      }
    }
    for (int i = 0; i < kBlock; ++i) {
      const auto start = clock::now();
      for (int u = 0; u < m->nu; ++u) d->ctrl[u] = action[u];
      for (int k = 0; k < options.frame_skip; ++k) mj_step(m, d);
      raw_time += clock::now() - start;
      if (!is_healthy(model.task(), {d->qpos, static_cast<std::size_t>(m->nq)},
                      {d->qvel, static_cast<std::size_t>(m->nv)}) ||
          ++raw_episode_steps >= options.max_steps)
        raw_reset();
    }
  }
  const int timed = (steps + kBlock - 1) / kBlock * kBlock;
  StepTiming timing;
  timing.env_steps_per_second = timed / std::chrono::duration<double>(env_time).count();
  timing.raw_steps_per_second = timed / std::chrono::duration<double>(raw_time).count();
  return timing;
}

}  // namespace ilgap::walkers
