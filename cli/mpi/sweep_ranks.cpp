// The MPI side of a sharded run (the only file that includes mpi.h): MPI only
// tells each process its rank, gathers the ranks' outcomes and orders the
// merge after every shard; the trials and their files are the shards' own.
#include "../sweep_ranks.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <thread>

#include <fmt/format.h>

#include "ilgap/errors.hpp"

namespace ilgap::cli {
namespace {

namespace fs = std::filesystem;

// How a rank's part ended, worst last.
enum Severity : int { succeeded = 0, trials_failed = 1, stopped = 2 };

struct Outcome {
  Severity severity = succeeded;
  std::string message;
};

template <typename Action>
Outcome guarded(const Action& action) {
  try {
    action();
    return {};
  } catch (const SolverError& e) {  // the shard is complete; its failures.csv lists the trials
    return {trials_failed, e.what()};
  } catch (const std::exception& e) {
    return {stopped, e.what()};
  }
}

// The outcomes of every rank, on rank 0.
std::vector<Outcome> gather(const Outcome& mine, int rank, int size) {
  int severity = mine.severity, length = static_cast<int>(mine.message.size());
  std::vector<int> severities(static_cast<std::size_t>(size)),
      lengths(static_cast<std::size_t>(size));
  MPI_Gather(&severity, 1, MPI_INT, severities.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::vector<int> offsets(static_cast<std::size_t>(size), 0);
  for (std::size_t r = 1; r < offsets.size(); ++r) offsets[r] = offsets[r - 1] + lengths[r - 1];
  std::string text(rank == 0 ? static_cast<std::size_t>(offsets.back() + lengths.back()) : 0, ' ');
  MPI_Gatherv(mine.message.data(), length, MPI_CHAR, text.data(), lengths.data(), offsets.data(),
              MPI_CHAR, 0, MPI_COMM_WORLD);
  std::vector<Outcome> outcomes;
  if (rank == 0)
    for (std::size_t r = 0; r < severities.size(); ++r)
      outcomes.push_back({static_cast<Severity>(severities[r]),
                          text.substr(static_cast<std::size_t>(offsets[r]),
                                      static_cast<std::size_t>(lengths[r]))});
  return outcomes;
}

// Returns once every rank has called it, without spinning: OpenMPI's blocking
// collectives poll, which takes CPU from ranks still computing on the same
// cores (and from other jobs on an oversubscribed node).
void wait_for_all_ranks() {
  MPI_Request request;
  MPI_Ibarrier(MPI_COMM_WORLD, &request);
  for (int done = 0; MPI_Test(&request, &done, MPI_STATUS_IGNORE), !done;)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

// Cores of this node divided among its ranks.
int threads_per_rank() {
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int ranks_on_node = 1;
  MPI_Comm_size(node, &ranks_on_node);
  MPI_Comm_free(&node);
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / ranks_on_node);
}

}  // namespace

std::optional<RanksReport> run_on_ranks(const RankedRun& run) {
  const auto start = std::chrono::steady_clock::now();
  MPI_Init(nullptr, nullptr);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const int threads = run.threads ? *run.threads : threads_per_rank();
  const fs::path& out = run.out;
  std::vector<fs::path> shard_dirs;
  for (int r = 0; r < size; ++r)
    shard_dirs.push_back(out / "shards" / shard_directory_name({r, size}));

  const Outcome mine = guarded([&] {
    if (fs::exists(out / "trials.csv") && !run.resume)
      throw InputError(
          fmt::format("{}: exists; pass --resume to continue it, or choose another --out",
                      (out / "trials.csv").string()));
    run.run_shard({rank, size}, shard_dirs[static_cast<std::size_t>(rank)], threads,
                  run.progress && rank == 0);
  });
  wait_for_all_ranks();
  const auto outcomes = gather(mine, rank, size);
  int worst = mine.severity;
  MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);

  // Every shard is complete unless a rank stopped: then nothing is merged and
  // the first stopped rank's error is the job's.
  std::optional<RanksReport> report;
  Outcome result;
  if (rank == 0) {
    if (worst == stopped) {
      const auto first = std::find_if(outcomes.begin(), outcomes.end(),
                                      [](const Outcome& o) { return o.severity == stopped; });
      const auto r = first - outcomes.begin();
      result = {stopped, r == 0 ? first->message : fmt::format("rank {}: {}", r, first->message)};
    } else {
      result = guarded([&] {
        report = RanksReport{run.merge(shard_dirs, out), size, 0.0};
        report->seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      });
    }
  }
  int exit_code = result.severity == stopped ? 2 : result.severity == trials_failed ? 3 : 0;
  wait_for_all_ranks();  // the other ranks, while rank 0 merges
  MPI_Bcast(&exit_code, 1, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Finalize();
  if (rank != 0) {
    if (exit_code != 0) std::exit(exit_code);  // rank 0 alone reports
    return std::nullopt;
  }
  if (result.severity == stopped) throw InputError(result.message);
  if (result.severity == trials_failed) throw SolverError(result.message);
  return report;
}

}  // namespace ilgap::cli
