#pragma once
// A sweep across the ranks of an MPI job (built with -DILGAP_WITH_MPI=ON;
// cli/mpi/sweep_ranks.cpp is the only file that speaks MPI).

#ifdef ILGAP_WITH_MPI
#include <optional>

#include "ilgap/sweep.hpp"
#include "ilgap/sweep_merge.hpp"

namespace ilgap::cli {

struct RanksReport {
  MergeReport merge;
  double seconds = 0.0;  // wall time, from MPI's start to the merged summaries
};

// Rank r of K runs shard r/K into OUT/shards/shard-r-of-K (with the
// crash-safety and --resume of any sweep), then rank 0 merges the shards into
// OUT. Returns the report on rank 0 and nothing elsewhere. An error on any
// rank is reported once, by rank 0, and every rank exits with its code.
std::optional<RanksReport> run_sweep_on_ranks(const SweepConfig& config, SweepRunOptions options,
                                              bool threads_given);

}  // namespace ilgap::cli
#endif
