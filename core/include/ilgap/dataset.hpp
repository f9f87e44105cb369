#pragma once
// Expert datasets: N trajectories of length H, states and actions per step.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "ilgap/mdp.hpp"
#include "ilgap/occupancy.hpp"
#include "ilgap/rng.hpp"

namespace ilgap {

// Immutable; copies and slices share one storage, so splitting a dataset (RE's
// D1 and D2) costs no copy of its steps.
class Dataset {
 public:
  Dataset() = default;
  // states and actions hold N*H entries, trajectory-major.
  Dataset(int horizon, std::vector<int> states, std::vector<int> actions);
  int size() const { return size_; }
  int horizon() const { return horizon_; }
  int state(int trajectory, int t) const { return steps_->states[index(trajectory, t)]; }
  int action(int trajectory, int t) const { return steps_->actions[index(trajectory, t)]; }
  // Trajectories [begin, end) as a dataset sharing this one's storage.
  Dataset slice(int begin, int end) const;
  // Same horizon and the same steps.
  bool operator==(const Dataset& other) const;

 private:
  struct Steps {
    std::vector<int> states, actions;
  };
  std::size_t index(int trajectory, int t) const {
    return static_cast<std::size_t>(first_ + trajectory) * static_cast<std::size_t>(horizon_) +
           static_cast<std::size_t>(t);
  }
  int horizon_ = 0, first_ = 0, size_ = 0;
  std::shared_ptr<const Steps> steps_;
};

// The name of an instance's random streams, "<name>/S=<S>/A=<A>": a sweep's
// trial k draws its dataset from trial_seed(seed, stream_key(mdp), N, H, k)
// (docs/conventions.md, "Randomness"), and so does `ilgap sample --trial k`.
std::string stream_key(const TabularMDP& mdp);

// N expert rollouts: s_0 ~ ρ, a_t = π^E_t(s_t), s_{t+1} ~ P_t(·|s_t,a_t).
Dataset sample_dataset(const TabularMDP& mdp, int n, Rng& rng);
// require_memory_fits for the N x H steps (a state and an action each) of a
// dataset or of N rollouts; `what` names the count ("--n", "replay").
void require_dataset_fits(std::string_view what, double n, double horizon);

// Rollouts of a stochastic policy (used for the finite-N_rep replay estimate).
Dataset sample_rollouts(const TabularMDP& mdp, const Policy& policy, int n, Rng& rng);

// d^D_t(s,a) = (1/N) Σ_i 1{(s_t^i, a_t^i) = (s,a)}.
Occupancy empirical_occupancy(const TabularMDP& mdp, const Dataset& data);

// Throws InputError (naming trajectory, t and value) unless every state and
// action is in range, every action is the expert's, s_0 has ρ > 0 and every
// step has positive probability under P_t.
void check_dataset_fits(const TabularMDP& mdp, const Dataset& data);

}  // namespace ilgap
