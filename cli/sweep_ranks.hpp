#pragma once
// A sharded run (tabular, linear or walker sweep) across the ranks of an MPI
// job (built with -DILGAP_WITH_MPI=ON; cli/mpi/sweep_ranks.cpp is the only
// file that speaks MPI).

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ilgap/sweep_merge.hpp"

namespace ilgap::cli {

// What differs between the kinds: how one shard runs, and how shards merge.
struct RankedRun {
  std::filesystem::path out;
  bool resume = false;
  std::optional<int> threads;  // none: the node's cores divided among its ranks
  bool progress = true;        // rank 0's, on stderr
  // Runs (or resumes) `shard` into `dir`, as --shard does.
  std::function<void(const Shard& shard, const std::filesystem::path& dir, int threads,
                     bool progress)>
      run_shard;
  std::function<MergeReport(const std::vector<std::filesystem::path>& shard_dirs,
                            const std::filesystem::path& out)>
      merge;
};

struct RanksReport {
  MergeReport merge;
  int ranks = 0;
  double seconds = 0.0;  // wall time, from MPI's start to the merged summaries
};

// Whether an MPI launcher (mpirun, mpiexec, srun) started this process as one
// of its ranks, and what became of the run then.
struct RanksOutcome {
  bool launched = false;             // false: run as one process
  std::optional<RanksReport> report;  // rank 0's; the other ranks report nothing
};

// Under a launcher, rank r of K runs shard r/K into OUT/shards/shard-r-of-K
// (with the crash-safety and --resume of any shard), then rank 0 merges the
// shards into OUT. An error on any rank is reported once, by rank 0, and
// every rank exits with its code. Without MPI built in, InputError under a
// launcher of more than one process (each would run the whole sweep).
RanksOutcome run_if_launched(const RankedRun& run);

// Rank 0's report on stderr: "`what`: N trials on K ranks in S s; results in
// OUT", then the balance table.
std::string format_ranks_report(const std::string& what, const RanksReport& report,
                                const std::filesystem::path& out);

#ifdef ILGAP_WITH_MPI
// The run on the ranks of the MPI job this process is one of.
std::optional<RanksReport> run_on_ranks(const RankedRun& run);
#endif

}  // namespace ilgap::cli
