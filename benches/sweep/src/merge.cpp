// Merging shards: every shard's trials.csv is read against the partition the
// shards were cut by (recomputed from the configuration), each trial's rows
// are taken verbatim, and the whole file is written in canonical order, so it
// is byte-identical to one process's.
#include "ilgap/sweep_merge.hpp"

#include <algorithm>
#include <map>
#include <set>

#include <fmt/format.h>

#include "ilgap/append_file.hpp"
#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/results_directory.hpp"
#include "ilgap/summary.hpp"
#include "ilgap/trials_file.hpp"
#include "sweep_files.hpp"

namespace ilgap {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct ShardDirectory {
  fs::path dir;
  json stamp;
  Shard shard;
};

// What makes two configurations differ, for the message.
std::string configuration_difference(const json& a, const json& b) {
  for (const char* field : {"name", "seed", "trials"})
    if (a.value(field, json()) != b.value(field, json()))
      return fmt::format("{} {} vs {}", field, a.value(field, json()).dump(),
                         b.value(field, json()).dump());
  return "same name, seed and trials, other fields differ";
}

std::vector<ShardDirectory> read_shard_stamps(const std::vector<fs::path>& dirs) {
  if (dirs.empty()) throw InputError("merge: no shard directories given");
  std::vector<ShardDirectory> shards;
  for (const auto& dir : dirs) {
    json stamp = read_stamp(dir);
    const auto shard = stamp_shard(stamp, dir);
    if (!shard)
      throw InputError(
          fmt::format("{}: not a shard (sweep.json names no shard); a whole sweep "
                      "needs no merge",
                      (dir / "sweep.json").string()));
    shards.push_back({dir, std::move(stamp), *shard});
  }
  const auto& first = shards.front();
  const auto first_stamp = (first.dir / "sweep.json").string();
  for (const auto& s : shards) {
    const auto stamp_path = (s.dir / "sweep.json").string();
    if (s.stamp.value("ilgap_version", json()) != first.stamp.value("ilgap_version", json()))
      throw InputError(
          fmt::format("{}: written by ilgap {}, but {} by ilgap {}; shards of "
                      "different versions do not merge",
                      stamp_path, s.stamp.value("ilgap_version", json()).dump(), first_stamp,
                      first.stamp.value("ilgap_version", json()).dump()));
    if (s.stamp.value("config", json()) != first.stamp.value("config", json()))
      throw InputError(
          fmt::format("{}: a different sweep configuration than {} ({}); shards of "
                      "different sweeps do not merge",
                      stamp_path, first_stamp,
                      configuration_difference(s.stamp.value("config", json()),
                                               first.stamp.value("config", json()))));
    if (s.shard.count != first.shard.count)
      throw InputError(
          fmt::format("{}: shard {}, but {} is shard {}; shards of different "
                      "partitions do not merge",
                      stamp_path, to_string(s.shard), first_stamp, to_string(first.shard)));
  }
  return shards;
}

// The shard.json a shard's run left (none if it never finished).
void read_balance(ShardBalance& balance) {
  const auto path = balance.dir / "shard.json";
  if (!fs::exists(path)) return;
  try {
    const json report = read_json_file(path);
    balance.seconds = report.at("seconds").get<double>();
    balance.busy_seconds = report.at("busy_seconds").get<double>();
    balance.cpu_seconds = report.at("cpu_seconds").get<double>();
    balance.trials_resumed = report.at("trials_resumed").get<std::size_t>();
  } catch (const json::exception& e) {
    throw InputError(fmt::format("{}: malformed shard report: {}", path.string(), e.what()));
  }
}

// The rows of each of a shard's trials, and their timings, read from its files.
struct ShardContent {
  std::vector<std::string> blocks, timings;  // per task of the shard; empty for a failed trial
  std::map<detail::TrialKey, std::string> failures;
  std::size_t complete = 0;  // tasks covered
};

// max / mean − 1 of one measurement over the shards, if every shard has it.
std::optional<double> imbalance(const std::vector<ShardBalance>& shards,
                                std::optional<double> ShardBalance::*seconds) {
  double largest = 0.0, sum = 0.0;
  for (const auto& b : shards) {
    if (!(b.*seconds)) return std::nullopt;
    largest = std::max(largest, *(b.*seconds));
    sum += *(b.*seconds);
  }
  if (sum <= 0.0) return std::nullopt;
  return largest / (sum / static_cast<double>(shards.size())) - 1.0;
}

std::size_t count_lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

ShardContent read_shard(const ShardDirectory& s, const SweepConfig& config,
                        const std::vector<detail::CellContext>& cells,
                        const std::vector<detail::Task>& tasks) {
  const auto trials_path = s.dir / "trials.csv";
  if (!fs::exists(trials_path)) return {};
  const std::string text = read_text_file(trials_path);
  check_rows(text, trials_path);
  ShardContent content;
  std::set<detail::TrialKey> failed;
  for (auto& [key, line] : detail::read_failures(s.dir / "failures.csv")) {
    failed.insert(key);
    content.failures.emplace(key, std::move(line));
  }
  const auto prefix = detail::scan_trials_prefix(text, trials_path, cells, tasks, config, failed);
  content.complete = prefix.tasks;
  if (prefix.tasks == tasks.size() && prefix.bytes < text.size())
    throw InputError(fmt::format("{}: line {}: rows after the shard's last trial",
                                 trials_path.string(),
                                 count_lines(text.substr(0, prefix.bytes)) + 1));
  // timings.csv holds the LP times of the last rows of trials.csv (a resume
  // that cannot align it starts it over), so it is aligned from the end.
  std::vector<std::string> timing_lines;
  const auto timings_path = s.dir / "timings.csv";
  if (fs::exists(timings_path)) {
    const std::string timings = read_text_file(timings_path);
    for (std::size_t offset = timings.find('\n'); offset != std::string::npos;) {
      const auto end = timings.find('\n', offset + 1);
      if (end == std::string::npos) break;
      timing_lines.push_back(timings.substr(offset + 1, end - offset));
      offset = end;
    }
  }
  const std::size_t header = std::string(kTrialsHeader).size() + 1;
  const std::size_t rows =
      prefix.tasks == 0 ? 0 : count_lines(text.substr(header, prefix.bytes - header));
  timing_lines.resize(std::min(timing_lines.size(), rows));
  const std::size_t untimed = rows - timing_lines.size();
  std::size_t row = 0, begin = header;
  for (const std::size_t end : prefix.ends) {
    content.blocks.push_back(text.substr(begin, end - begin));
    std::string timing;
    for (std::size_t r = count_lines(content.blocks.back()); r > 0; --r, ++row)
      if (row >= untimed) timing += timing_lines[row - untimed];
    content.timings.push_back(std::move(timing));
    begin = end;
  }
  return content;
}

}  // namespace

