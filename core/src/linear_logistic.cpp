// BC by multiclass logistic regression, fitted with NLopt's L-BFGS
// (linear_estimators.hpp).
#include <algorithm>
#include <cmath>
#include <exception>

#include <fmt/format.h>
#include <nlopt.hpp>

#include "ilgap/errors.hpp"
#include "ilgap/linear_estimators.hpp"

namespace ilgap {

LogisticLoss::LogisticLoss(const LinearMDP& mdp, const std::vector<LabelledState>& examples,
                           double ridge)
    : actions_(mdp.actions()), ridge_(ridge) {
  if (examples.empty())
    throw InputError(fmt::format("logistic BC on {}: no labelled states to fit", mdp.name()));
  if (!(ridge > 0.0))
    throw InputError(fmt::format("logistic BC on {}: ridge {} is not positive", mdp.name(), ridge));
  features_.resize(static_cast<Eigen::Index>(examples.size()) * actions_, mdp.dimension());
  for (std::size_t i = 0; i < examples.size(); ++i) {
    const auto& e = examples[i];
    for (int a = 0; a < actions_; ++a)
      features_.row(static_cast<Eigen::Index>(i) * actions_ + a) =
          mdp.feature(e.t, e.state, a).transpose();
    labels_.push_back(e.action);
  }
}

double LogisticLoss::operator()(const Eigen::VectorXd& theta, Eigen::VectorXd* gradient) const {
  const Eigen::VectorXd scores = features_ * theta;
  const int n = static_cast<int>(labels_.size());
  Eigen::VectorXd weights(scores.size());  // p_ia − 1[a = a_i], for the gradient
  double loss = 0.0;
  for (int i = 0; i < n; ++i) {
    const auto z = scores.segment(static_cast<Eigen::Index>(i) * actions_, actions_);
    const double top = z.maxCoeff();  // log-sum-exp without overflow
    const Eigen::ArrayXd e = (z.array() - top).exp();
    const double total = e.sum();
    loss += top + std::log(total) - z(labels_[static_cast<std::size_t>(i)]);
    auto w = weights.segment(static_cast<Eigen::Index>(i) * actions_, actions_);
    w = e.matrix() / total;
    w(labels_[static_cast<std::size_t>(i)]) -= 1.0;
  }
  if (gradient) *gradient = (features_.transpose() * weights + ridge_ * theta) / n;
  return (loss + 0.5 * ridge_ * theta.squaredNorm()) / n;
}

namespace {

struct Fit {
  const LogisticLoss* loss;
  std::exception_ptr error;
};

double nlopt_objective(unsigned d, const double* x, double* gradient, void* data) {
  auto& fit = *static_cast<Fit*>(data);
  try {
    const Eigen::Map<const Eigen::VectorXd> theta(x, d);
    if (!gradient) return (*fit.loss)(theta, nullptr);
    Eigen::VectorXd g;
    const double value = (*fit.loss)(theta, &g);
    Eigen::Map<Eigen::VectorXd>(gradient, d) = g;
    return value;
  } catch (...) {
    fit.error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

}  // namespace

LinearClassifier logistic_classifier(const LinearMDP& mdp,
                                     const std::vector<LabelledState>& examples, double ridge) {
  const LogisticLoss loss(mdp, examples, ridge);
  const int d = mdp.dimension();
  Fit fit{&loss, nullptr};
  nlopt::opt optimiser(nlopt::LD_LBFGS, static_cast<unsigned>(d));
  optimiser.set_min_objective(nlopt_objective, &fit);
  optimiser.set_ftol_rel(1e-12);
  optimiser.set_xtol_rel(1e-10);
  optimiser.set_maxeval(10000);
  std::vector<double> x(static_cast<std::size_t>(d), 0.0);  // θ = 0: the uniform policy
  double value = 0.0;
  try {
    optimiser.optimize(x, value);
  } catch (const nlopt::roundoff_limited&) {
    // L-BFGS near the optimum: the last point stands (the objective is strictly convex).
  } catch (const nlopt::forced_stop&) {
  } catch (const std::exception& e) {
    throw SolverError(fmt::format("logistic BC on {}: NLopt failed: {}", mdp.name(), e.what()));
  }
  if (fit.error) std::rethrow_exception(fit.error);
  const Eigen::VectorXd theta = Eigen::Map<const Eigen::VectorXd>(x.data(), d);
  if (!theta.allFinite())
    throw SolverError(fmt::format("logistic BC on {}: NLopt returned a non-finite θ", mdp.name()));
  LinearClassifier classifier;
  classifier.examples = static_cast<int>(examples.size());
  const double norm = theta.norm(), box = theta.lpNorm<Eigen::Infinity>();
  if (norm == 0.0) {  // only when the labels carry no direction at all
    classifier.theta = theta;
    return classifier;
  }
  // The smallest training margin in the max-margin LP's normalisation ‖θ‖∞ = 1,
  // so that it can be set beside the LP's γ (which is its maximum).
  double margin = kInfinity;
  for (const auto& e : examples) {
    const Eigen::VectorXd chosen = mdp.feature(e.t, e.state, e.action);
    for (int other = 0; other < mdp.actions(); ++other)
      if (other != e.action)
        margin = std::min(margin, (chosen - mdp.feature(e.t, e.state, other)).dot(theta) / box);
  }
  classifier.margin = margin;
  classifier.theta = theta / norm;  // the unit sphere, like the max-margin θ̂
  return classifier;
}

}  // namespace ilgap
