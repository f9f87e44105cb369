// The MuJoCo walkers in a build without MuJoCo (ILGAP_WITH_MUJOCO=OFF): the
// same interface, whose model cannot be loaded, so that every Hopper and
// Walker2d command stops at its first step with one line saying why (exit 2).
// Nothing past the WalkerModel constructor is reachable: no model, no
// environment.
#include <string>

#include "ilgap/errors.hpp"
#include "ilgap/walkers/mujoco_env.hpp"

namespace ilgap::walkers {
namespace {

[[noreturn]] void unavailable(Task task) {
  throw InputError(std::string(task_name(task)) +
                   ": this ilgap was built without MuJoCo (ILGAP_WITH_MUJOCO=OFF), so it has no "
                   "Hopper or Walker2d; install libmujoco-dev and libqhull-dev and reconfigure "
                   "with -DILGAP_WITH_MUJOCO=ON (the compass walker needs no MuJoCo)");
}

}  // namespace

void ModelDeleter::operator()(mjModel_*) const {}
void DataDeleter::operator()(mjData_*) const {}

WalkerModel::WalkerModel(Task task, const std::filesystem::path&) : task_(task) {
  unavailable(task);
}
double WalkerModel::timestep() const { unavailable(task_); }

WalkerEnv::WalkerEnv(const WalkerModel& model, EnvOptions options)
    : model_(&model), options_(options) {
  unavailable(model.task());
}
Eigen::VectorXd WalkerEnv::reset(Rng&) { unavailable(model_->task()); }
StepResult WalkerEnv::step(const Eigen::VectorXd&, Rng&) { unavailable(model_->task()); }
void WalkerEnv::set_state(std::span<const double>, std::span<const double>) {
  unavailable(model_->task());
}
Eigen::VectorXd WalkerEnv::observation() const { unavailable(model_->task()); }
std::span<const double> WalkerEnv::qpos() const { unavailable(model_->task()); }
std::span<const double> WalkerEnv::qvel() const { unavailable(model_->task()); }

std::unique_ptr<Environment> MujocoWalker::make() const { unavailable(model_->task()); }

StepTiming time_env_step(const WalkerModel& model, int, std::uint64_t) {
  unavailable(model.task());
}

}  // namespace ilgap::walkers
