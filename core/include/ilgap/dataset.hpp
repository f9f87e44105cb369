#pragma once
// Expert datasets: N trajectories of length H, states and actions per step.

#include <vector>

#include "ilgap/mdp.hpp"
#include "ilgap/occupancy.hpp"
#include "ilgap/rng.hpp"

namespace ilgap {

class Dataset {
 public:
  Dataset() = default;
  // states and actions hold N*H entries, trajectory-major.
  Dataset(int horizon, std::vector<int> states, std::vector<int> actions);
  int size() const { return horizon_ == 0 ? 0 : static_cast<int>(states_.size()) / horizon_; }
  int horizon() const { return horizon_; }
  int state(int trajectory, int t) const { return states_[index(trajectory, t)]; }
  int action(int trajectory, int t) const { return actions_[index(trajectory, t)]; }
  // Trajectories [begin, end) as a new dataset.
  Dataset slice(int begin, int end) const;
  bool operator==(const Dataset&) const = default;

 private:
  std::size_t index(int trajectory, int t) const {
    return static_cast<std::size_t>(trajectory) * static_cast<std::size_t>(horizon_) +
           static_cast<std::size_t>(t);
  }
  int horizon_ = 0;
  std::vector<int> states_, actions_;
};

// N expert rollouts: s_0 ~ ρ, a_t = π^E_t(s_t), s_{t+1} ~ P_t(·|s_t,a_t).
Dataset sample_dataset(const TabularMDP& mdp, int n, Rng& rng);

// Rollouts of a stochastic policy (used for the finite-N_rep replay estimate).
Dataset sample_rollouts(const TabularMDP& mdp, const Policy& policy, int n, Rng& rng);

// d^D_t(s,a) = (1/N) Σ_i 1{(s_t^i, a_t^i) = (s,a)}.
Occupancy empirical_occupancy(const TabularMDP& mdp, const Dataset& data);

// Throws InputError (naming trajectory, t and value) unless every state and
// action is in range, every action is the expert's, s_0 has ρ > 0 and every
// step has positive probability under P_t.
void check_dataset_fits(const TabularMDP& mdp, const Dataset& data);

}  // namespace ilgap
