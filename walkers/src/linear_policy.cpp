#include "ilgap/walkers/linear_policy.hpp"

#include <memory>

#include "ilgap/data_dir.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"

namespace ilgap::walkers {

LinearPolicy LinearPolicy::zeros(int obs_dim, int act_dim) {
  return {Eigen::VectorXd::Zero(obs_dim), Eigen::VectorXd::Ones(obs_dim),
          Eigen::MatrixXd::Zero(act_dim, obs_dim)};
}

Eigen::VectorXd LinearPolicy::act(const Eigen::VectorXd& obs) const {
  return (weights * (obs - mean).cwiseQuotient(stddev)).cwiseMax(-1.0).cwiseMin(1.0);
}

ContinuousPolicy LinearPolicy::as_policy() const {
  auto shared = std::make_shared<const LinearPolicy>(*this);
  return [shared](const Eigen::VectorXd& obs) { return shared->act(obs); };
}

nlohmann::json to_json(const LinearPolicy& policy, Task task, const nlohmann::json& metadata) {
  nlohmann::json weights = nlohmann::json::array();
  for (Eigen::Index r = 0; r < policy.weights.rows(); ++r) {
    std::vector<double> row(static_cast<std::size_t>(policy.weights.cols()));
    for (Eigen::Index c = 0; c < policy.weights.cols(); ++c)
      row[static_cast<std::size_t>(c)] = policy.weights(r, c);
    weights.push_back(row);
  }
  return {
      {"format", "ilgap-linear-policy-1"},
      {"task", task_name(task)},
      {"mean", std::vector<double>(policy.mean.data(), policy.mean.data() + policy.mean.size())},
      {"std",
       std::vector<double>(policy.stddev.data(), policy.stddev.data() + policy.stddev.size())},
      {"weights", weights},
      {"metadata", metadata}};
}

LinearPolicy linear_policy_from_json(const nlohmann::json& j, Task task) {
  const TaskSpec& spec = task_spec(task);
  if (j.value("format", "") != "ilgap-linear-policy-1")
    throw InputError("not an ilgap-linear-policy-1 file");
  if (j.at("task").get<std::string>() != task_name(task))
    throw InputError("policy is for task " + j.at("task").get<std::string>());
  const auto mean = j.at("mean").get<std::vector<double>>();
  const auto stddev = j.at("std").get<std::vector<double>>();
  const auto rows = j.at("weights").get<std::vector<std::vector<double>>>();
  const auto n = static_cast<std::size_t>(spec.obs_dim);
  if (mean.size() != n || stddev.size() != n ||
      rows.size() != static_cast<std::size_t>(spec.act_dim))
    throw InputError("policy dimensions do not match the task");
  LinearPolicy p = LinearPolicy::zeros(spec.obs_dim, spec.act_dim);
  for (std::size_t i = 0; i < n; ++i) {
    p.mean[static_cast<Eigen::Index>(i)] = mean[i];
    if (!(stddev[i] > 0)) throw InputError("policy std must be positive");
    p.stddev[static_cast<Eigen::Index>(i)] = stddev[i];
  }
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r].size() != n) throw InputError("policy weight row has the wrong length");
    for (std::size_t c = 0; c < n; ++c)
      p.weights(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = rows[r][c];
  }
  return p;
}

LinearPolicy read_linear_policy(const std::filesystem::path& path, Task task) {
  const nlohmann::json document = read_json_file(path);
  try {
    return linear_policy_from_json(document, task);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + ": " + e.what());
  }
}

std::filesystem::path default_expert_path(Task task) {
  return walker_data_dir() / "experts" /
         (std::string(task_name(task)) + ".json");
}

}  // namespace ilgap::walkers
