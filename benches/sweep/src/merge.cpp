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

// What makes two configurations differ, for the message.
std::string configuration_difference(const json& a, const json& b) {
  for (const char* field : {"name", "preset", "seed", "trials", "seeds"})
    if (a.value(field, json()) != b.value(field, json()))
      return fmt::format("{} {} vs {}", field, a.value(field, json()).dump(),
                         b.value(field, json()).dump());
  return "the same name, seed and trials; other fields differ";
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
  // timings.csv holds the LP times of the last rows of trials.csv.
  const std::size_t header = std::string(kTrialsHeader).size() + 1;
  const std::size_t rows =
      prefix.tasks == 0 ? 0 : count_lines(text.substr(header, prefix.bytes - header));
  const auto timings = timing_lines(s.dir / "timings.csv", rows);
  std::size_t row = 0, begin = header;
  for (const std::size_t end : prefix.ends) {
    content.blocks.push_back(text.substr(begin, end - begin));
    std::string timing;
    for (std::size_t r = count_lines(content.blocks.back()); r > 0; --r, ++row)
      timing += timings[row];
    content.timings.push_back(std::move(timing));
    begin = end;
  }
  return content;
}

}  // namespace

MergeReport merge_shards(const std::vector<fs::path>& shard_dirs, const fs::path& out) {
  const ShardDirectories shards = read_shard_directories(shard_dirs, "sweep");
  const auto& first = *std::find_if(shards.begin(), shards.end(),
                                    [](const auto& s) { return s.has_value(); });
  const int count = first->shard.count;
  const SweepConfig config =
      parse_sweep_config(first->stamp["config"], (first->dir / "sweep.json").string());
  std::vector<detail::CellContext> cells;
  for (const auto& cell : sweep_cells(config))
    cells.push_back(detail::make_cell_context(config, cell));
  const SweepPartition partition = partition_sweep(config, count);

  std::vector<std::vector<detail::Task>> tasks;
  std::vector<ShardContent> contents;
  std::vector<ShardHolding> holdings;
  for (int k = 0; k < count; ++k) {
    tasks.push_back(detail::shard_tasks(partition, {k, count}, config.trials));
    const auto& shard_tasks = tasks.back();
    const auto& s = shards[static_cast<std::size_t>(k)];
    contents.push_back(s ? read_shard(*s, config, cells, shard_tasks) : ShardContent{});
    ShardHolding holding{shard_tasks.size(), contents.back().complete, ""};
    if (holding.complete < holding.tasks)
      holding.first_missing =
          detail::describe_trial(detail::task_key(cells, shard_tasks[holding.complete]));
    holdings.push_back(std::move(holding));
  }
  require_complete_shards(shards, holdings, "ilgap sweep ...");
  MergeReport report = merge_report(config.name, shards, partition);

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

  const DirectoryLock lock = open_merge_directory(out, shards, config.document);
  write_checked_file(out / "trials.csv", trials);
  write_file_atomically(out / "timings.csv", timings);
  write_file_atomically(out / "failures.csv", failures);
  write_summaries(config, out, read_trials(out / "trials.csv"));
  if (failed > 0)
    throw SolverError(
        detail::failed_trials_message(failed, report.trials, out / "failures.csv", ""));
  return report;
}

void write_shard_report(const fs::path& dir, const Shard& shard, const SweepPartition& partition,
                        const SweepReport& report, std::size_t failed, int threads) {
  std::uint64_t total = 0;
  for (const auto load : partition.load) total += load;
  const auto load = partition.load[static_cast<std::size_t>(shard.index)];
  const json shard_report = {
      {"shard", {{"index", shard.index}, {"count", shard.count}}},
      {"trials", report.trials},
      {"trials_resumed", report.trials_resumed},
      {"trials_failed", failed},
      {"predicted_cost", load},
      {"predicted_share",
       total == 0 ? 0.0 : static_cast<double>(load) / static_cast<double>(total)},
      {"predicted_imbalance", partition.predicted_imbalance()},
      {"threads", threads},
      {"seconds", report.seconds},
      {"busy_seconds", report.busy_seconds},
      {"cpu_seconds", report.cpu_seconds}};
  write_file_atomically(dir / "shard.json", shard_report.dump(2) + "\n");
}