MergeReport merge_shards(const std::vector<fs::path>& shard_dirs, const fs::path& out) {
  const auto shards = read_shard_stamps(shard_dirs);
  const int count = shards.front().shard.count;
  std::vector<const ShardDirectory*> by_index(static_cast<std::size_t>(count), nullptr);
  for (const auto& s : shards) {
    auto& slot = by_index[static_cast<std::size_t>(s.shard.index)];
    if (slot != nullptr)
      throw InputError(
          fmt::format("{} and {} are both shard {}: their trials overlap; give each "
                      "shard once",
                      slot->dir.string(), s.dir.string(), to_string(s.shard)));
    slot = &s;
  }
  MergeReport report;
  report.config = parse_sweep_config(shards.front().stamp["config"],
                                     (shards.front().dir / "sweep.json").string());
  const SweepConfig& config = report.config;
  std::vector<detail::CellContext> cells;
  for (const auto& cell : sweep_cells(config))
    cells.push_back(detail::make_cell_context(config, cell));
  const SweepPartition partition = partition_sweep(config, count);
  report.trials = partition.owner.size();
  report.predicted_imbalance = partition.predicted_imbalance();
  std::uint64_t total_cost = 0;
  for (const auto load : partition.load) total_cost += load;

  std::vector<std::vector<detail::Task>> tasks;
  std::vector<ShardContent> contents;
  std::vector<std::string> incomplete;
  std::size_t missing = 0;
  for (int k = 0; k < count; ++k) {
    const Shard shard{k, count};
    tasks.push_back(detail::shard_tasks(partition, shard, config.trials));
    const auto& shard_tasks = tasks.back();
    if (by_index[static_cast<std::size_t>(k)] == nullptr) {
      missing += shard_tasks.size();
      incomplete.push_back(
          fmt::format("shard {} ({} trials, the first {}) is in none of the "
                      "directories given",
                      to_string(shard), shard_tasks.size(),
                      shard_tasks.empty()
                          ? std::string("-")
                          : detail::describe_trial(detail::task_key(cells, shard_tasks.front()))));
      contents.emplace_back();
      continue;
    }
    const auto& s = *by_index[static_cast<std::size_t>(k)];
    contents.push_back(read_shard(s, config, cells, shard_tasks));
    const auto complete = contents.back().complete;
    if (complete < shard_tasks.size()) {
      missing += shard_tasks.size() - complete;
      incomplete.push_back(fmt::format(
          "{} (shard {}) holds {} of its {} trials, the first missing {}; continue it with "
          "`ilgap sweep ... --shard {} --resume --out {}`",
          s.dir.string(), to_string(shard), complete, shard_tasks.size(),
          detail::describe_trial(detail::task_key(cells, shard_tasks[complete])), to_string(shard),
          s.dir.string()));
    }
    ShardBalance balance{shard,
                         s.dir,
                         shard_tasks.size(),
                         total_cost == 0
                             ? 0.0
                             : static_cast<double>(partition.load[static_cast<std::size_t>(k)]) /
                                   static_cast<double>(total_cost),
                         {},
                         {},
                         0};
    read_balance(balance);
    report.shards.push_back(balance);
  }
  if (!incomplete.empty()) {
    std::string message = fmt::format("merge: {} of {} trials missing: ", missing, report.trials);
    for (std::size_t i = 0; i < incomplete.size(); ++i) message += (i ? "; " : "") + incomplete[i];
    throw InputError(message);
  }
  for (const auto& s : shards)
    if (fs::exists(out) && fs::equivalent(out, s.dir))
      throw InputError(fmt::format("merge: --out {} is one of the shards; choose another directory",
                                   out.string()));

  // Canonical order: cell by cell, trial by trial, each from its shard.
  std::vector<std::size_t> position(static_cast<std::size_t>(count), 0);
  std::string trials = std::string(kTrialsHeader) + "\n",
              timings = std::string(detail::kTimingsHeader) + "\n",
              failures = std::string(detail::kFailuresHeader) + "\n";
  std::size_t failed = 0;
  for (const auto& task : detail::canonical_tasks(cells.size(), config.trials)) {
    const auto index =
        task.cell * static_cast<std::size_t>(config.trials) + static_cast<std::size_t>(task.trial);
    const auto k = static_cast<std::size_t>(partition.owner[index]);
    const auto& content = contents[k];
    const std::size_t p = position[k]++;
    if (content.blocks[p].empty()) {
      failures += content.failures.at(detail::task_key(cells, task));
      ++failed;
    }
    trials += content.blocks[p];
    timings += content.timings[p];
  }

  std::error_code error;
  fs::create_directories(out, error);
  if (error || !fs::is_directory(out))
    throw InputError(
        fmt::format("{}: cannot create the output directory: {}", out.string(), error.message()));
  const DirectoryLock lock(out);
  if (fs::exists(out / "sweep.json") && stamp_shard(read_stamp(out), out))
    throw InputError(
        fmt::format("merge: --out {} holds a shard; choose another directory", out.string()));
  stamp_or_check(out, config.document, std::nullopt);
  write_checked_file(out / "trials.csv", trials);
  write_file_atomically(out / "timings.csv", timings);
  write_file_atomically(out / "failures.csv", failures);
  write_summaries(config, out, read_trials(out / "trials.csv"));

  report.measured_imbalance = imbalance(report.shards, &ShardBalance::busy_seconds);
  report.measured_cpu_imbalance = imbalance(report.shards, &ShardBalance::cpu_seconds);
  if (failed > 0)
    throw SolverError(
        detail::failed_trials_message(failed, report.trials, out / "failures.csv", ""));
  return report;
}

