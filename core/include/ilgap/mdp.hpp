#pragma once
// Finite-horizon, non-stationary tabular MDPs with a deterministic expert.
// Time is 0-based: t = 0 .. H-1, transitions P_t exist for t = 0 .. H-2.

#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

namespace ilgap {

// One entry of the instance file's `transitions` lists: P_t(next | state, action).
struct TransitionEntry {
  int state = 0, action = 0, next_state = 0;
  double probability = 0.0;
};

// One entry of the instance file's `rewards` lists: r_t(state, action).
struct RewardEntry {
  int state = 0, action = 0;
  double reward = 0.0;
};

// The instance exactly as the JSON format spells it (docs/formats.md): each of
// `transitions`, `rewards` and `expert` holds either one list used at every
// step or one list per step. Nothing here is validated; build_mdp does that.
struct InstanceSpec {
  std::string name;
  int horizon = 0, states = 0, actions = 0;
  std::vector<double> initial;
  std::vector<std::vector<TransitionEntry>> transitions;  // 1 or H-1 lists
  std::vector<std::vector<RewardEntry>> rewards;          // 1 or H lists
  std::vector<std::vector<int>> expert;                   // 1 or H lists of S actions
  std::map<std::string, double> parameters;               // provenance, e.g. n, seed
};

struct Successor {
  int state;
  double probability;
};

// Sparse kernel of one step: the successors of every (s, a), in CSR layout.
class TransitionKernel {
 public:
  TransitionKernel(int states, int actions, const std::vector<TransitionEntry>& entries);
  std::span<const Successor> successors(int s, int a) const {
    const auto row = static_cast<std::size_t>(s * actions_ + a);
    return {successors_.data() + offsets_[row], successors_.data() + offsets_[row + 1]};
  }
  std::size_t nonzeros() const { return successors_.size(); }
  // The CSR arrays themselves, for passes that visit every row in order: row
  // s·A + a holds entries()[row_offsets()[row] .. row_offsets()[row + 1]).
  std::span<const std::size_t> row_offsets() const { return offsets_; }
  std::span<const Successor> entries() const { return successors_; }

 private:
  int actions_;
  std::vector<std::size_t> offsets_;  // S*A + 1
  std::vector<Successor> successors_;
};

// Per-step tables that may share one table across all steps (stationary parts
// of an instance cost one table, not H).
template <class Table>
class StepTables {
 public:
  StepTables() = default;
  StepTables(std::vector<Table> tables, int steps) : tables_(std::move(tables)), steps_(steps) {}
  const Table& at(int t) const { return tables_.size() == 1 ? tables_[0] : tables_[t]; }
  bool shared() const { return tables_.size() == 1; }
  int steps() const { return steps_; }
  const std::vector<Table>& tables() const { return tables_; }

 private:
  std::vector<Table> tables_;
  int steps_ = 0;
};

// An immutable, validated tabular MDP with its deterministic expert π^E.
class TabularMDP {
 public:
  const std::string& name() const { return name_; }
  int horizon() const { return horizon_; }
  int states() const { return states_; }
  int actions() const { return actions_; }
  const Eigen::VectorXd& initial() const { return initial_; }
  // P_t for t = 0 .. H-2.
  const TransitionKernel& transitions(int t) const { return transitions_.at(t); }
  // r_t as an S x A matrix, t = 0 .. H-1.
  const Eigen::MatrixXd& reward(int t) const { return rewards_.at(t); }
  int expert_action(int t, int s) const { return experts_.at(t)[static_cast<std::size_t>(s)]; }
  const std::map<std::string, double>& parameters() const { return parameters_; }

  const StepTables<TransitionKernel>& transition_tables() const { return transitions_; }
  const StepTables<Eigen::MatrixXd>& reward_tables() const { return rewards_; }
  const StepTables<std::vector<int>>& expert_tables() const { return experts_; }

 private:
  friend TabularMDP build_mdp(const InstanceSpec& spec);
  TabularMDP() = default;

  std::string name_;
  int horizon_ = 0, states_ = 0, actions_ = 0;
  Eigen::VectorXd initial_;
  StepTables<TransitionKernel> transitions_;
  StepTables<Eigen::MatrixXd> rewards_;
  StepTables<std::vector<int>> experts_;
  std::map<std::string, double> parameters_;
};

// Validates a spec and builds the MDP. Throws InputError naming the field, the
// step and the entry: probabilities outside [0,1] or rows not summing to 1
// within 1e-9, indices out of range, NaN, rewards outside [0,1], wrong lengths,
// instances too large for memory.
TabularMDP build_mdp(const InstanceSpec& spec);

// The spec that build_mdp turns back into an equal MDP (shared tables stay
// single lists; zero rewards are omitted).
InstanceSpec describe(const TabularMDP& mdp);

// Bytes a policy or occupancy table of this instance takes (H*S*A doubles).
double step_matrices_bytes(int horizon, int states, int actions);

// The one size check (docs/errors.md, "Bounded resources"): throws
// InputError "<subject> needs X GiB<per>, more than the 8 GiB limit" when
// `bytes`, the estimated memory of one table, dataset or set of buffers,
// exceeds 8 GiB. Every count that sizes an allocation is checked with it
// before the allocation (and a command checks before it creates an output).
void require_memory_fits(std::string_view subject, double bytes, std::string_view per = "");

// Throws InputError, with the size, when H, S or A is below 1 or one table of
// step_matrices_bytes would exceed the 8 GiB limit. Instance generators call it
// before they allocate anything, build_mdp before it validates.
void require_tables_fit(int horizon, int states, int actions);

}  // namespace ilgap
