#include "sweep_files.hpp"

#include <fmt/format.h>

#include "ilgap/csv.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/trials_file.hpp"

namespace ilgap::detail {

namespace fs = std::filesystem;

std::vector<Task> canonical_tasks(std::size_t cells, int trials) {
  std::vector<Task> tasks;
  for (std::size_t c = 0; c < cells; ++c)
    for (int k = 0; k < trials; ++k) tasks.push_back({c, k});
  return tasks;
}

std::vector<Task> shard_tasks(const SweepPartition& partition, const Shard& shard, int trials) {
  std::vector<Task> tasks;
  const auto per_cell = static_cast<std::size_t>(trials);
  for (const std::size_t i : shard_task_indices(partition, shard))
    tasks.push_back({i / per_cell, static_cast<int>(i % per_cell)});
  return tasks;
}

TrialKey task_key(const std::vector<CellContext>& cells, const Task& task) {
  const auto& mdp = cells[task.cell].mdp;
  return {
      mdp.name(), mdp.states(), mdp.actions(), mdp.horizon(), cells[task.cell].cell.parameters.n,
      task.trial};
}

std::string describe_trial(const TrialKey& key) {
  const auto& [instance, states, actions, horizon, n, trial] = key;
  return fmt::format("{}/S={}/A={}, H = {}, N = {}, trial {}", instance, states, actions, horizon,
                     n, trial);
}

std::string format_failure(const TrialKey& key, const TrialFailure& failure) {
  const auto& [instance, states, actions, horizon, n, trial] = key;
  return fmt::format("{},{},{},{},{},{},{},{}\n", instance, states, actions, horizon, n, trial,
                     to_string(failure.estimator), csv_quoted(failure.message));
}

std::vector<std::pair<TrialKey, std::string>> read_failures(const fs::path& path) {
  std::vector<std::pair<TrialKey, std::string>> failures;
  if (!fs::exists(path)) return failures;
  const std::string text = read_text_file(path);
  auto lines = csv_lines(text);
  if (!text.empty() && text.back() != '\n')
    lines.pop_back();  // a torn last line: that trial runs again
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::size_t line = i + 1;
    const auto cells = split_csv_record(lines[i], path.string(), line);
    if (cells.size() != 8)
      throw InputError(fmt::format("{}: line {}: expected 8 fields ({}), got {}", path.string(),
                                   line, kFailuresHeader, cells.size()));
    const auto integer = [&](std::size_t k) {
      try {
        return std::stoi(cells[k]);
      } catch (const std::exception&) {
        throw InputError(fmt::format("{}: line {}: field {}: '{}' is not an integer", path.string(),
                                     line, k + 1, cells[k]));
      }
    };
    failures.push_back({{cells[0], integer(1), integer(2), integer(3), integer(4), integer(5)},
                        std::string(lines[i]) + "\n"});
  }
  return failures;
}

ResumePrefix scan_trials_prefix(const std::string& text, const fs::path& path,
                                const std::vector<CellContext>& cells,
                                const std::vector<Task>& tasks, const SweepConfig& config,
                                const std::set<TrialKey>& failed) {
  const auto key = [](std::string_view instance, int states, int actions, int horizon, int n,
                      int trial, Algorithm estimator) {
    return fmt::format("{},{},{},{},{},{},{}", instance, states, actions, horizon, n, trial,
                       to_string(estimator));
  };
  std::vector<TaskRows> rows;
  for (const Task& task : tasks) {
    auto& trial = rows.emplace_back();
    if (failed.contains(task_key(cells, task))) continue;
    const auto& cell = cells[task.cell];
    for (const Algorithm estimator : config.estimators)
      trial.keys.push_back(key(cell.mdp.name(), cell.mdp.states(), cell.mdp.actions(),
                               cell.mdp.horizon(), cell.cell.parameters.n, task.trial, estimator));
  }
  return scan_resume_prefix(
      text, path, kTrialsHeader, rows, [&](std::string_view line, std::size_t number) {
        const TrialRow row = parse_trial_row(line, path.string(), number);
        return key(row.instance, row.states, row.actions, row.horizon, row.n, row.trial,
                   row.estimator);
      });
}

std::string failed_trials_message(std::size_t failed, std::size_t trials,
                                  const fs::path& failures_path, std::string first_failure) {
  if (first_failure.empty()) {  // all failures were resumed: quote the file's first line
    first_failure = read_failures(failures_path).front().second;
    first_failure.pop_back();
  }
  return fmt::format(
      "{} of {} trials failed and were left out of trials.csv and the summaries (listed in {}); "
      "the first: {}",
      failed, trials, failures_path.string(), first_failure);
}

}  // namespace ilgap::detail
