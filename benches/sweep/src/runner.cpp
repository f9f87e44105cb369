// The sweep driver: a pool of workers computes trials in any order; one writer
// appends them to trials.csv strictly in canonical order, one trial's rows per
// write, so the file is always a prefix of the uninterrupted run's file.
#include <atomic>
#include <condition_variable>
#include <fstream>
#include <map>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "ilgap/errors.hpp"
#include "ilgap/io.hpp"
#include "ilgap/progress.hpp"
#include "ilgap/summary.hpp"
#include "ilgap/sweep.hpp"
#include "trial.hpp"

namespace ilgap {
namespace {

namespace fs = std::filesystem;

constexpr const char* kTimingsHeader = "instance,horizon,n,trial,estimator,lp_seconds";

struct Task {
  std::size_t cell;
  int trial;
};

std::vector<Task> canonical_tasks(std::size_t cells, int trials) {
  std::vector<Task> tasks;
  for (std::size_t c = 0; c < cells; ++c)
    for (int k = 0; k < trials; ++k) tasks.push_back({c, k});
  return tasks;
}

// The configuration a directory was started with; a resumed or repeated run
// must use the same one.
void stamp_or_check_config(const SweepConfig& config, const fs::path& dir) {
  const auto stamp = dir / "sweep.json";
  const nlohmann::json current = {{"ilgap_version", ILGAP_VERSION}, {"config", config.document}};
  if (!fs::exists(stamp)) return write_file_atomically(stamp, current.dump(2) + "\n");
  nlohmann::json previous;
  try {
    previous = nlohmann::json::parse(read_text_file(stamp));
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(fmt::format("{}: malformed JSON: {}", stamp.string(), e.what()));
  }
  if (previous.value("config", nlohmann::json()) != config.document)
    throw InputError(fmt::format("{}: this directory holds a different sweep configuration; "
                                 "use a new --out directory",
                                 stamp.string()));
}

// Keeps the longest prefix of complete trials that match the canonical order
// and truncates the file after it (dropping a torn last line). Returns the
// number of trials kept.
std::size_t recover_prefix(const fs::path& path, const std::vector<detail::CellContext>& cells,
                           const std::vector<Task>& tasks, const SweepConfig& config) {
  const std::string text = read_text_file(path);
  const std::string header = std::string(kTrialsHeader) + "\n";
  if (text.compare(0, header.size(), header) != 0) {
    if (header.compare(0, text.size(), text) == 0) {  // torn header
      write_file_atomically(path, header);
      return 0;
    }
    throw InputError(fmt::format("{}: line 1: not a trials.csv header", path.string()));
  }
  std::size_t offset = header.size(), kept = 0, line_number = 2;
  const std::size_t per_trial = config.estimators.size();
  while (kept < tasks.size()) {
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
  }
  fs::resize_file(path, offset);
  return kept;
}

// timings.csv follows trials.csv; on resume it is cut to the same trials.
void recover_timings(const fs::path& path, std::size_t rows) {
  if (!fs::exists(path)) return write_file_atomically(path, std::string(kTimingsHeader) + "\n");
  const std::string text = read_text_file(path);
  std::size_t offset = 0;
  for (std::size_t line = 0; line <= rows; ++line) {
    const auto newline = text.find('\n', offset);
    if (newline == std::string::npos) {
      // Fewer rows than trials: start the timings over rather than misalign them.
      return write_file_atomically(path, std::string(kTimingsHeader) + "\n");
    }
    offset = newline + 1;
  }
  fs::resize_file(path, offset);
}

std::string format_block(const detail::TrialOutput& output, std::string& timings) {
  std::string rows;
  for (std::size_t k = 0; k < output.rows.size(); ++k) {
    const auto& r = output.rows[k];
    rows += format_trial_row(r);
    timings += fmt::format("{},{},{},{},{},{:.6g}\n", r.instance, r.horizon, r.n, r.trial,
                           to_string(r.estimator), output.lp_seconds[k]);
  }
  return rows;
}

void append(std::ofstream& file, const std::string& text, const fs::path& path) {
  file << text;
  file.flush();
  if (!file) throw InputError(fmt::format("{}: write failed", path.string()));
}

}  // namespace

SweepReport run_sweep(const SweepConfig& config, const SweepRunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  std::error_code error;
  fs::create_directories(options.out, error);
  if (error || !fs::is_directory(options.out))
    throw InputError(fmt::format("{}: cannot create the output directory: {}",
                                 options.out.string(), error.message()));
  const auto trials_path = options.out / "trials.csv", timings_path = options.out / "timings.csv";
  if (fs::exists(trials_path) && !options.resume)
    throw InputError(fmt::format("{}: exists; pass --resume to continue it, or choose another --out",
                                 trials_path.string()));
  stamp_or_check_config(config, options.out);

  std::vector<detail::CellContext> cells;
  for (const auto& cell : sweep_cells(config)) cells.push_back(detail::make_cell_context(config, cell));
  const auto tasks = canonical_tasks(cells.size(), config.trials);

  std::size_t done = 0;
  if (fs::exists(trials_path)) {
    done = recover_prefix(trials_path, cells, tasks, config);
    recover_timings(timings_path, done * config.estimators.size());
  } else {
    write_file_atomically(trials_path, std::string(kTrialsHeader) + "\n");
    write_file_atomically(timings_path, std::string(kTimingsHeader) + "\n");
  }
  SweepReport report{tasks.size(), done, 0.0};

  std::ofstream trials_file(trials_path, std::ios::app | std::ios::binary);
  std::ofstream timings_file(timings_path, std::ios::app | std::ios::binary);
  if (!trials_file || !timings_file)
    throw InputError(fmt::format("{}: cannot open for appending", trials_path.string()));

  // Workers take tasks in canonical order and park results until the writer
  // reaches them; at most a few results wait, since the writer never blocks long.
  std::mutex mutex;
  std::condition_variable ready;
  std::map<std::size_t, detail::TrialOutput> finished;
  std::exception_ptr failure;
  std::atomic<std::size_t> next{done};
  std::atomic<bool> stop{false};
  auto worker = [&] {
    for (std::size_t i; !stop && (i = next++) < tasks.size();) {
      try {
        auto output = detail::run_trial(config, cells[tasks[i].cell], tasks[i].trial);
        std::lock_guard lock(mutex);
        finished.emplace(i, std::move(output));
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
        stop = true;
      }
      ready.notify_one();
    }
  };
  const int threads = std::max(1, options.threads);
  std::vector<std::jthread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);

  Progress progress(config.name, tasks.size(), done, options.progress);
  for (std::size_t i = done; i < tasks.size(); ++i) {
    detail::TrialOutput output;
    {
      std::unique_lock lock(mutex);
      ready.wait(lock, [&] { return finished.contains(i) || failure; });
      if (!finished.contains(i)) break;
      output = std::move(finished.extract(i).mapped());
    }
    std::string timings;
    const std::string rows = format_block(output, timings);
    append(trials_file, rows, trials_path);
    append(timings_file, timings, timings_path);
    progress.update(i + 1);
  }
  stop = true;
  pool.clear();
  if (failure) std::rethrow_exception(failure);
  progress.finish(tasks.size());
  trials_file.close();
  timings_file.close();

  write_summaries(config, options.out, read_trials(trials_path));
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace ilgap