ShardDirectories read_shard_directories(const std::vector<fs::path>& dirs,
                                        const std::string& kind) {
  if (dirs.empty()) throw InputError("merge: no shard directories given");
  std::vector<ShardDirectory> given;
  for (const auto& dir : dirs) {
    json stamp = read_stamp(dir);
    const auto shard = stamp_shard(stamp, dir);
    if (!shard)
      throw InputError(
          fmt::format("{}: not a shard (sweep.json names no shard); a whole sweep "
                      "needs no merge",
                      (dir / "sweep.json").string()));
    given.push_back({dir, std::move(stamp), *shard});
  }
  const auto& first = given.front();
  const auto first_stamp = (first.dir / "sweep.json").string();
  for (const auto& s : given) {
    const auto stamp_path = (s.dir / "sweep.json").string();
    if (stamp_kind(s.stamp) != kind)
      throw InputError(fmt::format(
          "{}: a shard of a {} run, but {} is one of a {} run; shards of different kinds do not "
          "merge",
          stamp_path, stamp_kind(s.stamp), first_stamp, kind));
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
  ShardDirectories shards(static_cast<std::size_t>(first.shard.count));
  for (auto& s : given) {
    auto& slot = shards[static_cast<std::size_t>(s.shard.index)];
    if (slot)
      throw InputError(
          fmt::format("{} and {} are both shard {}: their trials overlap; give each "
                      "shard once",
                      slot->dir.string(), s.dir.string(), to_string(s.shard)));
    slot = std::move(s);
  }
  return shards;
}

void require_complete_shards(const ShardDirectories& shards,
                             const std::vector<ShardHolding>& holdings,
                             const std::string& command) {
  std::vector<std::string> incomplete;
  std::size_t missing = 0, trials = 0;
  const int count = static_cast<int>(shards.size());
  for (std::size_t k = 0; k < shards.size(); ++k) {
    const Shard shard{static_cast<int>(k), count};
    const ShardHolding& h = holdings[k];
    trials += h.tasks;
    if (!shards[k]) {
      missing += h.tasks;
      incomplete.push_back(fmt::format(
          "shard {} ({} trials, the first {}) is in none of the directories given",
          to_string(shard), h.tasks, h.tasks == 0 ? std::string("-") : h.first_missing));
    } else if (h.complete < h.tasks) {
      missing += h.tasks - h.complete;
      const auto dir = shards[k]->dir.string();
      incomplete.push_back(fmt::format(
          "{} (shard {}) holds {} of its {} trials, the first missing {}; continue it with "
          "`{} --shard {} --resume --out {}`",
          dir, to_string(shard), h.complete, h.tasks, h.first_missing, command, to_string(shard),
          dir));
    }
  }
  if (incomplete.empty()) return;
  std::string message = fmt::format("merge: {} of {} trials missing: ", missing, trials);
  for (std::size_t i = 0; i < incomplete.size(); ++i) message += (i ? "; " : "") + incomplete[i];
  throw InputError(message);
}

DirectoryLock open_merge_directory(const fs::path& out, const ShardDirectories& shards,
                                   const json& config_document) {
  for (const auto& s : shards)
    if (s && fs::exists(out) && fs::equivalent(out, s->dir))
      throw InputError(fmt::format("merge: --out {} is one of the shards; choose another directory",
                                   out.string()));
  std::error_code error;
  fs::create_directories(out, error);
  if (error || !fs::is_directory(out))
    throw InputError(
        fmt::format("{}: cannot create the output directory: {}", out.string(), error.message()));
  DirectoryLock lock(out);
  if (fs::exists(out / "sweep.json") && stamp_shard(read_stamp(out), out))
    throw InputError(
        fmt::format("merge: --out {} holds a shard; choose another directory", out.string()));
  stamp_or_check(out, config_document, std::nullopt);
  return lock;
}

MergeReport merge_report(const std::string& name, const ShardDirectories& shards,
                         const SweepPartition& partition) {
  MergeReport report;
  report.name = name;
  report.trials = partition.owner.size();
  report.predicted_imbalance = partition.predicted_imbalance();
  std::uint64_t total_cost = 0;
  for (const auto load : partition.load) total_cost += load;
  for (std::size_t k = 0; k < shards.size(); ++k) {
    const Shard shard{static_cast<int>(k), static_cast<int>(shards.size())};
    ShardBalance balance{
        shard, shards[k]->dir, shard_task_indices(partition, shard).size(),
        total_cost == 0 ? 0.0
                        : static_cast<double>(partition.load[k]) / static_cast<double>(total_cost),
        {}, {}, {}, 0};
    read_balance(balance);
    report.shards.push_back(balance);
  }
  report.measured_imbalance = imbalance(report.shards, &ShardBalance::busy_seconds);
  report.measured_cpu_imbalance = imbalance(report.shards, &ShardBalance::cpu_seconds);
  return report;
}

std::vector<std::string> timing_lines(const fs::path& path, std::size_t rows) {
  std::vector<std::string> lines;
  if (fs::exists(path)) {
    const std::string text = read_text_file(path);
    for (std::size_t offset = text.find('\n'); offset != std::string::npos;) {
      const auto end = text.find('\n', offset + 1);
      if (end == std::string::npos) break;  // a torn last line
      lines.push_back(text.substr(offset + 1, end - offset));
      offset = end;
    }
  }
  // Cut short (a killed run, a resume that started it over), it times the last rows.
  if (lines.size() > rows) lines.resize(rows);
  lines.insert(lines.begin(), rows - lines.size(), std::string());
  return lines;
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
