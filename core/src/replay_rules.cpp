#include "ilgap/replay_rules.hpp"

#include <cmath>
#include <string>

#include "ilgap/errors.hpp"

namespace ilgap {

double sigmoid(double x) {
  return x >= 0 ? 1.0 / (1.0 + std::exp(-x)) : std::exp(x) / (1.0 + std::exp(x));
}

double membership(double distance, OracleParams params) {
  return sigmoid((params.mu - distance) / params.beta);
}

std::string_view prefix_rule_name(PrefixRule rule) {
  return rule == PrefixRule::product ? "product" : "average";
}

PrefixRule parse_prefix_rule(std::string_view name) {
  if (name == "product") return PrefixRule::product;
  if (name == "average" || name == "running-average") return PrefixRule::running_average;
  throw InputError("unknown prefix rule '" + std::string(name) + "' (product, average)");
}

Eigen::VectorXd soft_prefix_weights(const Eigen::VectorXd& distances, OracleParams params,
                                    PrefixRule rule) {
  Eigen::VectorXd p(distances.size());
  double product = 1.0, sum = 0.0;
  for (Eigen::Index t = 0; t < distances.size(); ++t) {
    if (rule == PrefixRule::product) {
      product *= membership(distances[t], params);
      p[t] = product;
    } else {
      sum += distances[t];
      p[t] = membership(sum / static_cast<double>(t + 1), params);
    }
  }
  return p;
}

std::string_view replay_target_name(ReplayTarget target) {
  return target == ReplayTarget::paper ? "paper" : "code";
}

ReplayTarget parse_replay_target(std::string_view name) {
  if (name == "paper") return ReplayTarget::paper;
  if (name == "code") return ReplayTarget::code;
  throw InputError("unknown replay target '" + std::string(name) + "' (paper, code)");
}

}  // namespace ilgap