std::string format_balance(const MergeReport& report) {
  std::string text = "shard   trials  predicted share   busy s    cpu s   wall s  resumed\n";
  const auto seconds = [](const std::optional<double>& value) {
    return value ? fmt::format("{:8.2f}", *value) : std::string("       -");
  };
  for (const auto& b : report.shards)
    text += fmt::format("{:<7} {:>6}  {:>14.1f}%  {} {} {}  {:>7}\n", to_string(b.shard), b.trials,
                        100.0 * b.predicted_share, seconds(b.busy_seconds), seconds(b.cpu_seconds),
                        seconds(b.seconds), b.trials_resumed);
  const bool reported =
      std::all_of(report.shards.begin(), report.shards.end(),
                  [](const ShardBalance& b) { return b.busy_seconds.has_value(); });
  const auto resumed = std::count_if(report.shards.begin(), report.shards.end(),
                                     [](const ShardBalance& b) { return b.trials_resumed > 0; });
  std::string measured = !reported ? "- (a shard.json is missing)"
                         : !report.measured_imbalance
                             ? "- (the shards' last runs computed no trials)"
                             : fmt::format("{:.1f}% (busy time), {:.1f}% (CPU time)",
                                           100.0 * *report.measured_imbalance,
                                           100.0 * report.measured_cpu_imbalance.value_or(0.0));
  if (report.measured_imbalance && resumed > 0)
    measured += fmt::format(", of the last runs: {} shards were resumed", resumed);
  text += fmt::format("imbalance (max / mean - 1): predicted {:.1f}%, measured {}\n",
                      100.0 * report.predicted_imbalance, measured);
  return text;
}

}  // namespace ilgap
