// The membership-oracle lemma of Section "Bound with parametric function
// approximation under Lipschitzness" (eq. memdef): pure Eigen, no core types.
#include <limits>

#include <rapidcheck/catch.h>

#include "checks.hpp"
#include "generators.hpp"

using namespace ilgap::prop;

namespace {

// Linear scorers f_θ(s, a) = <θ, φ(s, a)> with ||φ(s, a)||_2 ≤ 1 on `states`
// states and `actions` actions: |f_θ − f_θ'| ≤ ||θ − θ'||_2, so L = 1.
struct LinearClassification {
  int dimension = 0, states = 0, actions = 0;
  std::vector<Eigen::VectorXd> features;  // φ(s, a) at s * actions + a
  Eigen::VectorXd theta_star, theta_hat;
  double epsilon = 0.0;  // the oracle's guarantee ||θ̂ − θ*||_2 ≤ ε
  const Eigen::VectorXd& phi(int s, int a) const {
    return features[static_cast<std::size_t>(s * actions + a)];
  }
};

std::ostream& operator<<(std::ostream& os, const LinearClassification& c) {
  os << "{d=" << c.dimension << " S=" << c.states << " A=" << c.actions << " eps=" << c.epsilon
     << " theta*=[" << c.theta_star.transpose() << "] theta^=[" << c.theta_hat.transpose()
     << "] phi:";
  for (int s = 0; s < c.states; ++s)
    for (int a = 0; a < c.actions; ++a)
      os << " (" << s << "," << a << ")=[" << c.phi(s, a).transpose() << "]";
  return os << '}';
}

rc::Gen<LinearClassification> linear_classification() {
  return rc::gen::exec([] {
    LinearClassification c;
    c.dimension = *rc::gen::inRange(1, 5);
    c.states = *rc::gen::inRange(1, 9);
    c.actions = *rc::gen::inRange(2, 6);
    for (int k = 0; k < c.states * c.actions; ++k)
      c.features.push_back(pick_ball_vector(c.dimension));
    c.theta_star = pick_ball_vector(c.dimension);
    c.epsilon = *unit_interval() / 2.0;
    // θ̂ = θ* + ε·u with u in the unit ball: the oracle's event of Assumption A:class.
    c.theta_hat = c.theta_star + c.epsilon * pick_ball_vector(c.dimension);
    return c;
  });
}

// argmax_a f_θ(s, a), ties to the smallest action, and the margin
// f_θ(s, â) − max_{a ≠ â} f_θ(s, a).
struct Classified {
  int action = 0;
  double margin = 0.0;
};

Classified classify(const LinearClassification& c, const Eigen::VectorXd& theta, int s) {
  Classified out;
  double best = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < c.actions; ++a)
    if (const double score = theta.dot(c.phi(s, a)); score > best) {
      best = score;
      out.action = a;
    }
  double runner_up = -std::numeric_limits<double>::infinity();
  for (int a = 0; a < c.actions; ++a)
    if (a != out.action) runner_up = std::max(runner_up, theta.dot(c.phi(s, a)));
  out.margin = best - runner_up;
  return out;
}

}  // namespace

// Lemma (membership oracle, eq. memdef): with L-Lipschitz scorers and
// ||θ̂ − θ*||_2 ≤ ε, every state where θ̂'s margin is ≥ 2Lε is classified by θ̂
// as by θ*. The proof gives f_θ*(s, â) ≥ f_θ*(s, a') for all a', i.e. â is *a*
// maximiser of f_θ*; at margin exactly 2Lε θ* may tie, and "classified as by
// θ*" then depends on θ*'s tie-break. So: margin ≥ 2Lε ⟹ â maximises f_θ*
// (to rounding), and margin > 2Lε ⟹ argmax f_θ* = â.
TEST_CASE("membership-oracle lemma: a theta^ margin >= 2 L eps implies the same action as theta*",
          "[property][parametric]") {
  rc::prop("linear scorers, L = 1", [] {
    const LinearClassification c = *linear_classification();
    constexpr double kRounding = 1e-12;
    for (int s = 0; s < c.states; ++s) {
      const Classified hat = classify(c, c.theta_hat, s);
      if (hat.margin < 2.0 * c.epsilon - kRounding) continue;  // M(s) = 0: no claim
      RC_LOG() << "state " << s << ", margin " << hat.margin << "\n";
      const double chosen = c.theta_star.dot(c.phi(s, hat.action));
      for (int a = 0; a < c.actions; ++a)
        ILGAP_RC_LE(c.theta_star.dot(c.phi(s, a)), chosen, 2 * kRounding);
      if (hat.margin > 2.0 * c.epsilon + kRounding)
        RC_ASSERT(classify(c, c.theta_star, s).action == hat.action);
    }
  });
}
