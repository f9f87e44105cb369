#include "ilgap/walkers/oracles.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "ilgap/errors.hpp"

namespace ilgap::walkers {

std::string_view oracle_name(OracleKind kind) {
  switch (kind) {
    case OracleKind::exp:
      return "exp";
    case OracleKind::rnd:
      return "rnd";
    case OracleKind::var:
      return "var";
    case OracleKind::max:
      return "max";
  }
  return "?";
}

OracleKind parse_oracle(std::string_view name) {
  for (const OracleKind kind : kAllOracles)
    if (oracle_name(kind) == name) return kind;
  throw InputError("unknown oracle '" + std::string(name) + "' (exp, rnd, var, max)");
}

OracleParams paper_oracle_params(Task task, OracleKind kind) {
  // Table betamuparams: (beta, mu) per oracle.
  if (task == Task::walker2d) {
    switch (kind) {
      case OracleKind::exp:
        return {0.33, 0.1};
      case OracleKind::rnd:
        return {0.22, 0.1};
      case OracleKind::var:
        return {0.015, 0.01};
      case OracleKind::max:
        return {0.35, 0.1};
    }
  }
  switch (kind) {
    case OracleKind::exp:
      return {0.68, 0.8};
    case OracleKind::rnd:
      return {0.4, 0.25};
    case OracleKind::var:
      return {0.05, 0.08};
    case OracleKind::max:
      return {0.25, 0.1};
  }
  return {};
}

Regressor train_rnd(const BcEnsemble& ensemble, std::span<const Trajectory> d1,
                    const BcConfig& config, std::uint64_t seed) {
  if (d1.empty()) throw InputError("the RND regressor needs D1");
  const Eigen::MatrixXd states = stack_observations(d1);
  Eigen::MatrixXd targets(d1.front().actions.rows(), states.cols());
  for (Eigen::Index j = 0; j < states.cols(); ++j)
    targets.col(j) = ensemble.bc().predict(states.col(j));
  return fit_regressor(states, targets, config, seed);
}

double oracle_distance(OracleKind kind, const OracleModels& models, const Eigen::VectorXd& obs) {
  if (!models.ensemble || models.ensemble->members.empty())
    throw InputError("oracles need a BC ensemble");
  const auto& members = models.ensemble->members;
  switch (kind) {
    case OracleKind::exp:
      if (!models.expert) throw InputError("M_EXP needs the expert");
      return (members.front().predict(obs) - (*models.expert)(obs)).norm();
    case OracleKind::rnd:
      if (!models.rnd) throw InputError("M_RND needs the RND regressor");
      return (members.front().predict(obs) - models.rnd->predict(obs)).norm();
    case OracleKind::var:
    case OracleKind::max: {
      std::vector<Eigen::VectorXd> a;
      a.reserve(members.size());
      for (const auto& m : members) a.push_back(m.predict(obs));
      if (kind == OracleKind::var) {
        Eigen::VectorXd mean = Eigen::VectorXd::Zero(a.front().size());
        for (const auto& v : a) mean += v;
        mean /= static_cast<double>(a.size());
        double total = 0;
        for (const auto& v : a) total += (v - mean).squaredNorm();
        return total / static_cast<double>(a.size());
      }
      double largest = 0;
      for (std::size_t i = 0; i < a.size(); ++i)
        for (std::size_t j = i + 1; j < a.size(); ++j)
          largest = std::max(largest, (a[i] - a[j]).norm());
      return largest;
    }
  }
  return 0;
}

Eigen::VectorXd oracle_distances(OracleKind kind, const OracleModels& models,
                                 const Eigen::MatrixXd& observations) {
  Eigen::VectorXd d(observations.cols());
  for (Eigen::Index t = 0; t < observations.cols(); ++t)
    d[t] = oracle_distance(kind, models, observations.col(t));
  return d;
}

namespace {
double quantile(Eigen::VectorXd v, double q) {
  std::sort(v.data(), v.data() + v.size());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<Eigen::Index>(std::floor(pos));
  const auto hi = std::min<Eigen::Index>(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}
}  // namespace

OracleParams calibrate_to_exp(const Eigen::VectorXd& oracle_d, const Eigen::VectorXd& exp_d,
                              OracleParams exp_params) {
  if (oracle_d.size() < 2 || exp_d.size() < 2) throw InputError("calibration needs distances");
  const double iqr_o = quantile(oracle_d, 0.75) - quantile(oracle_d, 0.25);
  const double iqr_e = quantile(exp_d, 0.75) - quantile(exp_d, 0.25);
  const double scale = iqr_e > 0 && iqr_o > 0 ? iqr_o / iqr_e : 1.0;
  // d_o = med_o + scale (d_e - med_e)  =>  (mu_e - d_e)/beta_e = (mu_o - d_o)/beta_o.
  return {quantile(oracle_d, 0.5) + scale * (exp_params.mu - quantile(exp_d, 0.5)),
          scale * exp_params.beta};
}

OracleParams calibrate_on_demonstrations(const Eigen::VectorXd& heldout_distances,
                                         const OracleCalibration& rule) {
  if (heldout_distances.size() < 2)
    throw InputError("oracle calibration needs at least two held-out demonstration states");
  if (!(rule.quantile > 0 && rule.quantile < 1) || !(rule.beta_fraction > 0))
    throw InputError("oracle calibration: needs 0 < quantile < 1 and beta_fraction > 0");
  const double iqr = quantile(heldout_distances, 0.75) - quantile(heldout_distances, 0.25);
  const double mu = quantile(heldout_distances, rule.quantile);
  // A degenerate spread (every distance equal) would make M a step: keep it smooth.
  const double spread = iqr > 0 ? iqr : std::max(std::abs(mu), 1e-12);
  return {mu, rule.beta_fraction * spread};
}

}  // namespace ilgap::walkers
