#pragma once
// Membership tables M(t, s) ∈ [0, 1], the oracles of Algorithm 1.

#include <Eigen/Core>

namespace ilgap {

// Soft membership oracle M(t, s) ∈ [0, 1] (the paper's M(s, t)), an H x S
// table indexed time first like every other per-step table.
class Membership {
 public:
  Membership(int horizon, int states) : weights_(horizon, states) { weights_.setZero(); }
  double at(int t, int s) const { return weights_(t, s); }
  double& at(int t, int s) { return weights_(t, s); }
  int horizon() const { return static_cast<int>(weights_.rows()); }
  int states() const { return static_cast<int>(weights_.cols()); }

 private:
  Eigen::MatrixXd weights_;  // H x S
};

}  // namespace ilgap
