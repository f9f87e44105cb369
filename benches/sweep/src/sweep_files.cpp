#include "sweep_files.hpp"

#include <fmt/format.h>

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
  for (std::size_t i = 0; i < partition.owner.size(); ++i)
    if (partition.owner[i] == shard.index)
      tasks.push_back({i / per_cell, static_cast<int>(i % per_cell)});
  return tasks;
}

TrialKey task_key(const std::vector<CellContext>& cells, const Task& task) {
  const auto& mdp = cells[task.cell].mdp;
  return {mdp.name(), mdp.states(), mdp.actions(), mdp.horizon(), cells[task.cell].cell.parameters.n,
          task.trial};
}

std::string describe_trial(const TrialKey& key) {
  const auto& [instance, states, actions, horizon, n, trial] = key;
  return fmt::format("{}/S={}/A={}, H = {}, N = {}, trial {}", instance, states, actions, horizon,
                     n, trial);
}

namespace {

std::string csv_quoted(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return out + "\"";
}

}  // namespace

std::string format_failure(const TrialKey& key, const TrialFailure& failure) {
  const auto& [instance, states, actions, horizon, n, trial] = key;
  return fmt::format("{},{},{},{},{},{},{},{}\n", instance, states, actions, horizon, n, trial,
                     to_string(failure.estimator), csv_quoted(failure.message));
}

std::vector<std::pair<TrialKey, std::string>> read_failures(const fs::path& path) {
  std::vector<std::pair<TrialKey, std::string>> failures;
  if (!fs::exists(path)) return failures;
  const std::string text = read_text_file(path);
  std::size_t offset = text.find('\n');
  for (std::size_t line = 2; offset != std::string::npos; ++line) {
    const auto end = text.find('\n', offset + 1);
    if (end == std::string::npos) break;  // a torn last line: that trial runs again
    const std::string row = text.substr(offset + 1, end - offset - 1);
    offset = end;
    std::vector<std::string> cells;
    std::size_t start = 0;
    for (int k = 0; k < 6; ++k) {
      const auto comma = row.find(',', start);
      if (comma == std::string::npos)
        throw InputError(fmt::format("{}: line {}: expected {}", path.string(), line, kFailuresHeader));
      cells.push_back(row.substr(start, comma - start));
      start = comma + 1;
    }
    const auto integer = [&](std::size_t k) {
      try {
        return std::stoi(cells[k]);
      } catch (const std::exception&) {
        throw InputError(fmt::format("{}: line {}: field {}: '{}' is not an integer", path.string(),
                                     line, k + 1, cells[k]));
      }
    };
    failures.push_back({{cells[0], integer(1), integer(2), integer(3), integer(4), integer(5)},
                        row + "\n"});
  }
  return failures;
}

TrialsPrefix scan_trials_prefix(const std::string& text, const fs::path& path,
                                const std::vector<CellContext>& cells,
                                const std::vector<Task>& tasks, const SweepConfig& config,
                                const std::set<TrialKey>& failed) {
  const std::string header = std::string(kTrialsHeader) + "\n";
  if (text.compare(0, header.size(), header) != 0) {
    if (header.compare(0, text.size(), text) == 0) return {0, 0, true, {}};
    throw InputError(fmt::format("{}: line 1: not a trials.csv header", path.string()));
  }
  TrialsPrefix prefix;
  std::size_t offset = header.size(), kept = 0, line_number = 2;
  const std::size_t per_trial = config.estimators.size();
  while (kept < tasks.size()) {
    if (failed.contains(task_key(cells, tasks[kept]))) {
      ++kept;
      prefix.ends.push_back(offset);
      continue;
    }
    std::size_t end = offset;
    bool complete = true;
    for (std::size_t r = 0; r < per_trial && complete; ++r) {
      const auto newline = text.find('\n', end);
      if (newline == std::string::npos) {
        complete = false;
        break;
      }
      const TrialRow row =
          parse_trial_row(text.substr(end, newline - end), path.string(), line_number + r);
      const auto& cell = cells[tasks[kept].cell];
      if (row.instance != cell.mdp.name() || row.horizon != cell.mdp.horizon() ||
          row.n != cell.cell.parameters.n || row.trial != tasks[kept].trial ||
          row.estimator != config.estimators[r])
        throw InputError(fmt::format("{}: line {}: row does not belong to this sweep at this "
                                     "position; use a new --out directory",
                                     path.string(), line_number + r));
      end = newline + 1;
    }
    if (!complete) break;
    offset = end;
    line_number += per_trial;
    ++kept;
    prefix.ends.push_back(offset);
  }
  prefix.trials = kept;
  prefix.bytes = offset;
  return prefix;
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
