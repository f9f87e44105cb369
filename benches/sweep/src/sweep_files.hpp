#pragma once
// The files of a tabular sweep directory as the runner writes them and the
// merger reads them: the canonical order of trials, the rows of trials.csv
// grouped by trial, and failures.csv (the sweep.json stamp is results_directory.hpp's).

#include <cstddef>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "ilgap/append_file.hpp"
#include "ilgap/sweep_config.hpp"
#include "ilgap/sweep_partition.hpp"
#include "trial.hpp"

namespace ilgap::detail {

inline constexpr const char* kTimingsHeader = "instance,horizon,n,trial,estimator,lp_seconds";
inline constexpr const char* kFailuresHeader =
    "instance,states,actions,horizon,n,trial,estimator,message";

struct Task {
  std::size_t cell;
  int trial;
};

// Every (cell, trial) in canonical order: cell by cell, trials in order.
std::vector<Task> canonical_tasks(std::size_t cells, int trials);
// The tasks of one shard, in canonical order.
std::vector<Task> shard_tasks(const SweepPartition& partition, const Shard& shard, int trials);

// (instance, S, A, H, N, trial): a trial as failures.csv names it.
using TrialKey = std::tuple<std::string, int, int, int, int, int>;
TrialKey task_key(const std::vector<CellContext>& cells, const Task& task);
// "mm-lower-bound/S=2/A=2, H = 8, N = 25, trial 3", as messages name a trial.
std::string describe_trial(const TrialKey& key);

std::string format_failure(const TrialKey& key, const TrialFailure& failure);
// The complete lines of failures.csv after its header, with their keys.
std::vector<std::pair<TrialKey, std::string>> read_failures(const std::filesystem::path& path);

// The longest prefix of `tasks` whose trials are complete in trials.csv
// `text` (a trial's rows, one per estimator, or none for a key in `failed`),
// read from `path`: append_file.hpp's scan, with a row's key its instance,
// S, A, H, N, trial and estimator. Throws InputError at a row that is not the next
// trial's (a failed trial's `ends` entry is where the previous one's end).
ResumePrefix scan_trials_prefix(const std::string& text, const std::filesystem::path& path,
                                const std::vector<CellContext>& cells,
                                const std::vector<Task>& tasks, const SweepConfig& config,
                                const std::set<TrialKey>& failed);

// The SolverError message of a sweep some of whose trials failed.
std::string failed_trials_message(std::size_t failed, std::size_t trials,
                                  const std::filesystem::path& failures_path,
                                  std::string first_failure);

}  // namespace ilgap::detail
